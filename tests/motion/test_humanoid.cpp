// The humanoid mapping on every shared skeleton convention and on variants made from them with
// the project's own tools: other naming schemes, up axes, units, Euler orders, channel
// layouts, extra joints and other rest poses. One table row per convention, one per variant.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <map>
#include <random>

#include "strider/motion/edit.h"
#include "strider/motion/humanoid.h"
#include "strider/motion/kinematics.h"
#include "support/rest_pose.h"
#include "support/test_data.h"
#include "support/variants.h"

using namespace strider;
using namespace strider::motion;
using strider::test::axis_angle;
using strider::test::turn_rest_below;

namespace {

using namespace strider::test::variants;

void check_mapping(const HumanoidMap& m, const Case& c, const std::string& where) {
  INFO(where);
  CHECK(to_string(m.up) == to_string(c.up));
  CHECK(m.metres_per_unit == Approx(c.metres_per_unit).epsilon(1e-9));
  for (int b = 0; b < kHumanBoneCount; ++b) {
    const std::string bone = to_string(static_cast<HumanBone>(b));
    const auto it = c.bones.find(bone);
    INFO(bone);
    CHECK(m.bones[std::size_t(b)] == (it == c.bones.end() ? std::string() : it->second));
  }
}

}  // namespace

TEST_CASE("humanoid mapping: every convention under every variant", "[humanoid][data]") {
  const auto vars = variants();
  for (const auto& conv : conventions()) {
    const Case base = load(conv);
    for (const auto& var : vars) {
      const Case c = var.make(base);
      const std::string where = std::string(conv.name) + " / " + var.name;
      try {
        check_mapping(detect_humanoid(c.doc, where), c, where);
      } catch (const HumanoidError& e) {
        FAIL(where << ": " << e.what());
      }
    }
  }
}

TEST_CASE("humanoid mapping: the variants keep the motion", "[humanoid][data]") {
  // The A-pose, arbitrary rest and layout variants change the file, not the world motion.
  const Case base = load(conventions()[1], 60);
  const auto fk = forward_kinematics(base.doc);
  using Make = std::function<Case(const Case&)>;
  const std::vector<Make> makes = {a_pose, arbitrary_rest, [](const Case& c) {
                                     Case o = c;
                                     o.doc = with_order(c.doc, EulerOrder::XYZ);
                                     return o;
                                   }};
  for (const auto& make : makes) {
    const Case v = make(base);
    const auto fv = forward_kinematics(v.doc);
    double worst = 0;
    for (std::size_t i = 0; i < fk.positions.size(); ++i)
      worst = std::max(worst, length(fk.positions[i] - fv.positions[i]));
    CHECK(worst < 1e-9);
  }
  // The A-pose rest really lowers the arms: the rest elbow is below the rest shoulder.
  // In a T-pose skeleton (m21) the A-pose rest really lowers the arms.
  const Case t = load(conventions()[3], 10);
  const Case a = a_pose(t);
  const auto rest = rest_positions(a.doc), rest0 = rest_positions(t.doc);
  const int u = a.doc.find_joint("LeftArm"), l = a.doc.find_joint("LeftForeArm");
  const double drop0 = rest0[std::size_t(u)].y - rest0[std::size_t(l)].y;
  const double drop = rest[std::size_t(u)].y - rest[std::size_t(l)].y;
  CHECK(std::fabs(drop0) < 1e-6);
  CHECK(drop == Approx(28.126045 * std::sin(kPi / 4)).epsilon(1e-6));
}

TEST_CASE("humanoid mapping: every shared take maps", "[humanoid][data]") {
  int checked = 0;
  for (const auto& path : test::all_bvh_files()) {
    const std::string s = path.string();
    const Convention* conv = nullptr;
    double unit = 0;
    if (s.find("bandai-locomotion") != std::string::npos ||
        path.filename().string().rfind("dataset-2_", 0) == 0) {
      conv = &conventions()[0];
      unit = 0.01;
    } else if (path.filename() == "cmu_131_01.bvh") {
      conv = &conventions()[1];
      unit = 0.0254 / 0.45;
    } else if (s.find("other-skeletons/xia") != std::string::npos) {
      conv = &conventions()[2];
      unit = 0.0254 / 0.45;
    } else if (s.find("other-skeletons/m21") != std::string::npos) {
      conv = &conventions()[3];
      // The style takes of this set are in the CMU conversion's unit, the content takes in cm.
      unit = path.filename().string().rfind("style_", 0) == 0 ? 0.0254 / 0.45 : 0.01;
    } else {
      continue;
    }
    Case c;
    c.doc = read_bvh_file(s);
    c.bones = conv->bones;
    c.metres_per_unit = unit;
    try {
      check_mapping(detect_humanoid(c.doc, s), c, s);
    } catch (const HumanoidError& e) {
      FAIL(e.what());
    }
    ++checked;
  }
  CHECK(checked >= 696 + 9 + 22);
}

namespace {
BvhDocument tree(const std::vector<std::tuple<std::string, int, vec3>>& joints) {
  BvhDocument d;
  for (const auto& [name, parent, offset] : joints) {
    BvhJoint j;
    j.name = name;
    j.parent = parent;
    j.offset = offset;
    j.channels = rotation_list(EulerOrder::ZYX);
    if (parent < 0)
      j.channels.insert(j.channels.begin(),
                        {Channel::Xposition, Channel::Yposition, Channel::Zposition});
    d.joints.push_back(j);
  }
  d.renumber_channels();
  d.frame_count = 2;
  d.frame_time = 1.0 / 30;
  d.motion.assign(std::size_t(d.channel_count) * 2, 0.0);
  for (int f = 0; f < 2; ++f) {
    d.frame(f)[0] = d.joints[0].offset.x;
    d.frame(f)[1] = d.joints[0].offset.y;
    d.frame(f)[2] = d.joints[0].offset.z;
  }
  return d;
}
}  // namespace

TEST_CASE("humanoid mapping: non-humanoids name the missing bone", "[humanoid]") {
  const auto chain = tree({{"a", -1, {0, 100, 0}},
                           {"b", 0, {0, 10, 0}},
                           {"c", 1, {0, 10, 0}},
                           {"d", 2, {0, 10, 0}},
                           {"e", 3, {0, 10, 0}}});
  CHECK_THROWS_WITH(detect_humanoid(chain, "chain.bvh"),
                    "chain.bvh: not a humanoid: no Hips: no joint has two legs and a spine "
                    "hanging from it");
  // A quadruped: hind legs, tail and a horizontal spine from the pelvis; front legs and a neck
  // from the chest. The legs and the head do not point opposite ways.
  std::vector<std::tuple<std::string, int, vec3>> q = {{"pelvis", -1, {0, 60, 0}}};
  auto leg = [&](const std::string& n, int parent, double x) {
    q.push_back({n + "_upper", parent, {x, 0, 0}});
    q.push_back({n + "_lower", int(q.size()) - 1, {0, -28, 0}});
    q.push_back({n + "_paw", int(q.size()) - 1, {0, -28, 0}});
    q.push_back({n + "_toe", int(q.size()) - 1, {0, -2, 6}});
  };
  leg("hind_l", 0, 8);
  leg("hind_r", 0, -8);
  q.push_back({"tail", 0, {0, 2, -30}});
  q.push_back({"back", 0, {0, 1, 25}});
  q.push_back({"chest", int(q.size()) - 1, {0, 1, 25}});
  const int chest = int(q.size()) - 1;
  leg("front_l", chest, 8);
  leg("front_r", chest, -8);
  q.push_back({"neck", chest, {0, 12, 12}});
  q.push_back({"head", int(q.size()) - 1, {0, 6, 14}});
  CHECK_THROWS_WITH(detect_humanoid(tree(q), "dog.bvh"),
                    Catch::Contains("dog.bvh: not a humanoid: no Hips: the legs below"));
  // No joints at all, and a user mapping that names a joint the file lacks.
  const auto cmu = read_bvh_file(test::golden("cmu_131_01.bvh").string());
  auto m = detect_humanoid(cmu, "cmu");
  auto j = to_json(m);
  j["bones"]["LeftHand"] = "LeftPaw";
  CHECK_THROWS_WITH(apply_mapping(cmu, j, "map.json"),
                    "map.json: mapping: LeftHand names joint 'LeftPaw', which the file does "
                    "not have");
}

TEST_CASE("humanoid mapping: JSON round trip and user mappings", "[humanoid][data]") {
  const auto doc = read_bvh_file(test::golden("dataset-2_walk_normal_013.bvh").string());
  const auto m = detect_humanoid(doc, "b");
  const auto j = to_json(m);
  CHECK(j["up"] == "+y");
  CHECK(j["metres_per_unit"] == 0.01);
  CHECK(j["bones"]["LeftUpperLeg"] == "UpperLeg_L");
  CHECK(j["bones"].size() == 21);  // no UpperChest
  const auto back = apply_mapping(doc, j, "b.json");
  CHECK(back.bones == m.bones);
  CHECK(back.up == m.up);
  CHECK(back.forward == m.forward);
  // A user's mapping wins over detection: swap the arms and leave up and unit to be measured.
  nlohmann::json user = j;
  user.erase("up");
  user.erase("metres_per_unit");
  user["bones"]["Chest"] = "Spine";
  user["bones"]["Spine"] = "Chest";
  const auto u = apply_mapping(doc, user, "user.json");
  CHECK(u[HumanBone::Chest] == "Spine");
  CHECK(u.metres_per_unit == 0.01);
  CHECK(to_string(u.up) == "+y");
  // Bad mappings.
  nlohmann::json bad = j;
  bad["bones"]["LeftPaw"] = "Hand_L";
  CHECK_THROWS_WITH(apply_mapping(doc, bad, "bad.json"),
                    Catch::Contains("bad.json: mapping: \"LeftPaw\" is not a Unity Humanoid bone"));
  bad = j;
  bad["bones"].erase("Head");
  CHECK_THROWS_WITH(apply_mapping(doc, bad, "bad.json"),
                    "bad.json: mapping: required bone Head is not mapped");
  bad = j;
  bad["up"] = "up";
  CHECK_THROWS_WITH(apply_mapping(doc, bad, "bad.json"),
                    Catch::Contains("\"up\": 'up' is not an axis"));
  bad = j;
  bad["bones"]["Spine"] = "Hips";
  CHECK_THROWS_WITH(apply_mapping(doc, bad, "bad.json"),
                    "bad.json: mapping: joint 'Hips' is named for both Hips and Spine");
  bad = j;
  bad["scale"] = 2;
  CHECK_THROWS_WITH(apply_mapping(doc, bad, "bad.json"), Catch::Contains("unknown key \"scale\""));
}

TEST_CASE("change_up_axis converts exactly and round-trips", "[humanoid][data]") {
  for (const char* file : {"golden/cmu_131_01.bvh", "golden/dataset-2_walk_normal_013.bvh"}) {
    const auto doc = trim(read_bvh_file((test::data_dir() / file).string()), 0, 120);
    const auto m = detect_humanoid(doc, file);
    // To Z up in millimetres and back.
    BvhDocument z = change_up_axis(doc, m.up, {2, 1});
    scale_lengths(z, m.metres_per_unit / 0.001);
    const auto mz = detect_humanoid(z, "z");
    CHECK(to_string(mz.up) == "+z");
    CHECK(mz.metres_per_unit == 0.001);
    CHECK(mz.bones == m.bones);
    // World positions are the turned ones: (x, y, z) -> (x, -z, y), times the scale.
    const auto f0 = forward_kinematics(doc), fz = forward_kinematics(z);
    const double s = m.metres_per_unit / 0.001;
    double worst = 0;
    for (std::size_t i = 0; i < f0.positions.size(); ++i) {
      const vec3 p = f0.positions[i], q = fz.positions[i];
      worst = std::max(worst, length(vec3{p.x, -p.z, p.y} * s - q));
    }
    CHECK(worst < 1e-9 * s * 200);
    BvhDocument back = z;
    scale_lengths(back, 0.001 / m.metres_per_unit);
    back = change_up_axis(back, {2, 1}, {1, 1});
    REQUIRE(back.channel_count == doc.channel_count);
    for (std::size_t k = 0; k < doc.joints.size(); ++k) {
      CHECK(doc.joints[k].channels == back.joints[k].channels);
      CHECK(length(doc.joints[k].offset - back.joints[k].offset) < 1e-9);
    }
    double value_error = 0;
    for (std::size_t c = 0; c < doc.motion.size(); ++c) {
      const double r = std::fmod(std::fabs(doc.motion[c] - back.motion[c]), 360.0);
      const double d = std::min(r, 360.0 - r);  // angles are equal modulo 360
      value_error = std::max(value_error, d);
    }
    CHECK(value_error < 1e-9);
    const auto fb = forward_kinematics(back);
    worst = 0;
    for (std::size_t i = 0; i < f0.positions.size(); ++i)
      worst = std::max(worst, length(f0.positions[i] - fb.positions[i]));
    CHECK(worst < 1e-9);
  }
}
