// Skeleton profiles (profile.h): reading and writing them, seeing a document through one, the
// profile of any humanoid skeleton from its mapping, and the choice of a take's profile.
#include "strider/motion/profile.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>

#include "strider/common/fileio.h"
#include "strider/motion/edit.h"
#include "strider/motion/kinematics.h"

namespace strider::motion {

namespace {

int index_of(const std::vector<std::string>& names, const std::string& name) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return int(i);
  return -1;
}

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
  while (!candidates.empty() &&
         along.back() - along[std::size_t(candidates.back())] <= 1e-3 * total)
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

bool is_json_path(const std::string& name) {
  return name.size() > 5 && name.compare(name.size() - 5, 5, ".json") == 0;
}

bool has_joints(const SkeletonProfile& profile, const BvhDocument& doc) {
  try {
    map_profile(profile, doc, "");
    return true;
  } catch (const std::runtime_error&) {
    return false;
  }
}

}  // namespace

SkeletonProfile profile_from_json(const nlohmann::json& j, const std::string& source) {
  auto fail = [&](const std::string& what) { return std::runtime_error(source + ": " + what); };
  SkeletonProfile p;
  try {
    p.name = j.at("name").get<std::string>();
    p.metres_per_unit = j.at("metres_per_unit").get<double>();
    if (j.contains("up")) {
      try {
        p.up = signed_axis_from_string(j.at("up").get<std::string>());
      } catch (const std::invalid_argument& e) {
        throw fail(std::string("up: ") + e.what());
      }
    }
    bool anchored = false;
    for (const auto& entry : j.at("joints")) anchored = anchored || entry.size() > 2;
    for (const auto& entry : j.at("joints")) {
      const auto name = entry.at(0).get<std::string>();
      if (entry.size() != 2 && entry.size() != 4)
        throw fail("joint '" + name +
                   "': an entry is [name, parent] or [name, parent, anchor, "
                   "[x, y, z]]");
      if (anchored) {
        const bool own = entry.size() == 2;
        p.anchors.push_back(own ? name : entry.at(2).get<std::string>());
        const auto o = own ? std::vector<double>{0, 0, 0} : entry.at(3).get<std::vector<double>>();
        if (o.size() != 3 || !std::isfinite(o[0]) || !std::isfinite(o[1]) || !std::isfinite(o[2]))
          throw fail("joint '" + name + "': the offset must be three finite numbers");
        p.offsets.push_back({o[0], o[1], o[2]});
      }
      if (index_of(p.joints, name) >= 0) throw fail("joint '" + name + "' listed twice");
      int parent = -1;
      if (!entry.at(1).is_null()) {
        parent = index_of(p.joints, entry.at(1).get<std::string>());
        if (parent < 0)
          throw fail("parent '" + entry.at(1).get<std::string>() + "' of '" + name +
                     "' must be listed before it");
      } else if (!p.joints.empty()) {
        throw fail("only the first joint may have no parent ('" + name + "')");
      }
      p.joints.push_back(name);
      p.parents.push_back(parent);
    }
    auto joint = [&](const std::string& name) {
      const int i = index_of(p.joints, name);
      if (i < 0) throw fail("'" + name + "' is not one of the profile's joints");
      return i;
    };
    const auto contacts = j.at("contacts").get<std::vector<std::string>>();
    if (contacts.size() != 4)
      throw fail("'contacts' must name left ankle, left toe, right ankle, right toe");
    for (int i = 0; i < 4; ++i) p.contacts[std::size_t(i)] = joint(contacts[std::size_t(i)]);
    const auto& facing = j.at("facing");
    p.left_hip = joint(facing.at("left_hip").get<std::string>());
    p.right_hip = joint(facing.at("right_hip").get<std::string>());
    p.left_shoulder = joint(facing.at("left_shoulder").get<std::string>());
    p.right_shoulder = joint(facing.at("right_shoulder").get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw fail(std::string("bad skeleton profile: ") + e.what());
  }
  if (p.joints.empty()) throw fail("the profile lists no joints");
  if (!(p.metres_per_unit > 0)) throw fail("metres_per_unit must be positive");
  return p;
}

SkeletonProfile load_profile(const std::string& path) {
  return profile_from_json(read_json_object(path, "the skeleton profile"), path);
}

nlohmann::ordered_json profile_to_json(const SkeletonProfile& p) {
  nlohmann::ordered_json joints = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < p.joints.size(); ++i) {
    nlohmann::ordered_json entry = {
        p.joints[i], p.parents[i] < 0
                         ? nlohmann::ordered_json()
                         : nlohmann::ordered_json(p.joints[std::size_t(p.parents[i])])};
    if (p.is_virtual(int(i)))
      entry.insert(
          entry.end(),
          {nlohmann::ordered_json(p.anchors[i]),
           nlohmann::ordered_json::array({p.offsets[i].x, p.offsets[i].y, p.offsets[i].z})});
    joints.push_back(entry);
  }
  nlohmann::ordered_json contacts = nlohmann::ordered_json::array();
  for (int c : p.contacts) contacts.push_back(p.joints[std::size_t(c)]);
  nlohmann::ordered_json out = {{"name", p.name}, {"metres_per_unit", p.metres_per_unit}};
  if (!(p.up == SignedAxis{1, 1})) out["up"] = to_string(p.up);
  out.update(
      nlohmann::ordered_json{{"joints", joints},
                             {"contacts", contacts},
                             {"facing",
                              {{"left_hip", p.joints[std::size_t(p.left_hip)]},
                               {"right_hip", p.joints[std::size_t(p.right_hip)]},
                               {"left_shoulder", p.joints[std::size_t(p.left_shoulder)]},
                               {"right_shoulder", p.joints[std::size_t(p.right_shoulder)]}}}});
  return out;
}

std::vector<int> map_profile(const SkeletonProfile& profile, const BvhDocument& doc,
                             const std::string& source) {
  std::vector<int> map;
  std::string missing;
  for (int j = 0; j < int(profile.joints.size()); ++j) {
    const std::string& name = profile.anchor(j);
    const int i = doc.find_joint(name);
    if (i < 0 || doc.joints[std::size_t(i)].end_site)
      missing += (missing.empty() ? "" : ", ") + name;
    map.push_back(i);
  }
  if (!missing.empty())
    throw std::runtime_error(source + ": does not fit skeleton profile '" + profile.name +
                             "': no joint " + missing);
  return map;
}

std::vector<vec3> profile_positions(const BvhDocument& doc, const SkeletonProfile& profile,
                                    const std::vector<int>& joint_map, double scale) {
  const int J = int(profile.joints.size()), T = doc.frame_count;
  const auto world = forward_kinematics(doc);
  const quat up = up_axis_rotation(profile.up, {1, 1});
  const double metres = profile.metres_per_unit * scale;
  std::vector<vec3> p(std::size_t(T) * J);
  for (int t = 0; t < T; ++t)
    for (int j = 0; j < J; ++j) {
      const int n = joint_map[std::size_t(j)];
      vec3 x = world.positions_at(t)[n];
      if (profile.is_virtual(j))
        x = x + rotate(world.rotations_at(t)[n], profile.offsets[std::size_t(j)]);
      p[std::size_t(t) * J + j] = rotate(up, x) * metres;
    }
  return p;
}

vec3 to_file_coordinates(const SkeletonProfile& profile, vec3 feature_point) {
  return rotate(conjugate(up_axis_rotation(profile.up, {1, 1})), feature_point) *
         (1 / (profile.metres_per_unit * profile.body_scale));
}

double leg_length_m(const BvhDocument& doc, const SkeletonProfile& profile,
                    const std::vector<int>& joint_map) {
  if (doc.frame_count == 0) throw std::runtime_error("leg length: the take has no frames");
  const auto p = profile_positions(trim(doc, 0, 1), profile, joint_map, 1);
  double sum = 0;
  for (int side : {0, 2}) {
    const int ankle = profile.contacts[std::size_t(side)];
    const int knee = profile.parents[std::size_t(ankle)];
    const int hip = knee >= 0 ? profile.parents[std::size_t(knee)] : -1;
    if (hip < 0) throw std::runtime_error("leg length: the profile's ankles have no hip above");
    sum += length(p[std::size_t(hip)] - p[std::size_t(knee)]) +
           length(p[std::size_t(knee)] - p[std::size_t(ankle)]);
  }
  if (!(sum > 0) || !std::isfinite(sum))
    throw std::runtime_error("leg length: the legs have no length in the first frame");
  return sum / 2;
}

std::vector<std::pair<int, int>> profile_mirror_pairs(const SkeletonProfile& profile) {
  std::vector<std::pair<int, int>> pairs;
  if (profile.joints.size() == kSharedPoints) {
    // The shared order: left arm 5-8 and right arm 9-12, left leg 13-16 and right leg 17-20.
    for (int k = 0; k < 4; ++k) pairs.emplace_back(5 + k, 9 + k);
    for (int k = 0; k < 4; ++k) pairs.emplace_back(13 + k, 17 + k);
    return pairs;
  }
  for (std::size_t i = 0; i < profile.joints.size(); ++i)
    for (const auto& candidate : counterpart_names(profile.joints[i])) {
      const int k = index_of(profile.joints, candidate);
      if (k > int(i)) {
        pairs.emplace_back(int(i), k);
        break;
      }
    }
  return pairs;
}

SkeletonProfile humanoid_profile(const HumanoidMap& map, const BvhDocument& doc,
                                 const std::string& source) {
  auto bones = resolve_bones(map, doc, source);
  auto node = [&](Bone b) { return bones[static_cast<std::size_t>(b)]; };
  // The shared order of the 21 points (profile.h), by role; the chest point is the upper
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
  if (const auto t = torso_mapped
                         ? torso_joints(doc, position, node(Bone::Hips), node(Bone::Head),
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

SkeletonProfile resolve_profile(const std::string& name_or_path, const std::string& profiles_dir) {
  const bool is_path = name_or_path.find('/') != std::string::npos || is_json_path(name_or_path);
  return load_profile(is_path ? name_or_path : profiles_dir + "/" + name_or_path + ".json");
}

SkeletonProfile detect_profile(const BvhDocument& doc, const std::string& source,
                               const std::string& profiles_dir) {
  namespace fs = std::filesystem;
  std::vector<std::string> paths;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(profiles_dir, ec))
    if (e.path().extension() == ".json") paths.push_back(e.path().string());
  if (ec)
    throw std::runtime_error(profiles_dir + ": cannot list the skeleton profiles: " + ec.message());
  std::sort(paths.begin(), paths.end());
  std::string why;
  for (const auto& p : paths) {
    const auto profile = load_profile(p);
    try {
      map_profile(profile, doc, source);
      return profile;
    } catch (const std::runtime_error& e) {
      why += std::string("\n  ") + e.what();
    }
  }
  throw std::runtime_error(source + ": fits no skeleton profile in " + profiles_dir +
                           " (use --skeleton FILE.json):" + why);
}

double body_scale_of(const BvhDocument& doc, const SkeletonProfile& profile,
                     const std::vector<int>& joint_map, double canonical_leg_length_m) {
  return canonical_leg_length_m > 0 ? canonical_leg_length_m / leg_length_m(doc, profile, joint_map)
                                    : 1.0;
}

SkeletonProfile profile_for_doc(const BvhDocument& doc, const std::string& source,
                                const SkeletonChoice& choice) {
  SkeletonProfile profile;
  bool measured = false;  // unit and up axis from the document, not from the profile
  if (!choice.name_or_file.empty()) {
    const std::string& given = choice.name_or_file;
    const auto file =
        is_json_path(given) ? read_json_object(given, "the skeleton profile") : nlohmann::json();
    if (file.contains("bones")) {  // a humanoid mapping, else a profile
      profile = humanoid_profile(apply_mapping(doc, file, given), doc, source);
    } else {
      profile = file.is_object() ? profile_from_json(file, given)
                                 : resolve_profile(given, choice.profiles_dir);
      map_profile(profile, doc, source);
    }
  } else {
    std::optional<HumanoidMap> map;
    std::string why;
    try {
      map = detect_humanoid(doc, source);
    } catch (const HumanoidError& e) {
      why = e.what();
    }
    if (choice.preferred && has_joints(*choice.preferred, doc)) {
      profile = *choice.preferred;
      measured = true;
    } else {
      try {
        profile = detect_profile(doc, source, choice.profiles_dir);
        measured = true;
      } catch (const std::runtime_error& e) {
        if (!map) throw HumanoidError(why + "; and " + e.what());
        profile = humanoid_profile(*map, doc, source);
      }
    }
    if (measured && map) {
      profile.up = map->up;
      profile.metres_per_unit = map->metres_per_unit;
    }
  }
  profile.body_scale = 1;
  if (choice.canonical_leg_length_m > 0)
    profile.body_scale = body_scale_of(doc, profile, map_profile(profile, doc, source),
                                       choice.canonical_leg_length_m);
  return profile;
}

}  // namespace strider::motion
