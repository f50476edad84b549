// The profile of any humanoid skeleton from its mapping (features.h humanoid_profile).
#include <cmath>

#include "strider/motion/features.h"
#include "strider/motion/kinematics.h"

namespace strider::motion {

namespace {

// Where a point the skeleton lacks sits on a typical body, as shares of the leg length (hip
// socket to ankle) or of the distance between two joints. Conventions differ widely (e.g. a
// clavicle joint halfway to the middle in Bandai's skeleton, at the neck in CMU's, Xia's and
// m21's); these are round values between them, measured on the four shared skeletons.
constexpr double kToeAhead = 0.11;        // toe ahead of the ankle, of the leg length
constexpr double kToeBelow = 0.09;        // toe below the ankle, of the leg length
constexpr double kClavicleInward = 0.75;  // clavicle from the shoulder joint to the middle
constexpr double kClavicleBelow = 0.04;   // clavicle below the shoulder joints, of the leg
constexpr double kNeckBelowHead = 0.15;   // neck below the head joint, of the leg length
constexpr double kChestUpTheSpine = 0.6;  // chest from the spine towards the neck

using Bone = HumanBone;

}  // namespace

SkeletonProfile humanoid_profile(const HumanoidMap& map, const BvhDocument& doc,
                                 const std::string& source) {
  const auto bones = resolve_bones(map, doc, source);
  auto node = [&](Bone b) { return bones[static_cast<std::size_t>(b)]; };
  // The shared order of the 21 points (features.h), by role; the chest point is the upper
  // chest where there is one.
  const Bone chest = node(Bone::UpperChest) >= 0 ? Bone::UpperChest : Bone::Chest;
  const std::array<Bone, kSharedPoints> roles = {
      Bone::Hips,          Bone::Spine,         chest,
      Bone::Neck,          Bone::Head,          Bone::LeftShoulder,
      Bone::LeftUpperArm,  Bone::LeftLowerArm,  Bone::LeftHand,
      Bone::RightShoulder, Bone::RightUpperArm, Bone::RightLowerArm,
      Bone::RightHand,     Bone::LeftUpperLeg,  Bone::LeftLowerLeg,
      Bone::LeftFoot,      Bone::LeftToes,      Bone::RightUpperLeg,
      Bone::RightLowerLeg, Bone::RightFoot,     Bone::RightToes};

  std::vector<quat> rotation(doc.joints.size());
  std::vector<vec3> position(doc.joints.size());
  if (doc.frame_count > 0) {
    forward_kinematics_frame(doc, 0, rotation.data(), position.data());
  } else {
    BvhDocument rest = doc;
    rest.frame_count = 1;
    rest.motion.assign(std::size_t(doc.channel_count), 0.0);
    forward_kinematics_frame(rest, 0, rotation.data(), position.data());
  }
  auto at = [&](Bone b) { return position[std::size_t(node(b))]; };
  const vec3 up = direction(map.up), forward = direction(map.forward);
  const double leg = (length(at(Bone::LeftUpperLeg) - at(Bone::LeftLowerLeg)) +
                      length(at(Bone::LeftLowerLeg) - at(Bone::LeftFoot)) +
                      length(at(Bone::RightUpperLeg) - at(Bone::RightLowerLeg)) +
                      length(at(Bone::RightLowerLeg) - at(Bone::RightFoot))) /
                     2;
  if (!(leg > 0)) throw HumanoidError(source + ": mapping: the legs have no length");

  SkeletonProfile p;
  p.name = "humanoid";
  p.metres_per_unit = map.metres_per_unit;
  p.up = map.up;
  p.contacts = {15, 16, 19, 20};
  p.left_hip = 13, p.right_hip = 17, p.left_shoulder = 6, p.right_shoulder = 10;
  bool any_virtual = false;
  for (std::size_t j = 0; j < kSharedPoints; ++j) {
    const Bone role = roles[j];
    p.parents.push_back(kSharedParents[j]);
    if (const int n = node(role); n >= 0) {
      p.joints.push_back(doc.joints[std::size_t(n)].name);
      p.anchors.push_back(p.joints.back());
      p.offsets.push_back({});
      continue;
    }
    // No joint: the anchor is the joint the point's own child hangs from (a clavicle's shoulder
    // joint, a neck's head), else the point's parent (a toe's ankle).
    any_virtual = true;
    int anchor = -1;
    vec3 x;
    const vec3 arms_middle = (at(Bone::LeftUpperArm) + at(Bone::RightUpperArm)) * 0.5;
    switch (role) {
      case Bone::LeftToes:
      case Bone::RightToes: {
        const Bone foot = role == Bone::LeftToes ? Bone::LeftFoot : Bone::RightFoot;
        anchor = node(foot);
        x = at(foot) + forward * (kToeAhead * leg) - up * (kToeBelow * leg);
        break;
      }
      case Bone::LeftShoulder:
      case Bone::RightShoulder: {
        const Bone arm = role == Bone::LeftShoulder ? Bone::LeftUpperArm : Bone::RightUpperArm;
        anchor = doc.joints[std::size_t(node(arm))].parent;
        x = at(arm) + (arms_middle - at(arm)) * kClavicleInward - up * (kClavicleBelow * leg);
        break;
      }
      case Bone::Neck:
        anchor = doc.joints[std::size_t(node(Bone::Head))].parent;
        x = at(Bone::Head) - up * (kNeckBelowHead * leg);
        break;
      default: {  // the chest
        anchor = node(Bone::Spine);
        const vec3 top = node(Bone::Neck) >= 0 ? at(Bone::Neck) : arms_middle;
        x = at(Bone::Spine) + (top - at(Bone::Spine)) * kChestUpTheSpine;
        break;
      }
    }
    if (anchor < 0) anchor = node(Bone::Hips);
    const std::string& anchor_name = doc.joints[std::size_t(anchor)].name;
    p.joints.push_back(std::string("(") + to_string(role) + ")");
    p.anchors.push_back(anchor_name);
    p.offsets.push_back(
        rotate(conjugate(rotation[std::size_t(anchor)]), x - position[std::size_t(anchor)]));
  }
  if (!any_virtual) p.anchors.clear(), p.offsets.clear();
  return p;
}

}  // namespace strider::motion
