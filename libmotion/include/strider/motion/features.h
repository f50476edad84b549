#pragma once
// Skeleton profiles and the network's view of a take (DESIGN §3): per frame, the root-local
// positions of the reference point and the J profile joints, the root's local velocity and
// turning rate, and four foot contacts.
//
// Channel layout for J joints (J = 21 gives d = 73):
//   [0, 3(J+1))        local x, y, z of the reference point, then of each profile joint (metres)
//   3(J+1), +1         root velocity along local x and z (metres per frame)
//   3(J+1) + 2         turning rate about +Y (radians per frame)
//   3(J+1) + 3 .. +6   contacts: left ankle, left toe, right ankle, right toe (0 or 1)
#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "strider/motion/bvh.h"

namespace strider::motion {

struct SkeletonProfile {
  std::string name;
  double metres_per_unit = 1;
  std::vector<std::string> joints;  // the J feature joints, parents before children
  std::vector<int> parents;         // index into joints, -1 for the first (hips)
  std::array<int, 4> contacts{};    // left ankle, left toe, right ankle, right toe (into joints)
  int left_hip = 0, right_hip = 0, left_shoulder = 0, right_shoulder = 0;
  int channels() const { return 3 * (int(joints.size()) + 1) + 7; }
};

// Reads a profile (configs/skeletons/*.json). Throws std::runtime_error naming the file and
// what is wrong (unknown parent, a contact or facing joint not among the joints, ...).
SkeletonProfile load_profile(const std::string& path);
// The same from a parsed JSON object; `source` names it in errors.
SkeletonProfile profile_from_json(const nlohmann::json& j, const std::string& source);
// The profile as the JSON object load_profile reads (profile_from_json(profile_to_json(p)) == p).
nlohmann::ordered_json profile_to_json(const SkeletonProfile& profile);

// Indices into doc.joints of the profile's joints. Throws std::runtime_error listing every
// profile joint the document lacks.
std::vector<int> map_profile(const SkeletonProfile& profile, const BvhDocument& doc,
                             const std::string& source);

struct FeatureOptions {
  double reference_sigma = 3;  // frames, Gaussian smoothing of the reference point
  double facing_sigma = 20;    // frames, Gaussian smoothing of the facing direction
  double position_sigma =
      0;  // frames, Gaussian smoothing of the joint positions first (noisy input)
  double contact_speed = 1.0;  // m/s: a foot joint slower than this ...
  double contact_height_ankle = 0.18,
         contact_height_toe = 0.10;  // ... and lower than this is planted
};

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
// the profile's left/right joint pairs as index pairs into the profile joints.
std::vector<std::pair<int, int>> profile_mirror_pairs(const SkeletonProfile& profile);
void mirror_features(Features& features, const std::vector<std::pair<int, int>>& pairs);

}  // namespace strider::motion
