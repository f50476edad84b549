// The profile of any humanoid skeleton from its mapping (features.h humanoid_profile).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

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
// Where the spine, chest and neck points sit along the chain from the hips to the head joint,
// as shares of its length: the Bandai skeleton's (15.7, 24.7 and 41.0 of 47.6 cm). Rigs place
// their spine joints very differently (Xia's and CMU's first spine joint sits on the hips, their
// neck joint on the chest), so the names alone give the features torso points up to 18 cm from
// where the model learnt them; the chain's joints nearest these places are taken instead.
constexpr std::array<double, 3> kTorsoShares = {0.331, 0.520, 0.864};

using Bone = HumanBone;

// The three joints strictly between `hips` and `head` (on head's chain of parents) that sit
// nearest kTorsoShares of the chain's length, in order, at distinct places (of joints at one
// place, the upper one: the others' siblings hang from it), the chest's at or above where the
// arms branch off; empty when there are not three such places.
std::vector<int> torso_joints(const BvhDocument& doc, const std::vector<vec3>& position, int hips,
                              int head, std::array<int, 2> arms) {
  std::vector<int> chain;  // hips' child ... head, top down
  for (int n = head; n != hips; n = doc.joints[std::size_t(n)].parent) {
    if (n < 0) return {};
    chain.push_back(n);
  }
  std::reverse(chain.begin(), chain.end());
  std::vector<double> along(chain.size());
  double total = 0;
  vec3 last = position[std::size_t(hips)];
  for (std::size_t i = 0; i < chain.size(); ++i) {
    total += length(position[std::size_t(chain[i])] - last);
    along[i] = total;
    last = position[std::size_t(chain[i])];
  }
  if (!(total > 0)) return {};
  std::vector<int> candidates;  // indices into chain, the head excluded
  for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
    const double before = candidates.empty() ? 0 : along[std::size_t(candidates.back())];
    if (along[i] - before > 1e-3 * total) candidates.push_back(int(i));
  }
  // A place on the head itself is no torso point either.
  while (!candidates.empty() && along.back() - along[std::size_t(candidates.back())] <= 1e-3 * total)
    candidates.pop_back();
  // The chest point carries the clavicles: it must be above both arms' chains.
  auto above_arms = [&](std::size_t i) {
    for (int arm : arms) {
      int n = arm;
      while (n >= 0 && n != chain[i]) n = doc.joints[std::size_t(n)].parent;
      if (n < 0) return false;
    }
    return true;
  };
  const std::size_t m = candidates.size();
  if (m < 3) return {};
  double best = std::numeric_limits<double>::infinity();
  std::array<std::size_t, 3> pick{};
  auto cost = [&](std::size_t c, int k) {
    return std::fabs(along[std::size_t(candidates[c])] / total - kTorsoShares[std::size_t(k)]);
  };
  for (std::size_t b = 1; b + 1 < m; ++b) {
    if (!above_arms(std::size_t(candidates[b]))) continue;
    for (std::size_t a = 0; a < b; ++a)
      for (std::size_t c = b + 1; c < m; ++c)
        if (const double e = cost(a, 0) + cost(b, 1) + cost(c, 2); e < best)
          best = e, pick = {a, b, c};
  }
  if (!std::isfinite(best)) return {};
  return {chain[std::size_t(candidates[pick[0]])], chain[std::size_t(candidates[pick[1]])],
          chain[std::size_t(candidates[pick[2]])]};
}

}  // namespace

SkeletonProfile humanoid_profile(const HumanoidMap& map, const BvhDocument& doc,
                                 const std::string& source) {
  auto bones = resolve_bones(map, doc, source);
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
  // Where the mapping names a spine, a chest and a neck, the torso's points are the joints at
  // the places of kTorsoShares along the spine, whatever their names.
  const bool torso_mapped = node(Bone::Spine) >= 0 && node(chest) >= 0 && node(Bone::Neck) >= 0;
  if (const auto t = torso_mapped ? torso_joints(doc, position, node(Bone::Hips), node(Bone::Head),
                                                 {node(Bone::LeftUpperArm), node(Bone::RightUpperArm)})
                                  : std::vector<int>{};
      !t.empty()) {
    bones[static_cast<std::size_t>(Bone::Spine)] = t[0];
    bones[static_cast<std::size_t>(Bone::Chest)] = t[1];
    bones[static_cast<std::size_t>(Bone::UpperChest)] = t[1];
    bones[static_cast<std::size_t>(Bone::Neck)] = t[2];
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
