#pragma once
// motion-prep's work: BVH takes -> resampled features -> windows (and mirrored windows) with
// labels from the file names -> normalisation statistics -> a clip set.
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "strider/common/settings.h"
#include "strider/motion/dataset.h"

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

// A profile by name (looked up as DIR/NAME.json) or by path to a .json file.
SkeletonProfile resolve_profile(const std::string& name_or_path, const std::string& profiles_dir);

// How the takes of a run are to be seen (see profile_for_doc).
struct SkeletonChoice {
  std::string name_or_file;  // the user's --skeleton: a profile or a humanoid mapping
  std::string profiles_dir;  // configs/skeletons
  const SkeletonProfile* preferred = nullptr;  // a model's own profile, tried first
  double canonical_leg_length_m = 0;           // body_scale's target (0: scale 1)
};

// The profile to see `doc` (named `source` in errors) through, docs/design.md §12:
// - choice.name_or_file, when given: a profile (resolve_profile) kept as it says, or a humanoid
//   mapping (a JSON object with "bones", as bvh-info --json prints it) applied to the document
//   (apply_mapping, then humanoid_profile);
// - else choice.preferred if the document has its joints, else the first profile in
//   choice.profiles_dir that fits, each with the unit and up axis detect_humanoid measures
//   (so a Bandai take converted to mm and Z up still is a Bandai take);
// - else humanoid_profile of the detected mapping, whatever the joint names.
// body_scale is canonical_leg_length_m / leg_length_m (1 for 0). Throws std::runtime_error
// (HumanoidError for a skeleton that is not a humanoid) naming `source`, with why each way
// failed.
SkeletonProfile profile_for_doc(const BvhDocument& doc, const std::string& source,
                                const SkeletonChoice& choice);
// The first profile in DIR/*.json (by name) that fits `doc`; throws std::runtime_error listing,
// per profile, the joints the document lacks.
SkeletonProfile detect_profile(const BvhDocument& doc, const std::string& source,
                               const std::string& profiles_dir);

// Seeded bone-length factors for the bone-length augmentation: one per profile point, for the
// bone from its parent to it (factors[0], the hips', is 1), log-uniform in
// [1 / (1 + spread), 1 + spread], the same for a left bone and its right counterpart. Drawn from
// a SplitMix64 stream seeded from (take, copy), so a take's copy is the same on every machine.
// Throws std::invalid_argument for a spread outside [0, 1].
std::vector<double> bone_length_factors(const SkeletonProfile& profile, double spread, int take,
                                        int copy);

// Seeded factors for the shoulder augmentation (PrepConfig::shoulder_jitter): {chest to
// clavicle, clavicle to shoulder}, each log-uniform in [1 / (1 + spread), 1 + spread], one pair
// for both sides, from a SplitMix64 stream of its own seeded from (take, copy). Throws
// std::invalid_argument for a spread outside [0, 3].
std::array<double, 2> shoulder_factors(double spread, int take, int copy);

// The take with the profile's bones scaled: factors[j] scales every node on the chain from
// point j's parent (exclusive) down to point j (their OFFSETs and position channels,
// scale_joint_lengths), and the nodes from the root down to the hips point scale by the change
// of leg length (leg_length_m), so that the hips stay at the height the new legs give and the
// feet stay on the floor. Nodes off the profile's chains (fingers, End Sites below the points)
// keep their lengths. `joint_map` is map_profile's. Throws std::invalid_argument for a factor
// count other than the profile's points or a factor that is not finite and positive.
BvhDocument with_bone_lengths(const BvhDocument& doc, const SkeletonProfile& profile,
                              const std::vector<int>& joint_map, const std::vector<double>& factors);

// Seeded turns for the placement augmentation: one per profile point (identity for most), a
// rotation by an angle uniform in [-degrees, degrees] about a random axis for the points whose
// place differs most between rigs (spine, chest, neck, head, clavicles, shoulders, hip sockets,
// toes), mirrored for the second of a left/right pair across the plane between the two (in the
// rest pose, every rotation zero). Identity for a virtual point or a profile not of the shared
// 21 points. Seeded from (take, copy) like bone_length_factors. Throws std::invalid_argument for
// degrees outside [0, 30] or a joint map of another size.
std::vector<quat> placement_turns(const BvhDocument& doc, const SkeletonProfile& profile,
                                  const std::vector<int>& joint_map, double degrees, int take,
                                  int copy);

// The take with each point's mapped joint moved on its parent: its OFFSET and, if it has all
// three, its translation channels turned by turns[j] (in the parent's frame; the joint's own
// rotations, and so the bones below it, stay as they are). A joint with one or two translation
// channels is left as it is. Throws std::invalid_argument for counts other than the profile's.
BvhDocument with_placements(const BvhDocument& doc, const SkeletonProfile& profile,
                            const std::vector<int>& joint_map, const std::vector<quat>& turns);

// The seeded hips shift of a take's varied copy: uniform in [-metres, metres], from (take, copy).
// Throws std::invalid_argument for metres outside [0, 0.3].
double hips_shift_draw(double metres, int take, int copy);

// The seeded playback speed of a take's varied copy: log-uniform in [1 / (1 + spread),
// 1 + spread] (> 1: faster), from a SplitMix64 stream of its own seeded from (take, copy).
// Throws std::invalid_argument for a spread outside [0, 1].
double speed_factor_draw(double spread, int take, int copy);

// The take that copy `copy` of take number `take` is made from, at config.fps: `raw` (the file
// as read) resampled, for a varied copy (copy >= 1) with config.speed_jitter on after its frame
// time is divided by speed_factor_draw, so that it plays faster or slower over fewer or more
// frames. Throws as resample() does.
BvhDocument copy_source(const BvhDocument& raw, const PrepConfig& config, int take, int copy);

// The take with its hips joint moved `metres` (canonical body: file units times
// metres_per_unit and body_scale) along the pelvis, from the hips joint towards the spine point
// in the rest pose, and every child's OFFSET and translation channels moved back by as much: no
// other joint moves in the world, only the hips point's place on the body. Unchanged if the hips
// joint or one of its children has one or two translation channels, or the hips joint none.
// Throws std::invalid_argument for a joint map of another size or a shift that is not finite.
BvhDocument with_hips_shift(const BvhDocument& doc, const SkeletonProfile& profile,
                            const std::vector<int>& joint_map, double metres);

// The shortest period a swing may take (s): a quarter second is a fast punch's out and back;
// and the longest, every swing's upper bound.
inline constexpr double kShortestSwingPeriodS = 0.25, kLongestSwingPeriodS = 4;

// The take with the joints of the upper arm points (profile.left_shoulder, right_shoulder) swung
// by up to arm_degrees and those of the upper leg points (left_hip, right_hip) by up to
// leg_degrees: to each of their rotation channels, in every frame at time t, is added
// c + a sin(2 pi t / T + phi) degrees, with c uniform in [-degrees / 2, degrees / 2], a in
// [0, degrees / 2], T in [shortest_period_s, kLongestSwingPeriodS) s and phi in [0, 2 pi), drawn
// per joint and channel from a SplitMix64 stream seeded from (take, copy) (the same draws
// whatever the angles, scaled by them). The turn stays within the angle and changes smoothly (at
// most pi x degrees / shortest_period_s per second), so a swing is a pose the take never had,
// never a jerk. A virtual point or a joint without three rotation channels is left as it is.
// Throws std::invalid_argument for an angle outside [0, 90], a shortest period outside
// [kShortestSwingPeriodS, kLongestSwingPeriodS] s or a joint map of another size.
BvhDocument with_limb_swing(const BvhDocument& doc, const SkeletonProfile& profile,
                            const std::vector<int>& joint_map, double arm_degrees,
                            double leg_degrees, int take, int copy,
                            double shortest_period_s = 1);

// The same swing, by up to `degrees`, on the joints of the clavicle and elbow points (the parent
// and first child of profile.left_shoulder and right_shoulder) and of the knee and ankle points
// (the child and grandchild of left_hip and right_hip), from a stream of its own. Throws as
// with_limb_swing.
BvhDocument with_joint_swing(const BvhDocument& doc, const SkeletonProfile& profile,
                             const std::vector<int>& joint_map, double degrees, int take,
                             int copy, double shortest_period_s = 1);

// The same swing, by up to `degrees`, on the joints of the torso points: every point between
// the hips and the clavicles' parent (the spine and the chest, the chest included) and the
// chest's children other than the clavicles (the neck), from a stream of its own. Throws as
// with_limb_swing.
BvhDocument with_torso_swing(const BvhDocument& doc, const SkeletonProfile& profile,
                             const std::vector<int>& joint_map, double degrees, int take,
                             int copy, double shortest_period_s = 1);

// Copy `copy` (>= 1) of take number `take` as the augmentation makes it, from its copy_source:
// with_bone_lengths
// (config.proportion_jitter, the shoulders' bones also by shoulder_factors where
// config.shoulder_jitter is on), then with_placements (config.placement_jitter_deg) and
// with_hips_shift (config.hips_shift_m), with_limb_swing (config.arm_swing_deg,
// config.leg_swing_deg), with_joint_swing (config.joint_swing_deg) and with_torso_swing
// (config.torso_swing_deg) where those are on; the same draws on every machine.
BvhDocument varied_take(const BvhDocument& doc, const SkeletonProfile& profile,
                        const std::vector<int>& joint_map, const PrepConfig& config, int take,
                        int copy);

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
