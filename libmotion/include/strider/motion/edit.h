#pragma once
// Whole-document edits: resampling, left/right mirroring, trimming, unit scaling, a change of
// up axis and seeded corruption (the repair benchmark). Each returns a document with the same
// joint tree and channel layout as its input.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "strider/motion/bvh.h"
#include "strider/motion/humanoid.h"

namespace strider::motion {

// The frame time resampling works with: a Frame Time that is a rounded integer rate (0.0333333,
// .0083333) is taken as that rate exactly (1/30, 1/120 s), so that source frames keep their
// place over long takes instead of drifting by the rounding; any other frame time as written.
double source_frame_time(const BvhDocument& doc);

// The highest frame rate resampling (bvh-edit --fps, motion-prep, motion-synth --fps) makes.
inline constexpr double kMaxFps = 1000;
// The most motion values (frames x channels) a resampled document may hold: 2^27 (1 GiB).
inline constexpr long long kMaxResampleValues = 1LL << 27;

// Resamples to `fps` frames per second over the same duration: the new frame m sits at time
// m / fps (source frame f at f * source_frame_time); rotations of joints with three rotation
// channels are slerped and written back in the joint's own order, continuous with the source
// angles; other channels are interpolated linearly. A new frame that falls on a source frame copies
// it exactly. Throws std::invalid_argument for fps <= 0 or above kMaxFps, a document without
// frames, or an output of more than kMaxResampleValues motion values (frames x channels).
BvhDocument resample(const BvhDocument& doc, double fps);
// The document itself when it already runs at `fps` (within 1e-6 relative), else resample().
BvhDocument at_frame_rate(const BvhDocument& doc, double fps);

// Candidate names of the left/right counterpart of a joint name, in order of preference
// (the spellings listed at mirror_pairs). Only names that exist should be taken.
std::vector<std::string> counterpart_names(const std::string& name);

// For every node, the index of its left/right counterpart (itself when it has none). Names
// pair by the usual spellings: Left/Right, left/right, LEFT/RIGHT anywhere in the name, and
// an L or R prefix or suffix set off by '_', '.', ':' or a case change (LHip, Hand_L, l_foot).
// End Sites pair with the End Site of the parent's counterpart.
std::vector<int> mirror_pairs(const BvhDocument& doc);

// The mirror image across the YZ plane (x -> -x), joints swapped with their counterparts:
// OFFSETs, position and rotation channels. For a skeleton whose counterparts have mirrored
// OFFSETs only the motion changes, and the world position of each node becomes the reflected
// world position of its counterpart in the source.
BvhDocument mirror(const BvhDocument& doc);

// Frames [begin, end) of the document. Throws std::invalid_argument if the range is empty or
// outside 0..frame_count.
BvhDocument trim(const BvhDocument& doc, int begin, int end);

struct FrameRange {
  int begin = 0;
  int end = 0;
};
// Parses "A:B" (half-open, zero-based; either side may be empty; negative values count from
// the end, as in Python) against a document of `frame_count` frames. Throws
// std::invalid_argument with a message naming the text.
FrameRange parse_frame_range(const std::string& text, int frame_count);

// Multiplies every length (OFFSETs and position channels) by `factor`. Throws
// std::invalid_argument, changing nothing, for a factor that is not finite and positive or that
// would make a length beyond kMaxCoordinate (bvh.h).
void scale_lengths(BvhDocument& doc, double factor);
// Multiplies each node's lengths (its OFFSET and its position channels) by factors[node], one
// factor per node of doc.joints (End Sites included). Throws std::invalid_argument, changing
// nothing, for a factor count other than doc.joints.size(), a factor that is not finite and
// positive, or a length that would go beyond kMaxCoordinate.
void scale_joint_lengths(BvhDocument& doc, const std::vector<double>& factors);

// The rotations of every joint with three rotation channels smoothed along time, robustly: a
// Gaussian of `sigma_frames` over the frame's quaternions (each on the hemisphere of the one
// before), then again without the frames that lie more than `outlier_factor` times the median
// deviation (and at least 1 degree) off that first smoothing, so that an isolated spike is
// dropped instead of spread over its neighbours. Written back in each joint's own order,
// continuous with its source angles; position channels and joints with fewer rotation channels
// are kept. Work: frames x joints x (8 sigma + 1). Throws std::invalid_argument for a sigma
// that is not finite or outside [0, 1000] or a factor that is not finite and positive.
BvhDocument smooth_rotations(const BvhDocument& doc, double sigma_frames,
                             double outlier_factor = 3);

// The documented, seeded corruption the repair is measured against (docs/design.md §5): Gaussian
// noise of noise_degrees (sigma) on every rotation channel of every non-root joint (the root's
// too when `root`) in every frame; then, in round(spike_share * frames) distinct frames, one of
// those joints (chosen uniformly) gets +-spike_degrees on each of its rotation channels (each
// sign chosen uniformly). Position channels are never touched. Everything is drawn from one
// splitmix64 stream seeded with `seed`, so a seed gives the same file on every machine.
struct Corruption {
  double noise_degrees = 3;
  double spike_share = 0.02;
  double spike_degrees = 30;
  std::uint64_t seed = 1;
  bool root = false;  // also corrupt the root joint's rotation channels
};
// Throws std::invalid_argument for noise or spike degrees that are not finite or outside
// [0, 1e6], or a spike share outside [0, 1] (check_corruption).
void check_corruption(const Corruption& corruption);
BvhDocument corrupt(const BvhDocument& doc, const Corruption& corruption);

// The rotation taking direction `from` onto `to` that change_up_axis uses: none when equal, a
// quarter turn about from x to when perpendicular, a half turn about the lowest-numbered
// other axis when opposite.
quat up_axis_rotation(SignedAxis from, SignedAxis to);

// The same motion in coordinates where `to` is up instead of `from`: every OFFSET (End Sites
// too) and position channel is turned by up_axis_rotation, every joint's rotation is conjugated
// by it, and the channel layout stays as it was (rotations are re-expressed in each joint's own
// Euler order, continuous from frame to frame). Offsets and positions change exactly (the turn
// permutes and negates coordinates); angles to within rounding, and the world positions are
// the turned ones. Throws std::invalid_argument if a joint's position channels or a joint with
// one or two rotation channels cannot hold the turned values.
BvhDocument change_up_axis(const BvhDocument& doc, SignedAxis from, SignedAxis to);

// bvh-edit --up / --units: the document turned to the up axis `up` (change_up_axis) and scaled
// to `metres_per_unit` metres per file unit (scale_lengths), each only where given, from the
// up axis and unit that detect_humanoid finds in it. Throws HumanoidError naming `source` if
// the file is not a humanoid, std::invalid_argument as change_up_axis or for a unit <= 0.
BvhDocument convert_up_and_units(const BvhDocument& doc, const std::string& source,
                                 std::optional<SignedAxis> up,
                                 std::optional<double> metres_per_unit);

}  // namespace strider::motion
