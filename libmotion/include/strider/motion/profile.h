#pragma once
// Skeleton profiles (docs/design.md §3, §12): how the features see one skeleton family, where
// a profile comes from (a file of configs/skeletons, a humanoid mapping, detection) and the
// measures taken through it (positions in the features' frame, leg length, left/right pairs).
#include <array>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "strider/motion/bvh.h"
#include "strider/motion/feature_layout.h"
#include "strider/motion/humanoid.h"

namespace strider::motion {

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

// The profile's left/right point pairs as index pairs into profile.joints, the earlier first: the
// arms (5-8 with 9-12) and legs (13-16 with 17-20) of the shared order for a profile of
// kSharedPoints points, else the points whose names are each other's counterpart_names (edit.h).
std::vector<std::pair<int, int>> profile_mirror_pairs(const SkeletonProfile& profile);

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

// The body scale that gives `doc`'s legs (leg_length_m, as `profile` maps them through
// `joint_map`) the length canonical_leg_length_m: their ratio, 1 for a canonical length of 0.
// Throws std::runtime_error as leg_length_m.
double body_scale_of(const BvhDocument& doc, const SkeletonProfile& profile,
                     const std::vector<int>& joint_map, double canonical_leg_length_m);

}  // namespace strider::motion
