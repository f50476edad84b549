#pragma once
// Any humanoid BVH skeleton seen through the bone roles of the Unity Humanoid convention
// (docs/design.md §12), with the take's world up axis, facing and length unit.
//
// Roles: Hips (the pelvis joint the legs and spine hang from), Spine, Chest, UpperChest, Neck,
// Head, and per side Shoulder (clavicle), UpperArm (shoulder joint), LowerArm (elbow), Hand
// (wrist), UpperLeg (hip socket), LowerLeg (knee), Foot (ankle), Toes (ball of the foot).
// Required: Hips, Spine, Head and per side UpperArm, LowerArm, Hand, UpperLeg, LowerLeg, Foot.
//
// Detection combines three kinds of evidence so that no single one has to be right:
// - topology: the joint where two symmetric long chains (legs) and a third chain (spine) part,
//   the joint higher up the spine where two arms and the neck part; joints at their parent's
//   place (zero-length offset joints such as CMU's LHipJoint) are seen through, chain positions
//   are measured in bone length;
// - geometry, over up to 32 frames of the motion (the rest pose for a file without frames):
//   legs and head point opposite ways from the hips; knees and elbows bend while twist joints
//   stay on their bone's line; the feet point forward; left is up x forward (right-handed), so
//   which chain is left is decided by the body, not by the name;
// - names, tokenised (camelCase, digits, separators `_ . : - space`; prefixes such as
//   `mixamorig:`, `Character1_`, `Bip01 `), with left/right markers in the common forms
//   (Left, L, l prefix, _L, .L, left_) and synonyms across conventions (thigh/upleg/hip,
//   shin/leg/knee/calf, foot/ankle, toe/ball, clavicle/collar/shoulder, arm/upperarm/shldr,
//   forearm/elbow, hand/wrist, spine/chest/abdomen/back, neck, head). A name is evidence only:
//   "shoulder" is a clavicle in Mixamo and an upper arm in SMPL, the position on the chain
//   decides. Helper, prop, twist, finger, face and end (`*_End`, `*Nub`) joints never get a
//   role, so extra joints of those kinds do not move any role.
#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "strider/motion/bvh.h"

namespace strider::motion {

enum class HumanBone : std::uint8_t {
  Hips,
  Spine,
  Chest,
  UpperChest,
  Neck,
  Head,
  LeftShoulder,
  LeftUpperArm,
  LeftLowerArm,
  LeftHand,
  RightShoulder,
  RightUpperArm,
  RightLowerArm,
  RightHand,
  LeftUpperLeg,
  LeftLowerLeg,
  LeftFoot,
  LeftToes,
  RightUpperLeg,
  RightLowerLeg,
  RightFoot,
  RightToes
};
inline constexpr int kHumanBoneCount = 22;
// The Unity name ("Hips", "LeftUpperLeg", ...).
const char* to_string(HumanBone bone);
// The bone with this Unity name (exact spelling), or nothing.
std::optional<HumanBone> human_bone_from_string(std::string_view name);
// Whether Unity requires the bone (see the header comment).
bool is_required(HumanBone bone);

// A world direction along one coordinate axis: axis 0 = X, 1 = Y, 2 = Z, sign +1 or -1.
struct SignedAxis {
  int axis = 1;
  int sign = 1;
  bool operator==(const SignedAxis&) const = default;
};
// "+x", "-y", ...
std::string to_string(SignedAxis a);
// Reads "+x", "-Y", "z" (a missing sign is +). Throws std::invalid_argument naming the text.
SignedAxis signed_axis_from_string(std::string_view text);
// The unit vector of the axis.
vec3 direction(SignedAxis a);

// A mapping from roles to a document's joints, with its up axis, facing and unit: the data
// that bvh-info --json prints and a user may edit and pass back.
struct HumanoidMap {
  SignedAxis up{1, 1};       // feet to head over the take
  SignedAxis forward{2, 1};  // the body's facing in the first frame, perpendicular to up
  double metres_per_unit = 1;
  std::array<std::string, kHumanBoneCount> bones;  // joint names; empty: the role is not mapped
  const std::string& operator[](HumanBone b) const { return bones[static_cast<int>(b)]; }
  std::string& operator[](HumanBone b) { return bones[static_cast<int>(b)]; }
};

// A skeleton that is not a humanoid (or a mapping that does not fit the document): what() is
// "SOURCE: not a humanoid: no BONE: why", or "SOURCE: mapping: what is wrong".
class HumanoidError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Finds the roles, the up axis, the facing and the unit of `doc` (see the header comment).
// Throws HumanoidError naming the first required bone that could not be found. Costs about
// 0.1-0.3 ms for a 20-30 joint skeleton (motion-bench bvh), whatever the number of frames: it
// samples 32 of them.
HumanoidMap detect_humanoid(const BvhDocument& doc, const std::string& source);

// The indices into doc.joints of every role (-1 where not mapped). Throws HumanoidError if a
// named joint does not exist, is an End Site, is named twice, or a required role is missing.
std::array<int, kHumanBoneCount> resolve_bones(const HumanoidMap& map, const BvhDocument& doc,
                                               const std::string& source);

// The up axis, facing and metres per unit that the mapped bones of `map` give over `doc`'s
// motion (as detect_humanoid measures them): up is the axis nearest the mean feet-to-head
// direction; forward the axis perpendicular to up nearest the feet's (else the knees')
// horizontal direction in the first frame; the unit (m, cm, mm, in, ft or CMU's 1/0.45 in)
// the one that puts hip-to-ankle plus hips-to-head bone length nearest 1.25 m. Overwrites
// map.up, map.forward and map.metres_per_unit. Throws HumanoidError as resolve_bones.
void measure_frame(const BvhDocument& doc, HumanoidMap& map, const std::string& source);

// The mapping as JSON: {"up": "+y", "metres_per_unit": 0.01, "forward": "+z",
// "bones": {"Hips": "...", ...}} in role order, unmapped roles left out.
nlohmann::ordered_json to_json(const HumanoidMap& map);
// Reads that object. Keys other than the four, unknown role names, non-string joint names or
// a bad axis throw HumanoidError naming `source` and the key. Missing up, forward or
// metres_per_unit keys stay nullopt in the result's flags (see apply_mapping).
struct HumanoidMapJson {
  HumanoidMap map;
  bool has_up = false, has_forward = false, has_metres_per_unit = false;
};
HumanoidMapJson humanoid_map_from_json(const nlohmann::json& j, const std::string& source);

// A user's mapping instead of detection: validates it against `doc` (resolve_bones) and fills
// in up, forward and metres_per_unit that the JSON leaves out by measure_frame. Throws
// HumanoidError naming `source` (the mapping file) for a bad mapping.
HumanoidMap apply_mapping(const BvhDocument& doc, const nlohmann::json& mapping,
                          const std::string& source);

}  // namespace strider::motion
