#pragma once
// motion-prep's work: BVH takes -> resampled features -> windows (and mirrored windows) with
// labels from the file names -> normalisation statistics -> a clip set. Each take is seen through
// its profile (profile.h); its varied copies are augment.h's.
#include <functional>
#include <string>
#include <vector>

#include "strider/common/settings.h"
#include "strider/motion/dataset.h"
#include "strider/motion/profile.h"

namespace strider::motion {

// The canonical leg length of the default prep config (m): the Bandai skeleton's, to the last
// bit, so that Bandai takes keep a body scale of 1 (and models trained on them their numbers).
inline constexpr double kCanonicalLegLength = 0.8006651036744623;

// File-name labels: a regex on the file name (without directories) and the numbers of its
// groups that give the content and the style (0: none).
struct LabelRule {
  std::string label_regex;
  int content_group = 0, style_group = 0;
};

struct PrepConfig {
  double fps = 60;
  // m: every body is scaled so that its legs (hip socket to ankle, leg_length_m) have this
  // length in the features (0: bodies as they are). The default is the Bandai skeleton's.
  double canonical_leg_length_m = kCanonicalLegLength;
  int window = 240, stride = 120;
  bool mirror = true;
  // Bone-length augmentation: each take also gives proportion_copies copies of itself with its
  // bones lengthened or shortened (bone_length_factors with spread proportion_jitter), so that
  // the manifold learns proportions beyond those of the skeletons in the data. 0: none.
  int proportion_copies = 0;
  double proportion_jitter = 0.12;
  // Degrees: each varied copy also turns the place of the points that sit differently on
  // different rigs (placement_turns), up to this angle; 0: places as they are.
  double placement_jitter_deg = 0;
  // m (canonical body): each varied copy also moves its hips joint along the pelvis by a seeded
  // amount in [-hips_shift_m, hips_shift_m] (with_hips_shift): rigs put the hips joint from level
  // with the hip sockets (Bandai: 2 cm above) to 12 cm above them (CMU, Xia, m21). 0: as it is.
  double hips_shift_m = 0;
  // Each varied copy also scales the two bones that place each shoulder joint (chest to
  // clavicle, clavicle to shoulder) by factors of shoulder_factors with this spread: rigs put the
  // shoulder joints 10 cm (Bandai) to 21 cm (Xia, m21, CMU) from the midline, and up to 10 cm
  // lower on the chest, far beyond proportion_jitter. 0: as proportion_jitter makes them.
  double shoulder_jitter = 0;
  // Each varied copy also plays its take faster or slower, by a seeded factor of
  // speed_factor_draw with this spread (time and every velocity scale with it; the poses stay):
  // performers and data sets walk, run and gesture at other tempos than the training takes.
  // 0: at the take's own speed.
  double speed_jitter = 0;
  // Degrees: each varied copy also swings its upper arms (arm_swing_deg) and upper legs
  // (leg_swing_deg) away from the take's motion, each on its own slow seeded course
  // (with_limb_swing), up to this angle per rotation channel: the takes' limbs keep to
  // locomotion's few directions, other motion (boxing, dancing, kicks) reaches beyond them.
  // 0: the take's own limbs.
  double arm_swing_deg = 0, leg_swing_deg = 0;
  // Degrees: the same for the joints either side of those (with_joint_swing): clavicles and
  // elbows, knees and ankles, which place the shoulders, hands, feet and toes. 0: as they are.
  double joint_swing_deg = 0;
  // Degrees: the same for the torso (with_torso_swing): the joints of the points from the spine
  // up to the chest and of the neck, so the body leans, bends and twists as in boxing, dancing
  // or a crouch; locomotion holds the torso nearly upright. 0: as it is.
  double torso_swing_deg = 0;
  // Seconds: the swings' periods are drawn from [swing_shortest_period_s, 4); at 1 every course
  // is slow, shorter ones also throw a limb out and back as punches and kicks do.
  double swing_shortest_period_s = 1;
  FeatureOptions features;
  // Labels from the file name (without directories): group numbers of content and style.
  std::string label_regex = "^dataset-2_([^_]+)_([^_]+)_[0-9]+\\.bvh$";
  int content_group = 1, style_group = 2;
  // Tried in order when label_regex does not match: the naming of the other shared data sets
  // (Xia's STYLE_NN_NNN, m21's style_STYLE-N and content_CONTENT-N).
  std::vector<LabelRule> more_labels = {{"^([a-z]+)_[0-9]+_[0-9]+\\.bvh$", 0, 1},
                                        {"^style_([A-Za-z]+)(-[0-9]+)?\\.bvh$", 0, 1},
                                        {"^content_([a-z-]+?)(-[0-9]+)?\\.bvh$", 1, 0}};
};

// The settings table of preparation (settings.h; configs/prep.json is its defaults). Its rules:
// the window is even, the label regex compiles (ECMAScript without back-references: it is
// matched in polynomial time, so nested repeats such as "(a+)+$" cannot hang) and has the groups
// named.
const settings::Schema<PrepConfig>& prep_settings();

// Every .bvh file among `inputs` (files as given, directories searched recursively, sorted).
std::vector<std::string> collect_bvh_files(const std::vector<std::string>& inputs);

// Prepares the takes in parallel (OpenMP); the result does not depend on the thread count.
// Each take is seen through profile_for_doc(take, choice) with config.canonical_leg_length_m,
// so takes of different skeletons mix; its varied copies through the same profile, with the
// body scale of their own legs. The clip set keeps the first take's profile and skeleton.
// Throws std::runtime_error naming the first take that fails.
// `progress(done, total)` is called from the calling thread only.
ClipSet prepare_clips(const std::vector<std::string>& files, const SkeletonChoice& choice,
                      const PrepConfig& config, const std::function<void(int, int)>& progress = {});

// Shard K of N of a preparation, written "K/N" (0 <= K < N).
struct ShardSpec {
  int index = 0, count = 1;
};
// Throws std::invalid_argument naming `text` unless it is "K/N" with 0 <= K < N <= 100000.
ShardSpec parse_shard(const std::string& text);

// Shard K of N of the preparation of `files`: takes K n / N .. (K + 1) n / N - 1 of the n files
// in their order, prepared as prepare_clips prepares them all (window sources numbered in the
// whole list, the rest skeleton of the list's first file), with the shard header and per-take
// moments that merge_shards needs; its statistics are the shard's own. Throws
// std::runtime_error for a shard with no takes (N > n).
ClipSet prepare_shard(const std::vector<std::string>& files, const SkeletonChoice& choice,
                      const PrepConfig& config, ShardSpec shard,
                      const std::function<void(int, int)>& progress = {});

// The clip set of the whole preparation from its N shards, given in any order: byte for byte
// what prepare_clips writes for all the files (windows, labels and per-take moments in take
// order, statistics from the per-take moments added in take order, no shard header).
// `names[i]` names shards[i] in errors: a set that is no shard, a missing or repeated shard, a
// shard of another preparation (count, takes, settings, profile or skeleton differ) throw
// std::runtime_error.
ClipSet merge_shards(std::vector<ClipSet> shards, const std::vector<std::string>& names);

// A text table: per-channel mean and std of the real frames, and the contact share per foot
// joint and content label.
std::string clip_statistics(const ClipSet& clips);

}  // namespace strider::motion

namespace strider::motion {
// Writes each window of `clips` as a BVH under `dir` (created if missing): the source take
// resampled to the clip set's rate (mirrored for mirrored windows), the window's real frames,
// named <take>_<start>[_mirrored].bvh. Returns the number of files written. Throws UsageError,
// before writing any, when a window's file would be one of the takes; std::runtime_error naming
// the path when a directory or file cannot be written.
int export_window_bvh(const ClipSet& clips, const std::string& dir);
}  // namespace strider::motion
