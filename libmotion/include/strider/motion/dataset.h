#pragma once
// Training windows cut from features, and the normalisation of docs/design.md §3 (points 7 and 8).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "strider/motion/edit.h"
#include "strider/motion/features.h"

namespace strider::motion {

// One window: channels x frames (the network's layout), float, and a per-frame mask that is 1
// on real frames and 0 on padding.
struct Window {
  int source = 0;  // index of the take it came from
  int start = 0;   // first feature row of the take in this window
  int channels = 0, frames = 0;
  std::vector<float> values;  // channels x frames
  std::vector<float> mask;    // frames
};

// Windows of `window` rows every `stride` rows, the last one reaching the end of the take; a
// window that runs past the end (or a take shorter than a window) is padded by repeating the
// last real row with root velocity and turning set to 0.
std::vector<Window> make_windows(const Features& features, int source, int window = 240,
                                 int stride = 120);

// Per-channel mean over real frames; one std shared by all position channels; each root-motion
// channel its own std; contacts mean 0.5, std 0.5.
struct Normalisation {
  std::vector<double> mean, std;
};
Normalisation compute_normalisation(const std::vector<Window>& windows);

// Per-channel sums over the real frames of some windows, in double: what a normalisation is
// computed from, kept per take so that shards prepared apart merge into exactly the statistics
// of one run (the same sums, added in the same order).
struct Moments {
  double frames = 0;
  std::vector<double> sum, squares;  // per channel: sum of values, sum of squared values
};
// The moments of windows [from, to) of `windows` (all of one channel count).
Moments window_moments(const std::vector<Window>& windows, std::size_t from, std::size_t to);
// The normalisation of the moments added in order; throws std::invalid_argument for none, for
// channel counts that differ or for no real frames.
Normalisation normalisation_of(const std::vector<Moments>& moments);
// (x - mean) / std in place, padding included.
void normalise(Window& w, const Normalisation& n);
void denormalise(Window& w, const Normalisation& n);

// corrupt()'s corruption (edit.h) as the features see it, so that a manifold can be trained to
// undo it (a denoising objective, docs/design.md §4). `w` is un-normalised, in the layout of
// parents.size() joints (parents before children, -1 for the first). In every real frame, each
// joint but the first with points below it turns them about itself by Euler angles of
// noise_degrees sigma each, parents first; then in round(spike_share * real frames) distinct real
// frames one such joint (uniform) turns them by +-spike_degrees about each axis (signs uniform).
// The reference point, trajectory and contact channels are untouched. A rig's joints between the
// points are not modelled: their rotations fold into the points'. Drawn from one splitmix64
// stream seeded with corruption.seed (corruption.root is ignored: the first joint never turns).
// Throws std::invalid_argument for a window whose shape is not that layout's, parents out of
// order, or corruption settings that corrupt() refuses.
void corrupt_window(Window& w, const std::vector<int>& parents, const Corruption& corruption);

}  // namespace strider::motion

namespace strider::motion {

// Where a window came from.
struct ClipLabel {
  std::string file;     // the source take (path as given)
  std::string content;  // e.g. "walk", from the file name (empty if the name does not match)
  std::string style;    // e.g. "elderly"
  int start = 0;        // first feature row of the take
  bool mirrored = false;
  int proportions = 0;  // 0: the take's own bone lengths; k: its k-th varied copy (augment.h)
};

// A prepared data set: windows in the network's layout with masks, labels and normalisation.
// Stored as a tensor file (strider/common/tensor_file.h) with the magic "STRIDRCL": tensors
// "windows" [N, channels, window] and "mask" [N, window] (not normalised), "stats.mean" and
// "stats.std" [channels], and from format 2 "stats.takes" [takes, 1 + 2 channels] (each take's
// Moments: frames, sums, sums of squares); meta: profile, profile_definition, skeleton, fps,
// window, stride, channels, config, labels, and "shard" for one shard of a sharded preparation.
struct ClipSet {
  std::string profile;
  // The profile itself (profile_to_json) and the first take's skeleton as BVH text (its first
  // frame only), so a model trained on the set can write motion with no input file.
  // Empty in clip sets written before they were stored.
  nlohmann::ordered_json profile_definition;
  std::string skeleton;
  double fps = 60;
  int window = 240, stride = 120, channels = 0;
  nlohmann::ordered_json config = nlohmann::ordered_json::object();
  std::vector<Window> windows;
  std::vector<ClipLabel> labels;  // one per window
  Normalisation stats;
  // The moments of each take of the set, in take order (empty in a format 1 file).
  std::vector<Moments> take_moments;
  // Shard `index` of `count` (count 0: the set is whole) holds takes first_take ..
  // first_take + take_moments.size() - 1 of the `takes` of the whole preparation.
  struct Shard {
    int index = 0, count = 0, first_take = 0, takes = 0;
  } shard;
};
void save_clips(const ClipSet& clips, const std::string& path);
// What a clip set's header may say: frame rate, window length (even: the networks pool pairs of
// frames).
inline constexpr double kMaxClipFps = 1000;
inline constexpr int kMinClipWindow = 2, kMaxClipWindow = 100000;
// Throws TensorFileError naming the file for a damaged or foreign file: a header whose fps,
// window, stride or channels are out of range or disagree with the feature layout
// 3 * (J + 1) + 7 of its profile (J joints) or with the tensors' shapes, NaN or Inf values, a mask
// outside [0, 1], statistics that are not finite with a positive std.
ClipSet load_clips(const std::string& path);
// The bytes of the clip set file, and a clip set from them (`source` names it in errors), as
// save_clips and load_clips write and read them: how shards travel between MPI ranks.
std::string serialize_clips(const ClipSet& clips);
ClipSet parse_clips(const std::string& bytes, const std::string& source);

// The share of the clip set's window frames that are padding (mask 0), 0 for no windows.
double padding_share(const ClipSet& clips);

}  // namespace strider::motion
