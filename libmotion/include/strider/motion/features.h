#pragma once
// Skeleton profiles and the network's view of a take (docs/design.md §3): per frame, the root-local
// positions of the reference point and the J profile joints, the root's local velocity and
// turning rate, and four foot contacts.
// The channel layout is FeatureLayout's.
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "strider/motion/bvh.h"
#include "strider/motion/humanoid.h"

namespace strider::motion {

// The network's view of a frame for J joints, built from named blocks with a running offset:
//   positions   3 (J + 1)  local x, y, z of the reference point, then of each profile joint (m)
//   root        3          root velocity along local x and z (m/frame), turning about +Y
//                          (rad/frame)
//   contacts    4          left ankle, left toe, right ankle, right toe (0 or 1)
// The root and contact blocks together are the 7 trajectory channels (the regressor's input).
struct FeatureLayout {
  static constexpr int kRootChannels = 3, kContactChannels = 4;
  static constexpr int kTrajectoryChannels = kRootChannels + kContactChannels;
  int joints = 0;                             // J
  int positions = 0, root = 0, contacts = 0;  // the first channel of each block
  int channels = 0;                           // all of them: 3 (J + 1) + 7 (73 for J = 21)

  explicit FeatureLayout(int joint_count) : joints(joint_count) {
    int offset = 0;
    auto block = [&](int size) {
      const int start = offset;
      offset += size;
      return start;
    };
    positions = block(3 * (joints + 1));
    root = block(kRootChannels);
    contacts = block(kContactChannels);
    channels = offset;
    if (joints < 1 || channels != 3 * (joints + 1) + kTrajectoryChannels)
      throw std::logic_error("feature layout: bad joint count " + std::to_string(joint_count));
  }
  // The layout of `channel_count` channels; throws std::invalid_argument unless it is
  // 3 (J + 1) + 7 for some J >= 1.
  static FeatureLayout of_channels(int channel_count) {
    const int rest = channel_count - kTrajectoryChannels;
    if (rest < 6 || rest % 3 != 0)
      throw std::invalid_argument(std::to_string(channel_count) +
                                  " channels are not a feature layout (3 (J + 1) + 7)");
    return FeatureLayout(rest / 3 - 1);
  }
  int point(int p) const { return positions + 3 * p; }  // x of point p: 0 reference, j + 1 joint j
  int position(int j) const { return point(j + 1); }    // x of profile joint j
  int root_vx() const { return root; }
  int root_vz() const { return root + 1; }
  int turning() const { return root + 2; }
  int contact(int k) const { return contacts + k; }  // k: left ankle, left toe, right ankle, toe
  int trajectory() const { return root; }            // first of the 7 trajectory channels
};

// How the features see one skeleton family (docs/design.md §3, §12): J named points, parents
// before children, in the order and meaning every profile shares (hips, spine, chest, neck, head,
// per arm clavicle, shoulder, elbow, wrist, per leg hip, knee, ankle, toe), and the frame they
// are measured in: metres, Y up, the body scaled to the model's canonical leg length.
struct SkeletonProfile {
  std::string name;
  double metres_per_unit = 1;
  SignedAxis up{1, 1};              // the file's up axis; positions are turned from it onto +Y
  double body_scale = 1;            // canonical metres per metre of this body (1: as it is)
  std::vector<std::string> joints;  // the J feature points' names, parents before children
  std::vector<int> parents;         // index into joints, -1 for the first (hips)
  std::array<int, 4> contacts{};    // left ankle, left toe, right ankle, right toe (into joints)
  int left_hip = 0, right_hip = 0, left_shoulder = 0, right_shoulder = 0;
  // A point the skeleton has no joint for (a toe, clavicle, neck or chest it lacks) is fixed to
  // another joint, its anchor, at an offset in the anchor's frame (file units). Empty when
  // every point is a joint of its own name; else J entries (the point's own name and a zero
  // offset for a real joint).
  std::vector<std::string> anchors;
  std::vector<vec3> offsets;
  FeatureLayout layout() const { return FeatureLayout(int(joints.size())); }
  int channels() const { return layout().channels; }
  // The BVH joint point j is measured on.
  const std::string& anchor(int j) const {
    return anchors.empty() ? joints[std::size_t(j)] : anchors[std::size_t(j)];
  }
  // Whether point j has no joint of its own.
  bool is_virtual(int j) const {
    return !anchors.empty() && anchors[std::size_t(j)] != joints[std::size_t(j)];
  }
};

// The number of points of the shared order (SkeletonProfile) and their parents.
inline constexpr std::size_t kSharedPoints = 21;
inline constexpr std::array<int, kSharedPoints> kSharedParents = {
    -1, 0, 1, 2, 3, 2, 5, 6, 7, 2, 9, 10, 11, 0, 13, 14, 15, 0, 17, 18, 19};

// Reads a profile (configs/skeletons/*.json). Throws std::runtime_error naming the file and
// what is wrong (unknown parent, a contact or facing joint not among the joints, ...).
SkeletonProfile load_profile(const std::string& path);
// The same from a parsed JSON object; `source` names it in errors.
SkeletonProfile profile_from_json(const nlohmann::json& j, const std::string& source);
// The profile as the JSON object load_profile reads (profile_from_json(profile_to_json(p)) == p).
nlohmann::ordered_json profile_to_json(const SkeletonProfile& profile);

// Indices into doc.joints of the profile's joints (of their anchors). Throws std::runtime_error
// listing every profile joint the document lacks.
std::vector<int> map_profile(const SkeletonProfile& profile, const BvhDocument& doc,
                             const std::string& source);

// Per frame, the profile's points as the features see them: turned from profile.up onto +Y,
// in metres times `scale` (profile.body_scale for features; 1 for measures in real metres).
// frames x J, frame-major. `joint_map` is map_profile's.
std::vector<vec3> profile_positions(const BvhDocument& doc, const SkeletonProfile& profile,
                                    const std::vector<int>& joint_map, double scale);
// A point of the features' frame (profile_positions with profile.body_scale) in the file's own
// world coordinates and units.
vec3 to_file_coordinates(const SkeletonProfile& profile, vec3 feature_point);

// The body's leg length: hip socket to knee plus knee to ankle (profile points 13-15 and
// 17-19 through the contacts' parents), metres, mean of both legs, in the document's first
// frame. Throws std::runtime_error if the legs have no length.
double leg_length_m(const BvhDocument& doc, const SkeletonProfile& profile,
                    const std::vector<int>& joint_map);

// The profile of a humanoid skeleton from its mapping (humanoid.h): the 21 shared points from
// the mapped bones (the chest point is UpperChest where mapped, else Chest), named by the
// document's joints, with the mapping's unit and up axis. Where the mapping names a spine, a
// chest and a neck, those three points are instead the joints between the hips and the head
// nearest 0.331, 0.520 and 0.864 of that chain's length (the Bandai skeleton's places), at
// distinct places, the chest's above both arms: rigs that put their first spine joint on the
// hips or their neck joint on the chest then give the torso points the model knows. A role the
// mapping leaves out is a point fixed to the nearest joint above it at the place such joints
// have on a typical body, measured in the document's first frame: a toe ahead of and below the
// ankle, a clavicle between the shoulder joint and the body's middle, a neck between the chest
// and the head, a chest up the spine. Throws HumanoidError as resolve_bones.
SkeletonProfile humanoid_profile(const HumanoidMap& map, const BvhDocument& doc,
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
// the profile's left/right joint pairs as index pairs into the profile joints.
std::vector<std::pair<int, int>> profile_mirror_pairs(const SkeletonProfile& profile);
void mirror_features(Features& features, const std::vector<std::pair<int, int>>& pairs);

}  // namespace strider::motion
