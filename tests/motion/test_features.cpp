#include <catch2/catch.hpp>

#include "strider/motion/edit.h"
#include "strider/motion/features.h"
#include "strider/motion/kinematics.h"
#include "support/test_data.h"

using namespace strider;
using namespace strider::motion;

namespace {

SkeletonProfile profile(const char* name) {
  return load_profile(std::string(STRIDER_SOURCE_DIR) + "/configs/skeletons/" + name + ".json");
}
BvhDocument golden60(const char* name) {
  return resample(read_bvh_file(test::golden(name).string()), 60);
}

Features features_of(const BvhDocument& doc, const SkeletonProfile& p) {
  return compute_features(doc, p, map_profile(p, doc, "test"), {});
}

double max_difference(const Features& a, const Features& b) {
  REQUIRE(a.values.size() == b.values.size());
  double d = 0;
  for (std::size_t i = 0; i < a.values.size(); ++i)
    d = std::max(d, std::fabs(a.values[i] - b.values[i]));
  return d;
}

// The take turned by `yaw` about +Y and moved by `shift` (file units), through its root joint.
BvhDocument moved(BvhDocument doc, double yaw, vec3 shift) {
  const BvhJoint& root = doc.joints[0];
  std::vector<int> rot, pos;
  for (std::size_t c = 0; c < root.channels.size(); ++c)
    (is_position(root.channels[c]) ? pos : rot).push_back(int(c));
  REQUIRE(rot.size() == 3);
  REQUIRE(pos.size() == 3);
  const auto order =
      euler_order_from_axes(axis_of(root.channels[rot[0]]), axis_of(root.channels[rot[1]]),
                            axis_of(root.channels[rot[2]]));
  const quat turn = quat_from_axis(1, yaw);
  for (int f = 0; f < doc.frame_count; ++f) {
    double* row = doc.frame(f) + root.first_channel;
    const Transform t = local_transform(root, doc.frame(f));
    const vec3 p = rotate(turn, t.translation) + shift;
    for (int k : pos) row[k] = at(p, axis_of(root.channels[std::size_t(k)]));
    std::array<double, 3> near{};
    for (int k = 0; k < 3; ++k) near[std::size_t(k)] = deg_to_rad(row[rot[std::size_t(k)]]);
    const auto e = euler_from_quat_near(order, turn * t.rotation, near);
    for (int k = 0; k < 3; ++k) row[rot[std::size_t(k)]] = rad_to_deg(e[std::size_t(k)]);
  }
  return doc;
}

}  // namespace

TEST_CASE("skeleton profiles load, give 73 channels and name what a file lacks", "[features]") {
  const auto bandai = profile("bandai"), cmu = profile("cmu");
  CHECK(bandai.joints.size() == 21);
  CHECK(cmu.joints.size() == 21);
  CHECK(bandai.channels() == 73);
  const auto doc = read_bvh_file(test::golden("dataset-2_run_normal_001.bvh").string());
  CHECK_THROWS_WITH(
      map_profile(cmu, doc, "run.bvh"),
      Catch::StartsWith(
          "run.bvh: does not fit skeleton profile 'cmu': no joint Chest2, LeftCollar,"));
  CHECK(profile_mirror_pairs(bandai).size() == 8);
  CHECK(profile_mirror_pairs(cmu).size() == 8);
}

TEST_CASE("features do not change when the take is moved or turned about the vertical",
          "[features][data]") {
  for (const char* name : {"dataset-2_walk-turn-left_normal_001.bvh", "cmu_131_01.bvh"}) {
    CAPTURE(name);
    const auto p = profile(name[0] == 'c' ? "cmu" : "bandai");
    const auto doc = golden60(name);
    const auto base = features_of(doc, p);
    CHECK(max_difference(base, features_of(moved(doc, 0, {100, 0, -50}), p)) < 1e-5);
    CHECK(max_difference(base, features_of(moved(doc, 1.1, {0, 0, 0}), p)) < 1e-5);
    CHECK(max_difference(base, features_of(moved(doc, -2.5, {-30, 0, 80}), p)) < 1e-5);
  }
}

TEST_CASE("mirroring features matches the features of the mirrored take, twice is the identity",
          "[features][data]") {
  const auto p = profile("bandai");
  const auto doc = golden60("dataset-2_walk-turn-left_normal_001.bvh");
  const auto pairs = profile_mirror_pairs(p);
  auto f = features_of(doc, p);
  const auto original = f;
  mirror_features(f, pairs);
  CHECK(max_difference(f, features_of(mirror(doc), p)) < 1e-6);
  mirror_features(f, pairs);
  CHECK(f.values == original.values);
}

TEST_CASE("features back to world positions reproduce FK over a whole window", "[features][data]") {
  for (const char* name : {"dataset-2_walk_elderly_001.bvh", "cmu_131_01.bvh"}) {
    CAPTURE(name);
    const auto p = profile(name[0] == 'c' ? "cmu" : "bandai");
    const auto doc = golden60(name);
    const auto map = map_profile(p, doc, name);
    const auto f = compute_features(doc, p, map, {});
    REQUIRE(f.frames >= 240);
    const int J = int(p.joints.size());
    const auto world = world_positions(f, J, f.yaw[0], f.reference[0]);
    const auto fk = forward_kinematics(doc);
    double worst = 0;
    for (int t = 0; t < 240; ++t)
      for (int j = 0; j < J; ++j) {
        const vec3 want = fk.positions_at(t)[map[std::size_t(j)]] * p.metres_per_unit;
        worst = std::max(worst, length(world[std::size_t(t) * (J + 1) + j + 1] - want));
      }
    CHECK(worst < 0.001);  // 1 mm
  }
}

TEST_CASE("on walking takes each foot is planted 40-75 % of the frames", "[features][data]") {
  const auto p = profile("bandai");
  for (const char* name : {"dataset-2_walk_normal_013.bvh", "dataset-2_walk_elderly_001.bvh"}) {
    CAPTURE(name);
    const auto f = features_of(golden60(name), p);
    const FeatureLayout layout(int(p.joints.size()));
    REQUIRE(f.channels == layout.channels);
    for (int side = 0; side < 2; ++side) {
      const int ankle = layout.contact(2 * side), toe = layout.contact(2 * side + 1);
      int planted = 0;
      for (int t = 0; t < f.frames; ++t) planted += (f.row(t)[ankle] > 0 || f.row(t)[toe] > 0);
      const double share = double(planted) / f.frames;
      CAPTURE(side, share);
      CHECK(share >= 0.40);
      CHECK(share <= 0.75);
    }
  }
}

TEST_CASE("a skeleton profile goes through JSON unchanged", "[features]") {
  for (const char* name : {"bandai", "cmu"}) {
    const auto p = profile(name);
    const auto q = profile_from_json(nlohmann::json::parse(profile_to_json(p).dump()), "test");
    CHECK(q.name == p.name);
    CHECK(q.metres_per_unit == p.metres_per_unit);
    CHECK(q.joints == p.joints);
    CHECK(q.parents == p.parents);
    CHECK(q.contacts == p.contacts);
    CHECK(q.left_hip == p.left_hip);
    CHECK(q.right_shoulder == p.right_shoulder);
  }
  CHECK_THROWS_WITH(profile_from_json(nlohmann::json::object(), "x.json"),
                    Catch::StartsWith("x.json: bad skeleton profile"));
}
