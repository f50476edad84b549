#pragma once
// The network's view of a take (docs/design.md §3): per frame, the root-local positions of the
// reference point and the J profile joints, the root's local velocity and turning rate, and four
// foot contacts, seen through a skeleton profile (profile.h).
// The channel layout is FeatureLayout's (feature_layout.h).
#include <utility>
#include <vector>

#include "strider/motion/bvh.h"
#include "strider/motion/profile.h"

namespace strider::motion {

struct FeatureOptions {
  double reference_sigma = 3;  // frames, Gaussian smoothing of the reference point
  double facing_sigma = 20;    // frames, Gaussian smoothing of the facing direction
  double position_sigma =
      0;  // frames, Gaussian smoothing of the joint positions first (noisy input)
  double contact_speed = 1.0;  // m/s: a foot joint slower than this ...
  double contact_height_ankle = 0.18,
         contact_height_toe = 0.10;  // ... and lower than this is planted
};

// The planted-foot rule (features, the renderer's planted feet, repair's relabelling): foot
// contact k (0 left ankle, 1 left toe, 2 right ankle, 3 right toe) is planted when the joint is
// slower than options.contact_speed (m/s) and lower than its height limit (m: ankle or toe).
inline bool is_planted(int k, double speed_m_s, double height_m, const FeatureOptions& options) {
  const double limit = k % 2 == 0 ? options.contact_height_ankle : options.contact_height_toe;
  return speed_m_s < options.contact_speed && height_m < limit;
}

// Features of a take at its own frame rate (resample first for another rate): frames - 1 rows
// of profile.channels() values, row-major. Also returns, per frame, the yaw (radians) that
// turns the facing direction onto +Z and the reference point, for going back to the world.
struct Features {
  int frames = 0, channels = 0;
  std::vector<double> values;   // frames x channels
  std::vector<double> yaw;      // frames + 1 entries: the source frames' facing yaw
  std::vector<vec3> reference;  // frames + 1 entries: the source frames' reference point (m)
  double* row(int f) { return values.data() + std::size_t(f) * channels; }
  const double* row(int f) const { return values.data() + std::size_t(f) * channels; }
};
// Throws std::invalid_argument (checked by check_feature_options) for a sigma that is not
// finite or outside [0, kMaxSigmaFrames], or contact thresholds that are not finite.
Features compute_features(const BvhDocument& doc, const SkeletonProfile& profile,
                          const std::vector<int>& joint_map, const FeatureOptions& options = {});

// `x` smoothed along time by a Gaussian of `sigma` samples (none for sigma <= 0), its ends
// clamped to the first and last value; the work is bounded by x.size() times min(x.size(),
// 8 sigma + 1).
std::vector<double> smooth_in_time(const std::vector<double>& x, double sigma);

// The widest Gaussian smoothing, in frames: 1000 (17 s at 60 fps; wider is flat over a take).
inline constexpr double kMaxSigmaFrames = 1000;
// Throws std::invalid_argument naming the option for a sigma that is not finite or outside
// [0, kMaxSigmaFrames] frames, or a contact threshold that is not finite.
void check_feature_options(const FeatureOptions& options);

// World positions (metres) of the reference point and the J joints for every feature row:
// rows x (J + 1), from integrating the root motion from the start yaw and reference point.
std::vector<vec3> world_positions(const Features& features, int joints, double start_yaw,
                                  vec3 start_reference);

// The features of the mirrored take (left and right swapped, x negated, turning negated), given
// the profile's left/right joint pairs as index pairs into the profile joints
// (profile_mirror_pairs).
void mirror_features(Features& features, const std::vector<std::pair<int, int>>& pairs);

}  // namespace strider::motion
