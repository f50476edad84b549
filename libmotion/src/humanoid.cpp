#include "strider/motion/humanoid.h"

#include <array>
#include <cctype>
#include <cmath>
#include <string>
#include <vector>

#include "humanoid_detect.h"
#include "strider/motion/info.h"
#include "strider/motion/kinematics.h"

namespace strider::motion {

using namespace humanoid_detail;  // the detector's parts: the body, its names and chains

namespace {

constexpr const char* kBoneNames[kHumanBoneCount] = {
    "Hips",          "Spine",         "Chest",         "UpperChest",    "Neck",
    "Head",          "LeftShoulder",  "LeftUpperArm",  "LeftLowerArm",  "LeftHand",
    "RightShoulder", "RightUpperArm", "RightLowerArm", "RightHand",     "LeftUpperLeg",
    "LeftLowerLeg",  "LeftFoot",      "LeftToes",      "RightUpperLeg", "RightLowerLeg",
    "RightFoot",     "RightToes"};

vec3 horizontal(vec3 v, vec3 up) { return v - up * dot(v, up); }

SignedAxis nearest_axis(vec3 v, int exclude) {
  SignedAxis best{exclude == 0 ? 1 : 0, 1};
  double best_v = -1;
  for (int a = 0; a < 3; ++a) {
    if (a == exclude) continue;
    const double c = at(v, a);
    if (std::fabs(c) > best_v) {
      best_v = std::fabs(c);
      best = {a, c >= 0 ? 1 : -1};
    }
  }
  return best;
}

int bone_index(HumanBone b) { return static_cast<int>(b); }

struct Frame {
  vec3 up;
  std::vector<vec3> forward;  // per sample, unit or zero
};

// Up and per-sample forward from mapped joints (indices into the document; -1 where absent).
Frame body_frame(const Body& body, const std::array<int, kHumanBoneCount>& j) {
  auto at_bone = [&](HumanBone b) { return j[std::size_t(bone_index(b))]; };
  const int lf = at_bone(HumanBone::LeftFoot), rf = at_bone(HumanBone::RightFoot),
            head = at_bone(HumanBone::Head);
  Frame fr;
  vec3 sum;
  for (int s = 0; s < body.samples; ++s) {
    const vec3 d = body.p(s, head) - (body.p(s, lf) + body.p(s, rf)) * 0.5;
    const double l = length(d);
    if (l > 0) sum = sum + d * (1.0 / l);
  }
  const SignedAxis up = nearest_axis(sum, -1);
  fr.up = direction(up);
  // Toes (or the foot's End Site) ahead of the ankle; else the knee ahead of the leg's line.
  auto foot_tip = [&](HumanBone foot, HumanBone toes) {
    const int t = at_bone(toes);
    if (t >= 0) return t;
    const int f = at_bone(foot);
    int best = -1;
    double best_len = 0;
    for (int k : body.kids[std::size_t(f)])
      if (body.len[std::size_t(k)] > best_len) {
        best_len = body.len[std::size_t(k)];
        best = k;
      }
    return best_len > body.eps ? best : -1;
  };
  const int lt = foot_tip(HumanBone::LeftFoot, HumanBone::LeftToes);
  const int rt = foot_tip(HumanBone::RightFoot, HumanBone::RightToes);
  fr.forward.resize(std::size_t(body.samples));
  for (int s = 0; s < body.samples; ++s) {
    vec3 f;
    if (lt >= 0) f = f + horizontal(body.p(s, lt) - body.p(s, lf), fr.up);
    if (rt >= 0) f = f + horizontal(body.p(s, rt) - body.p(s, rf), fr.up);
    if (length(f) < body.eps) {
      for (auto [hip, knee, foot] :
           {std::array<HumanBone, 3>{HumanBone::LeftUpperLeg, HumanBone::LeftLowerLeg,
                                     HumanBone::LeftFoot},
            std::array<HumanBone, 3>{HumanBone::RightUpperLeg, HumanBone::RightLowerLeg,
                                     HumanBone::RightFoot}}) {
        const vec3 mid = (body.p(s, at_bone(hip)) + body.p(s, at_bone(foot))) * 0.5;
        f = f + horizontal(body.p(s, at_bone(knee)) - mid, fr.up);
      }
    }
    const double l = length(f);
    fr.forward[std::size_t(s)] = l > body.eps ? f * (1.0 / l) : vec3{};
  }
  return fr;
}

// +1 if `a` lies on the body's left of `b` over the samples, -1 if on its right, 0 if unclear.
int left_of(const Body& body, const Frame& fr, int a, int b) {
  double sum = 0;
  int counted = 0;
  for (int s = 0; s < body.samples; ++s) {
    const vec3 f = fr.forward[std::size_t(s)];
    if (length(f) == 0) continue;
    const vec3 left = cross(fr.up, f);
    const vec3 d = body.p(s, a) - body.p(s, b);
    const double l = length(d);
    if (l == 0) continue;
    sum += dot(d, left) / l;
    ++counted;
  }
  if (counted == 0) return 0;
  const double mean = sum / counted;
  return mean > 0.2 ? 1 : (mean < -0.2 ? -1 : 0);
}

void measure(const Body& body, const std::array<int, kHumanBoneCount>& j, HumanoidMap& map) {
  const Frame fr = body_frame(body, j);
  map.up = nearest_axis(fr.up, -1);
  vec3 f = fr.forward.front();
  if (length(f) == 0)
    for (const vec3& g : fr.forward) f = f + g;
  map.forward =
      length(f) > 0 ? nearest_axis(f, map.up.axis) : SignedAxis{map.up.axis == 2 ? 1 : 2, 1};
  // Unit: hip-to-ankle plus hips-to-head, in bone length.
  auto path_length = [&](int from, int to) {
    double l = 0;
    for (int k = to; k >= 0 && k != from; k = body.parent(k)) l += body.len[std::size_t(k)];
    return l;
  };
  auto bone = [&](HumanBone b) { return j[std::size_t(bone_index(b))]; };
  const double legs =
      0.5 * (path_length(bone(HumanBone::LeftUpperLeg), bone(HumanBone::LeftFoot)) +
             path_length(bone(HumanBone::RightUpperLeg), bone(HumanBone::RightFoot)));
  const double body_units = legs + path_length(bone(HumanBone::Hips), bone(HumanBone::Head));
  map.metres_per_unit = length_unit_for(body_units, 1.25).metres;
}

}  // namespace

const char* to_string(HumanBone bone) { return kBoneNames[static_cast<int>(bone)]; }

std::optional<HumanBone> human_bone_from_string(std::string_view name) {
  for (int b = 0; b < kHumanBoneCount; ++b)
    if (name == kBoneNames[b]) return static_cast<HumanBone>(b);
  return std::nullopt;
}

bool is_required(HumanBone bone) {
  switch (bone) {
    case HumanBone::Chest:
    case HumanBone::UpperChest:
    case HumanBone::Neck:
    case HumanBone::LeftShoulder:
    case HumanBone::RightShoulder:
    case HumanBone::LeftToes:
    case HumanBone::RightToes:
      return false;
    default:
      return true;
  }
}

std::string to_string(SignedAxis a) {
  return std::string(a.sign < 0 ? "-" : "+") + static_cast<char>('x' + a.axis);
}

SignedAxis signed_axis_from_string(std::string_view text) {
  std::string_view t = text;
  int sign = 1;
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) {
    sign = t[0] == '-' ? -1 : 1;
    t.remove_prefix(1);
  }
  if (t.size() == 1) {
    const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(t[0])));
    if (c >= 'x' && c <= 'z') return {c - 'x', sign};
  }
  throw std::invalid_argument("'" + std::string(text) + "' is not an axis (+x, -y, z, ...)");
}

vec3 direction(SignedAxis a) {
  vec3 v;
  at(v, a.axis) = a.sign;
  return v;
}

HumanoidMap detect_humanoid(const BvhDocument& doc, const std::string& source) {
  if (doc.joints.empty()) fail(source, "no Hips: the file has no joints");
  const Body body(doc);
  Torso t = find_torso(body, source);
  std::array<int, kHumanBoneCount> j;
  j.fill(-1);
  auto put = [&](HumanBone b, int node) { j[std::size_t(bone_index(b))] = node; };
  put(HumanBone::Hips, t.hips);
  const auto& sp = t.spine;
  put(HumanBone::Spine, sp.front());
  if (sp.size() == 2) put(HumanBone::Chest, sp[1]);
  if (sp.size() >= 3) {
    put(HumanBone::Chest, sp[sp.size() / 2]);
    put(HumanBone::UpperChest, sp.back());
  }
  put(HumanBone::Neck, t.neck_joint);
  put(HumanBone::Head, t.head);
  // Sides: provisional by names, then by the body's left (up x forward).
  auto place = [&](const Limb& left, const Limb& right, bool leg) {
    const HumanBone l0 = leg ? HumanBone::LeftUpperLeg : HumanBone::LeftShoulder;
    const HumanBone r0 = leg ? HumanBone::RightUpperLeg : HumanBone::RightShoulder;
    for (int k = 0; k < 4; ++k) {
      put(static_cast<HumanBone>(bone_index(l0) + k), left.joints[std::size_t(k)]);
      put(static_cast<HumanBone>(bone_index(r0) + k), right.joints[std::size_t(k)]);
    }
  };
  auto order = [](const Limb& a, const Limb& b) { return a.side_from_names >= b.side_from_names; };
  const bool legs_named = order(t.legs[0], t.legs[1]);
  const bool arms_named = order(t.arms[0], t.arms[1]);
  place(legs_named ? t.legs[0] : t.legs[1], legs_named ? t.legs[1] : t.legs[0], true);
  place(arms_named ? t.arms[0] : t.arms[1], arms_named ? t.arms[1] : t.arms[0], false);
  const Frame fr = body_frame(body, j);
  const int legs_side = left_of(body, fr, t.legs[0].joints[0], t.legs[1].joints[0]);
  const int arms_side = left_of(body, fr, t.arms[0].joints[1], t.arms[1].joints[1]);
  if (legs_side != 0)
    place(legs_side > 0 ? t.legs[0] : t.legs[1], legs_side > 0 ? t.legs[1] : t.legs[0], true);
  if (arms_side != 0)
    place(arms_side > 0 ? t.arms[0] : t.arms[1], arms_side > 0 ? t.arms[1] : t.arms[0], false);
  HumanoidMap map;
  for (int b = 0; b < kHumanBoneCount; ++b)
    if (j[std::size_t(b)] >= 0)
      map.bones[std::size_t(b)] = doc.joints[std::size_t(j[std::size_t(b)])].name;
  measure(body, j, map);
  return map;
}

std::array<int, kHumanBoneCount> resolve_bones(const HumanoidMap& map, const BvhDocument& doc,
                                               const std::string& source) {
  std::array<int, kHumanBoneCount> j;
  j.fill(-1);
  for (int b = 0; b < kHumanBoneCount; ++b) {
    const std::string& name = map.bones[std::size_t(b)];
    if (name.empty()) {
      if (is_required(static_cast<HumanBone>(b)))
        throw HumanoidError(source + ": mapping: required bone " + kBoneNames[b] +
                            " is not mapped");
      continue;
    }
    const int k = doc.find_joint(name);
    if (k < 0)
      throw HumanoidError(source + ": mapping: " + kBoneNames[b] + " names joint '" + name +
                          "', which the file does not have");
    for (int c = 0; c < b; ++c)
      if (j[std::size_t(c)] == k)
        throw HumanoidError(source + ": mapping: joint '" + name + "' is named for both " +
                            kBoneNames[c] + " and " + kBoneNames[b]);
    j[std::size_t(b)] = k;
  }
  return j;
}

void measure_frame(const BvhDocument& doc, HumanoidMap& map, const std::string& source) {
  const auto j = resolve_bones(map, doc, source);
  const Body body(doc);
  measure(body, j, map);
}

nlohmann::ordered_json to_json(const HumanoidMap& map) {
  nlohmann::ordered_json bones = nlohmann::ordered_json::object();
  for (int b = 0; b < kHumanBoneCount; ++b)
    if (!map.bones[std::size_t(b)].empty()) bones[kBoneNames[b]] = map.bones[std::size_t(b)];
  return {{"up", to_string(map.up)},
          {"metres_per_unit", map.metres_per_unit},
          {"forward", to_string(map.forward)},
          {"bones", bones}};
}

HumanoidMapJson humanoid_map_from_json(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object()) throw HumanoidError(source + ": mapping: expected a JSON object");
  HumanoidMapJson out;
  auto axis = [&](const char* key) {
    const auto& v = j.at(key);
    if (!v.is_string())
      throw HumanoidError(source + ": mapping: \"" + key + "\" must be a string such as \"+y\"");
    try {
      return signed_axis_from_string(v.get<std::string>());
    } catch (const std::invalid_argument& e) {
      throw HumanoidError(source + ": mapping: \"" + key + "\": " + e.what());
    }
  };
  for (const auto& [key, value] : j.items()) {
    if (key == "up") {
      out.map.up = axis("up");
      out.has_up = true;
    } else if (key == "forward") {
      out.map.forward = axis("forward");
      out.has_forward = true;
    } else if (key == "metres_per_unit") {
      if (!value.is_number() || !(value.get<double>() > 0) || !std::isfinite(value.get<double>()))
        throw HumanoidError(source + ": mapping: \"metres_per_unit\" must be a positive number");
      out.map.metres_per_unit = value.get<double>();
      out.has_metres_per_unit = true;
    } else if (key == "bones") {
      if (!value.is_object())
        throw HumanoidError(source + ": mapping: \"bones\" must be an object");
      for (const auto& [bone, joint] : value.items()) {
        const auto b = human_bone_from_string(bone);
        if (!b)
          throw HumanoidError(source + ": mapping: \"" + bone +
                              "\" is not a Unity Humanoid bone (Hips, LeftUpperLeg, ...)");
        if (!joint.is_string() || joint.get<std::string>().empty())
          throw HumanoidError(source + ": mapping: bone \"" + bone +
                              "\" must name a joint (a non-empty string)");
        out.map[*b] = joint.get<std::string>();
      }
    } else {
      throw HumanoidError(source + ": mapping: unknown key \"" + key +
                          "\" (expected up, metres_per_unit, forward, bones)");
    }
  }
  if (out.has_up && out.has_forward && out.map.up.axis == out.map.forward.axis)
    throw HumanoidError(source + ": mapping: \"forward\" must be perpendicular to \"up\"");
  return out;
}

HumanoidMap apply_mapping(const BvhDocument& doc, const nlohmann::json& mapping,
                          const std::string& source) {
  HumanoidMapJson m = humanoid_map_from_json(mapping, source);
  HumanoidMap measured = m.map;
  measure_frame(doc, measured, source);
  if (!m.has_up) m.map.up = measured.up;
  if (!m.has_forward) m.map.forward = measured.forward;
  if (!m.has_metres_per_unit) m.map.metres_per_unit = measured.metres_per_unit;
  if (m.map.up.axis == m.map.forward.axis)
    throw HumanoidError(source + ": mapping: \"forward\" must be perpendicular to \"up\"");
  return m.map;
}

}  // namespace strider::motion
