#pragma once
// Skeleton conventions of the shared data and variants of them made with the project's own tools
// (other naming schemes, up axes, units, Euler orders, channel layouts, extra joints, other rest
// poses): the humanoid matrix (test_humanoid.cpp) and the repair matrix (test_repair.cpp) run
// over the same table, so a new convention or variant is one line.
#include <cmath>
#include <functional>
#include <map>
#include <random>

#include "rest_pose.h"
#include "strider/motion/edit.h"
#include "strider/motion/humanoid.h"
#include "strider/motion/kinematics.h"
#include "test_data.h"

namespace strider::test::variants {

using namespace strider::motion;
using strider::test::axis_angle;
using strider::test::turn_rest_below;

using Bones = std::map<std::string, std::string>;  // Unity bone -> joint name

struct Convention {
  const char* name;
  std::string file;  // relative to the data directory
  double metres_per_unit;
  Bones bones;  // every bone the skeleton has
};

inline Bones sided(Bones centre,
                   const std::map<std::string, std::pair<std::string, std::string>>& lr) {
  for (const auto& [bone, names] : lr) {
    centre["Left" + bone] = names.first;
    centre["Right" + bone] = names.second;
  }
  return centre;
}

inline const std::vector<Convention>& conventions() {
  static const std::vector<Convention> table = {
      {"bandai", "golden/dataset-2_walk_normal_013.bvh", 0.01,
       sided({{"Hips", "Hips"},
              {"Spine", "Spine"},
              {"Chest", "Chest"},
              {"Neck", "Neck"},
              {"Head", "Head"}},
             {{"Shoulder", {"Shoulder_L", "Shoulder_R"}},
              {"UpperArm", {"UpperArm_L", "UpperArm_R"}},
              {"LowerArm", {"LowerArm_L", "LowerArm_R"}},
              {"Hand", {"Hand_L", "Hand_R"}},
              {"UpperLeg", {"UpperLeg_L", "UpperLeg_R"}},
              {"LowerLeg", {"LowerLeg_L", "LowerLeg_R"}},
              {"Foot", {"Foot_L", "Foot_R"}},
              {"Toes", {"Toes_L", "Toes_R"}}})},
      {"cmu", "golden/cmu_131_01.bvh", 0.0254 / 0.45,
       sided({{"Hips", "Hips"},
              {"Spine", "lowerback"},
              {"Chest", "Chest"},
              {"UpperChest", "Chest2"},
              {"Neck", "lowerneck"},
              {"Head", "Head"}},
             {{"Shoulder", {"LeftCollar", "RightCollar"}},
              {"UpperArm", {"LeftShoulder", "RightShoulder"}},
              {"LowerArm", {"LeftElbow", "RightElbow"}},
              {"Hand", {"LeftWrist", "RightWrist"}},
              {"UpperLeg", {"LeftHip", "RightHip"}},
              {"LowerLeg", {"LeftKnee", "RightKnee"}},
              {"Foot", {"LeftAnkle", "RightAnkle"}},
              {"Toes", {"LeftToe", "RightToe"}}})},
      {"xia", "other-skeletons/xia/angry_13_000.bvh", 0.0254 / 0.45,
       sided({{"Hips", "Hips"},
              {"Spine", "LowerBack"},
              {"Chest", "Spine"},
              {"UpperChest", "Spine1"},
              {"Neck", "Neck"},
              {"Head", "Head"}},
             {{"Shoulder", {"LeftShoulder", "RightShoulder"}},
              {"UpperArm", {"LeftArm", "RightArm"}},
              {"LowerArm", {"LeftForeArm", "RightForeArm"}},
              {"Hand", {"LeftHand", "RightHand"}},
              {"UpperLeg", {"LeftUpLeg", "RightUpLeg"}},
              {"LowerLeg", {"LeftLeg", "RightLeg"}},
              {"Foot", {"LeftFoot", "RightFoot"}},
              {"Toes", {"LeftToeBase", "RightToeBase"}}})},
      {"m21", "other-skeletons/m21/content_walk.bvh", 0.01,
       sided({{"Hips", "Hips"},
              {"Spine", "Spine"},
              {"Chest", "Spine1"},
              {"Neck", "Neck1"},
              {"Head", "Head"}},
             {{"Shoulder", {"LeftShoulder", "RightShoulder"}},
              {"UpperArm", {"LeftArm", "RightArm"}},
              {"LowerArm", {"LeftForeArm", "RightForeArm"}},
              {"Hand", {"LeftHand", "RightHand"}},
              {"UpperLeg", {"LeftUpLeg", "RightUpLeg"}},
              {"LowerLeg", {"LeftLeg", "RightLeg"}},
              {"Foot", {"LeftFoot", "RightFoot"}},
              {"Toes", {"LeftToeBase", "RightToeBase"}}})},
  };
  return table;
}

// A take and what its mapping must be.
struct Case {
  BvhDocument doc;
  Bones bones;
  SignedAxis up{1, 1};
  double metres_per_unit = 1;
};

// --- Renaming -----------------------------------------------------------------------------

// Role names of a naming scheme: Unity bone -> joint name; other joints get `other(name)`.
struct Scheme {
  std::map<std::string, std::string> roles;
  std::function<std::string(const std::string&)> other;
};

inline Scheme scheme_from(const std::map<std::string, std::string>& centre,
                          const std::map<std::string, std::pair<std::string, std::string>>& lr,
                          std::function<std::string(const std::string&)> other) {
  Scheme s{centre, std::move(other)};
  for (const auto& [bone, names] : lr) {
    s.roles["Left" + bone] = names.first;
    s.roles["Right" + bone] = names.second;
  }
  return s;
}

inline const std::map<std::string, Scheme>& schemes() {
  static const std::map<std::string, Scheme> table = {
      {"mixamo", scheme_from({{"Hips", "mixamorig:Hips"},
                              {"Spine", "mixamorig:Spine"},
                              {"Chest", "mixamorig:Spine1"},
                              {"UpperChest", "mixamorig:Spine2"},
                              {"Neck", "mixamorig:Neck"},
                              {"Head", "mixamorig:Head"}},
                             {{"Shoulder", {"mixamorig:LeftShoulder", "mixamorig:RightShoulder"}},
                              {"UpperArm", {"mixamorig:LeftArm", "mixamorig:RightArm"}},
                              {"LowerArm", {"mixamorig:LeftForeArm", "mixamorig:RightForeArm"}},
                              {"Hand", {"mixamorig:LeftHand", "mixamorig:RightHand"}},
                              {"UpperLeg", {"mixamorig:LeftUpLeg", "mixamorig:RightUpLeg"}},
                              {"LowerLeg", {"mixamorig:LeftLeg", "mixamorig:RightLeg"}},
                              {"Foot", {"mixamorig:LeftFoot", "mixamorig:RightFoot"}},
                              {"Toes", {"mixamorig:LeftToeBase", "mixamorig:RightToeBase"}}},
                             [](const std::string& n) { return "mixamorig:" + n; })},
      {"biped", scheme_from({{"Hips", "Bip01 Pelvis"},
                             {"Spine", "Bip01 Spine"},
                             {"Chest", "Bip01 Spine1"},
                             {"UpperChest", "Bip01 Spine2"},
                             {"Neck", "Bip01 Neck"},
                             {"Head", "Bip01 Head"}},
                            {{"Shoulder", {"Bip01 L Clavicle", "Bip01 R Clavicle"}},
                             {"UpperArm", {"Bip01 L UpperArm", "Bip01 R UpperArm"}},
                             {"LowerArm", {"Bip01 L Forearm", "Bip01 R Forearm"}},
                             {"Hand", {"Bip01 L Hand", "Bip01 R Hand"}},
                             {"UpperLeg", {"Bip01 L Thigh", "Bip01 R Thigh"}},
                             {"LowerLeg", {"Bip01 L Calf", "Bip01 R Calf"}},
                             {"Foot", {"Bip01 L Foot", "Bip01 R Foot"}},
                             {"Toes", {"Bip01 L Toe0", "Bip01 R Toe0"}}},
                            [](const std::string& n) { return "Bip01 " + n; })},
      {"daz", scheme_from({{"Hips", "hip"},
                           {"Spine", "abdomen"},
                           {"Chest", "chest"},
                           {"UpperChest", "chestUpper"},
                           {"Neck", "neck"},
                           {"Head", "head"}},
                          {{"Shoulder", {"lCollar", "rCollar"}},
                           {"UpperArm", {"lShldr", "rShldr"}},
                           {"LowerArm", {"lForeArm", "rForeArm"}},
                           {"Hand", {"lHand", "rHand"}},
                           {"UpperLeg", {"lThigh", "rThigh"}},
                           {"LowerLeg", {"lShin", "rShin"}},
                           {"Foot", {"lFoot", "rFoot"}},
                           {"Toes", {"lToe", "rToe"}}},
                          [](const std::string& n) { return n; })},
      // SMPL: left_collar is the clavicle, left_shoulder the upper arm, left_foot the toes.
      {"smpl", scheme_from({{"Hips", "pelvis"},
                            {"Spine", "spine1"},
                            {"Chest", "spine2"},
                            {"UpperChest", "spine3"},
                            {"Neck", "neck"},
                            {"Head", "head"}},
                           {{"Shoulder", {"left_collar", "right_collar"}},
                            {"UpperArm", {"left_shoulder", "right_shoulder"}},
                            {"LowerArm", {"left_elbow", "right_elbow"}},
                            {"Hand", {"left_wrist", "right_wrist"}},
                            {"UpperLeg", {"left_hip", "right_hip"}},
                            {"LowerLeg", {"left_knee", "right_knee"}},
                            {"Foot", {"left_ankle", "right_ankle"}},
                            {"Toes", {"left_foot", "right_foot"}}},
                           [](const std::string& n) { return n; })},
  };
  return table;
}

inline Case renamed(const Case& c, const Scheme& s) {
  Case out = c;
  std::map<std::string, std::string> role_of;  // old joint name -> Unity bone
  for (const auto& [bone, joint] : c.bones) role_of[joint] = bone;
  // The Chest of a skeleton without an UpperChest is the scheme's Chest; others keep order.
  std::map<std::string, std::string> taken;
  for (auto& j : out.doc.joints)
    if (!j.end_site && role_of.count(j.name)) {
      const std::string bone = role_of[j.name];
      j.name = s.roles.at(bone);
      out.bones[bone] = j.name;
      taken[j.name] = bone;
    }
  for (auto& j : out.doc.joints) {
    if (j.end_site || taken.count(j.name)) continue;
    std::string n = s.other(j.name);
    while (taken.count(n) || (out.doc.find_joint(n) >= 0 && n != j.name)) n += "1";
    j.name = n;
  }
  return out;
}

inline Case anonymous(const Case& c) {
  Case out = c;
  std::map<std::string, std::string> role_of;
  for (const auto& [bone, joint] : c.bones) role_of[joint] = bone;
  int k = 0;
  for (auto& j : out.doc.joints) {
    if (j.end_site) continue;
    std::string n = std::to_string(k++);
    n.insert(n.begin(), 'j');
    if (role_of.count(j.name)) out.bones[role_of[j.name]] = n;
    j.name = n;
  }
  return out;
}

// --- Layout -------------------------------------------------------------------------------

// The same motion with other channel lists: each frame's local transforms are written again.
inline BvhDocument relayout(const BvhDocument& doc,
                            const std::function<std::vector<Channel>(const BvhJoint&)>& channels) {
  BvhDocument out = doc;
  for (auto& j : out.joints)
    if (!j.end_site) j.channels = channels(j);
  out.renumber_channels();
  out.motion.assign(std::size_t(out.frame_count) * std::size_t(out.channel_count), 0.0);
  for (int f = 0; f < doc.frame_count; ++f)
    for (std::size_t k = 0; k < doc.joints.size(); ++k) {
      if (doc.joints[k].end_site) continue;
      const Transform t = local_transform(doc.joints[k], doc.frame(f));
      set_local_translation(out.joints[k], out.frame(f), t.translation);
      set_local_rotation(out.joints[k], out.frame(f), t.rotation,
                         f > 0 ? out.frame(f - 1) : nullptr);
    }
  return out;
}

inline std::vector<Channel> rotation_list(EulerOrder order) {
  std::vector<Channel> out;
  for (int a : axes_of(order)) out.push_back(static_cast<Channel>(3 + a));
  return out;
}

inline BvhDocument with_order(const BvhDocument& doc, EulerOrder order) {
  return relayout(doc, [&](const BvhJoint& j) {
    std::vector<Channel> out;
    for (Channel c : j.channels)
      if (is_position(c)) out.push_back(c);
    if (rotation_channels(j).size() == 3)
      for (Channel c : rotation_list(order)) out.push_back(c);
    return out;
  });
}

inline BvhDocument six_channels(const BvhDocument& doc) {
  return relayout(doc, [&](const BvhJoint& j) {
    std::vector<Channel> out = {Channel::Xposition, Channel::Yposition, Channel::Zposition};
    for (Channel c : j.channels)
      if (!is_position(c)) out.push_back(c);
    if (out.size() == 3)
      for (Channel c : rotation_list(EulerOrder::ZXY)) out.push_back(c);
    return out;
  });
}

// --- Extra joints -------------------------------------------------------------------------

struct NewJoint {
  std::string name;
  int parent;  // index into the source document, or -(k + 1) for the k-th new joint
  vec3 offset;
};

// Adds joints (three rotation channels, zero rotation, each with an End Site) in file order
// after their parent's own children.
inline BvhDocument add_joints(const BvhDocument& doc, const std::vector<NewJoint>& extra) {
  struct Node {
    BvhJoint joint;
    int source;  // index into doc.joints, -1 for a new node
  };
  const int n = static_cast<int>(doc.joints.size());
  const int m = static_cast<int>(extra.size());
  // Children lists over old nodes [0, n) and new ones [n, n + m).
  std::vector<std::vector<int>> kids(std::size_t(n + m));
  for (int j = 0; j < n; ++j)
    if (doc.joints[std::size_t(j)].parent >= 0)
      kids[std::size_t(doc.joints[std::size_t(j)].parent)].push_back(j);
  for (int k = 0; k < m; ++k) {
    const int p = extra[std::size_t(k)].parent;
    kids[std::size_t(p >= 0 ? p : n + (-p - 1))].push_back(n + k);
  }
  std::vector<Node> nodes;
  std::function<void(int, int)> visit = [&](int id, int parent) {
    Node node;
    if (id < n) {
      node.joint = doc.joints[std::size_t(id)];
      node.source = id;
    } else {
      const auto& e = extra[std::size_t(id - n)];
      node.joint.name = e.name;
      node.joint.offset = e.offset;
      node.joint.channels = rotation_list(EulerOrder::ZXY);
      node.source = -1;
    }
    node.joint.parent = parent;
    const int me = static_cast<int>(nodes.size());
    nodes.push_back(node);
    for (int k : kids[std::size_t(id)]) visit(k, me);
    if (id >= n && kids[std::size_t(id)].empty()) {
      Node site;
      site.joint.end_site = true;
      site.joint.parent = me;
      site.joint.offset = extra[std::size_t(id - n)].offset * 0.5;
      site.source = -1;
      nodes.push_back(site);
    }
  };
  visit(0, -1);
  BvhDocument out = doc;
  out.joints.clear();
  for (const auto& node : nodes) out.joints.push_back(node.joint);
  out.renumber_channels();
  out.motion.assign(std::size_t(out.frame_count) * std::size_t(out.channel_count), 0.0);
  for (int f = 0; f < doc.frame_count; ++f)
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      const int s = nodes[k].source;
      if (s < 0) continue;
      const BvhJoint& from = doc.joints[std::size_t(s)];
      for (std::size_t c = 0; c < from.channels.size(); ++c)
        out.frame(f)[out.joints[k].first_channel + int(c)] =
            doc.frame(f)[from.first_channel + int(c)];
    }
  return out;
}

// The first child joint of `j` on the way to `to` (a descendant).
inline int child_towards(const BvhDocument& doc, int j, int to) {
  for (int k = to; k >= 0; k = doc.joints[std::size_t(k)].parent)
    if (doc.joints[std::size_t(k)].parent == j) return k;
  return -1;
}

inline Case with_extras(const Case& c) {
  const BvhDocument& d = c.doc;
  auto idx = [&](const std::string& bone) { return d.find_joint(c.bones.at(bone)); };
  std::vector<NewJoint> extra;
  for (const char* side : {"Left", "Right"}) {
    const std::string s = side;
    // Five fingers of three joints on each hand, along the forearm's direction.
    const int hand = idx(s + "Hand");
    const vec3 along = d.joints[std::size_t(child_towards(d, idx(s + "LowerArm"), hand))].offset;
    const double l = length(along);
    const vec3 u = along * (1.0 / l);
    const char* fingers[] = {"Thumb", "Index", "Middle", "Ring", "Pinky"};
    for (int f = 0; f < 5; ++f) {
      const int first = -(static_cast<int>(extra.size()) + 1);
      extra.push_back(
          {s + "Hand" + fingers[f] + "1", hand, u * (0.2 * l) + vec3{0, 0, 0.02 * l * (f - 2)}});
      extra.push_back({s + "Hand" + fingers[f] + "2", first, u * (0.08 * l)});
      extra.push_back({s + "Hand" + fingers[f] + "3", first - 1, u * (0.06 * l)});
    }
    // Twist joints half-way along the limb bones, as leaves.
    for (const char* bone : {"UpperArm", "LowerArm", "UpperLeg", "LowerLeg"}) {
      const int j = idx(s + bone);
      const char* next = std::string(bone) == "UpperArm"   ? "LowerArm"
                         : std::string(bone) == "LowerArm" ? "Hand"
                         : std::string(bone) == "UpperLeg" ? "LowerLeg"
                                                           : "Foot";
      const int k = child_towards(d, j, idx(s + next));
      extra.push_back({s + bone + "Twist", j, d.joints[std::size_t(k)].offset * 0.5});
    }
  }
  // Helpers: a mesh joint at the root and a long prop in the right hand.
  extra.push_back({"Hips_RIGMESH", 0, {0, 0, 0}});
  const int rhand = idx("RightHand");
  const vec3 along = d.joints[std::size_t(child_towards(d, idx("RightLowerArm"), rhand))].offset;
  extra.push_back({"Prop1", rhand, along * 3.0});
  Case out = c;
  out.doc = add_joints(d, extra);
  return out;
}

// --- Rest poses ---------------------------------------------------------------------------

// A-pose: each upper arm's rest bone turned 45 degrees towards the floor.
inline Case a_pose(const Case& c) {
  Case out = c;
  BvhDocument& d = out.doc;
  const auto rest = rest_positions(d);
  const vec3 up = direction(c.up);
  for (const char* side : {"Left", "Right"}) {
    const int u = d.find_joint(c.bones.at(std::string(side) + "UpperArm"));
    const int l = d.find_joint(c.bones.at(std::string(side) + "LowerArm"));
    const vec3 dir = rest[std::size_t(l)] - rest[std::size_t(u)];
    vec3 axis = cross(dir, up * -1.0);
    if (length(axis) < 1e-6 * length(dir)) axis = cross(up, dir + vec3{1e-3, 0, 1});  // hanging
    turn_rest_below(d, u, axis_angle(axis, kPi / 4));
  }
  return out;
}

// An arbitrary rest: every joint with rotation channels and children gets a seeded turn of up
// to 40 degrees.
inline Case arbitrary_rest(const Case& c) {
  Case out = c;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t j = 0; j < out.doc.joints.size(); ++j) {
    const BvhJoint& joint = out.doc.joints[j];
    if (joint.end_site || rotation_channels(joint).size() != 3) continue;
    vec3 axis{u(rng), u(rng), u(rng)};
    if (length(axis) < 0.1) axis = {0, 1, 0};
    turn_rest_below(out.doc, int(j), axis_angle(axis, deg_to_rad(40) * u(rng)));
  }
  return out;
}

// --- The matrix ---------------------------------------------------------------------------

struct Variant {
  std::string name;
  std::function<Case(const Case&)> make;
};

inline Case scaled_to(const Case& c, double metres_per_unit) {
  Case out = c;
  scale_lengths(out.doc, c.metres_per_unit / metres_per_unit);
  out.metres_per_unit = metres_per_unit;
  return out;
}

inline Case turned_up(const Case& c, SignedAxis to) {
  Case out = c;
  out.doc = change_up_axis(c.doc, c.up, to);
  out.up = to;
  return out;
}

inline std::vector<Variant> variants() {
  std::vector<Variant> v = {
      {"as is", [](const Case& c) { return c; }},
      {"mixamo names", [](const Case& c) { return renamed(c, schemes().at("mixamo")); }},
      {"3ds max biped names", [](const Case& c) { return renamed(c, schemes().at("biped")); }},
      {"daz names", [](const Case& c) { return renamed(c, schemes().at("daz")); }},
      {"smpl names", [](const Case& c) { return renamed(c, schemes().at("smpl")); }},
      {"anonymous names", anonymous},
      {"z up",
       [](const Case& c) {
         return turned_up(c, {2, 1});
       }},
      {"y down",
       [](const Case& c) {
         return turned_up(c, {1, -1});
       }},
      {"x up",
       [](const Case& c) {
         return turned_up(c, {0, 1});
       }},
      {"metres", [](const Case& c) { return scaled_to(c, 1.0); }},
      {"millimetres", [](const Case& c) { return scaled_to(c, 0.001); }},
      {"inches", [](const Case& c) { return scaled_to(c, 0.0254); }},
      {"six channels everywhere",
       [](const Case& c) {
         Case out = c;
         out.doc = six_channels(c.doc);
         return out;
       }},
      {"finger, twist and helper joints", with_extras},
      {"A-pose rest", a_pose},
      {"arbitrary rest", arbitrary_rest},
      {"z up, mm, mixamo names",
       [](const Case& c) {
         return renamed(scaled_to(turned_up(c, {2, 1}), 0.001), schemes().at("mixamo"));
       }},
  };
  for (EulerOrder order : kAllEulerOrders) {
    v.push_back({std::string("euler ") + to_string(order), [order](const Case& c) {
                   Case out = c;
                   out.doc = with_order(c.doc, order);
                   return out;
                 }});
  }
  return v;
}

inline Case load(const Convention& conv, int frames = 240) {
  Case c;
  c.doc = read_bvh_file((test::data_dir() / conv.file).string());
  if (c.doc.frame_count > frames) c.doc = trim(c.doc, 0, frames);
  c.bones = conv.bones;
  c.metres_per_unit = conv.metres_per_unit;
  return c;
}

}  // namespace strider::test::variants
