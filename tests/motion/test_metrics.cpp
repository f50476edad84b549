#include <catch2/catch.hpp>

#include "strider/motion/edit.h"
#include "strider/motion/kinematics.h"
#include "strider/motion/metrics.h"
#include "support/test_data.h"

using namespace strider;
using namespace strider::motion;

namespace {

SkeletonProfile profile(const char* name) {
  return load_profile(std::string(STRIDER_SOURCE_DIR) + "/configs/skeletons/" + name + ".json");
}
BvhDocument golden(const char* name) { return read_bvh_file(test::golden(name).string()); }

// The first frame of the take held still for `frames` frames at 60 fps, its root moved by
// x(t) = x0 + shift(t) (file units, t in seconds).
template <class F>
BvhDocument held_pose(const BvhDocument& take, int frames, F shift) {
  BvhDocument doc = trim(take, 0, 1);
  doc.frame_count = frames;
  doc.frame_time = 1.0 / 60;
  doc.motion.clear();
  const BvhJoint& root = doc.joints[0];
  for (int f = 0; f < frames; ++f) {
    std::vector<double> row(take.frame(0), take.frame(0) + take.channel_count);
    for (std::size_t c = 0; c < root.channels.size(); ++c)
      if (root.channels[c] == Channel::Xposition)
        row[std::size_t(root.first_channel) + c] += shift(f / 60.0);
    doc.motion.insert(doc.motion.end(), row.begin(), row.end());
  }
  return doc;
}

// The same with the root also raised by lift(t) (file units).
template <class F, class G>
BvhDocument held_pose(const BvhDocument& take, int frames, F shift, G lift) {
  BvhDocument doc = held_pose(take, frames, shift);
  const BvhJoint& root = doc.joints[0];
  for (int f = 0; f < frames; ++f)
    for (std::size_t c = 0; c < root.channels.size(); ++c)
      if (root.channels[c] == Channel::Yposition)
        doc.frame(f)[root.first_channel + int(c)] += lift(f / 60.0);
  return doc;
}

}  // namespace

TEST_CASE("a take against itself and against a moved copy: no error", "[metrics][data]") {
  const auto p = profile("bandai");
  const auto take = golden("dataset-2_walk_normal_013.bvh");
  const auto self = compare_motion(take, p, take, p);
  CHECK(self.mpjpe_cm < 1e-9);
  CHECK(self.bone_length_error_cm < 1e-6);
  CHECK(self.root_path_error_m < 1e-12);
  CHECK(self.heading_error_deg < 1e-9);
  CHECK(self.pose_statistics_distance < 1e-12);
  CHECK(self.take.foot_skate_cm_s == self.reference.foot_skate_cm_s);
  // Clean mocap: little skate, and at 30 fps resampled to 60 the rate does not matter.
  CHECK(self.take.foot_skate_cm_s < 20);
  CHECK(self.take.contact_frames > 100);

  BvhDocument shifted = take;
  const BvhJoint& root = shifted.joints[0];
  for (int f = 0; f < shifted.frame_count; ++f)
    for (std::size_t c = 0; c < root.channels.size(); ++c)
      if (root.channels[c] == Channel::Xposition || root.channels[c] == Channel::Zposition)
        shifted.frame(f)[root.first_channel + int(c)] += 123.0;
  const auto moved = compare_motion(shifted, p, take, p);
  CHECK(moved.mpjpe_cm < 1e-6);
  CHECK(moved.root_path_error_m < 1e-9);
  CHECK(moved.pose_statistics_distance < 1e-9);
  // An elderly walk is further from a normal walk in pose statistics than the normal walk is
  // from another normal walk.
  const auto elderly = compare_motion(golden("dataset-2_walk_elderly_001.bvh"), p, take, p);
  const auto normal = compare_motion(golden("dataset-2_walk-turn-left_normal_001.bvh"), p, take, p);
  CHECK(elderly.pose_statistics_distance > 1.5 * normal.pose_statistics_distance);
  CHECK(moved.take.foot_skate_cm_s == Approx(self.take.foot_skate_cm_s).epsilon(1e-6));
}

TEST_CASE("foot skate and jerk by hand: a held pose sliding or moving along a cubic",
          "[metrics][data]") {
  const auto p = profile("bandai");  // centimetres
  const auto take = golden("dataset-2_walk_normal_013.bvh");
  const auto still = motion_measures(held_pose(take, 120, [](double) { return 0.0; }), p);
  CHECK(still.foot_skate_cm_s == Approx(0).margin(1e-9));
  CHECK(still.jerk_m_s3 == Approx(0).margin(1e-6));
  // A planted joint of the held pose is planted in all 119 frame steps.
  const int planted = still.contact_frames;
  CHECK(planted > 0);
  CHECK(planted % 119 == 0);
  const auto sliding =
      motion_measures(held_pose(take, 120, [](double t) { return 50.0 * t; }), p);  // 50 cm/s
  CHECK(sliding.foot_skate_cm_s == Approx(50).epsilon(1e-9));
  CHECK(sliding.foot_skate_share == 1.0);
  CHECK(sliding.contact_frames == planted);
  CHECK(sliding.jerk_m_s3 == Approx(0).margin(1e-6));
  // x = 50 t^3 cm: jerk 6 * 0.5 = 3 m/s^3 for every joint.
  const auto cubic =
      motion_measures(held_pose(take, 120, [](double t) { return 50.0 * t * t * t; }), p);
  CHECK(cubic.jerk_m_s3 == Approx(3).epsilon(1e-6));
}

TEST_CASE("takes of different skeleton families and rates compare, short takes are refused",
          "[metrics][data]") {
  const auto r = compare_motion(golden("cmu_131_01.bvh"), profile("cmu"),
                                golden("dataset-2_walk_normal_013.bvh"), profile("bandai"));
  CHECK(r.fps == 30);  // the reference's own rate
  CHECK(r.mpjpe_cm > 1);
  CHECK(r.mpjpe_cm < 100);
  CHECK(std::isfinite(r.heading_error_median_deg));
  const auto take = golden("dataset-2_walk_normal_013.bvh");
  CHECK_THROWS_WITH(motion_measures(trim(take, 0, 1), profile("bandai")),
                    Catch::Contains("too short"));
}

TEST_CASE("height-weighted foot skate and foot speed jumps by hand", "[metrics][data]") {
  const auto p = profile("bandai");  // centimetres
  const auto take = golden("dataset-2_walk_normal_013.bvh");
  // Sliding at 50 cm/s on its floor (every foot joint's lowest height is its constant height):
  // weight 1 on every step.
  const auto flat = motion_measures(held_pose(take, 120, [](double t) { return 50.0 * t; }), p);
  CHECK(flat.foot_skate_weighted_mean_of_joints_cm_s == Approx(50).epsilon(1e-9));
  CHECK(flat.foot_speed_jump_max_cm_s == Approx(0).margin(1e-6));
  // Per foot joint, normalised by the weights: 50 cm/s on each, weight 1 on all 119 steps.
  for (const auto& foot : flat.feet) {
    CHECK(foot.skate_weighted_cm_s == Approx(50).epsilon(1e-9));
    CHECK(foot.weight == Approx(119).epsilon(1e-12));
    // A joint the held pose plants is planted on every step, and slides on every one.
    CHECK((foot.contact_frames == 0 || foot.contact_frames == 119));
    CHECK(foot.sliding_share == (foot.contact_frames > 0 ? 1.0 : 0.0));
  }
  CHECK(flat.foot_skate_weighted_worst_cm_s == Approx(50).epsilon(1e-9));
  // Still on its floor for frames 0-9, then 1 cm up (one step of 1 cm in 1/60 s: a jump of
  // the feet's speed from 0 to 60 cm/s, then to 50) and sliding at 50 cm/s from frame 10 on:
  // 109 of the 119 steps slide, with weight 2 - 2^(1 / 2.5) each.
  auto from10 = [](double t) { return t * 60 < 9.5 ? 0.0 : 50.0 * (t - 10.0 / 60); };
  auto up = [](double t) { return t * 60 < 9.5 ? 0.0 : 1.0; };
  const auto raised = motion_measures(held_pose(take, 120, from10, up), p);
  CHECK(raised.foot_skate_weighted_mean_of_joints_cm_s ==
        Approx(50.0 * 109 / 119 * (2 - std::pow(2.0, 0.4))).epsilon(1e-9));
  CHECK(raised.foot_speed_jump_max_cm_s == Approx(60).epsilon(1e-9));
  // Per joint the weights are those of the steps: 9 still on the floor (1 each), the step up
  // (h 0.5 cm: 2 - 2^(0.5 / 2.5)) and the 109 sliding ones; only the sliding ones move.
  const double w1 = 2 - std::pow(2.0, 0.4), w_up = 2 - std::pow(2.0, 0.2);
  for (const auto& foot : raised.feet) {
    CHECK(foot.weight == Approx(9 + w_up + 109 * w1).epsilon(1e-9));
    CHECK(foot.skate_weighted_cm_s == Approx(50 * 109 * w1 / (9 + w_up + 109 * w1)).epsilon(1e-9));
    CHECK(foot.speed_jump_max_cm_s == Approx(60).epsilon(1e-9));
  }
  CHECK(raised.foot_skate_weighted_worst_cm_s == Approx(raised.feet[0].skate_weighted_cm_s));
  // 2.5 cm or more above the floor: no weight.
  auto high = [](double t) { return t * 60 < 9.5 ? 0.0 : 2.5; };
  const auto lifted = motion_measures(held_pose(take, 120, from10, high), p);
  CHECK(lifted.foot_skate_weighted_mean_of_joints_cm_s == Approx(0).margin(1e-9));
  CHECK(lifted.foot_skate_weighted_worst_cm_s == Approx(0).margin(1e-9));
}

TEST_CASE("bone direction p99 by hand: one forearm turned by 30 degrees", "[metrics][data]") {
  const auto p = profile("bandai");
  const auto take = golden("dataset-2_walk_normal_013.bvh");
  CHECK(compare_motion(take, p, take, p).bone_direction_p99_deg == Approx(0).margin(1e-4));
  // LowerArm_L turned by 30 degrees about an axis at right angles to its bone to Hand_L: that
  // bone (1 of the 20) turns by 30 degrees in every frame, no other bone moves.
  BvhDocument turned = take;
  const BvhJoint* elbow = nullptr;
  const BvhJoint* hand = nullptr;
  for (const auto& j : turned.joints) {
    if (j.name == "LowerArm_L") elbow = &j;
    if (j.name == "Hand_L") hand = &j;
  }
  REQUIRE(elbow);
  REQUIRE(hand);
  const vec3 bone = hand->offset * (1 / length(hand->offset));
  vec3 axis = cross(bone, std::abs(bone.y) < 0.9 ? vec3{0, 1, 0} : vec3{1, 0, 0});
  axis = axis * (1 / length(axis));
  const double half = deg_to_rad(30) / 2;
  const quat spin{std::cos(half), axis.x * std::sin(half), axis.y * std::sin(half),
                  axis.z * std::sin(half)};
  for (int f = 0; f < turned.frame_count; ++f) {
    double* row = turned.frame(f);
    REQUIRE(set_local_rotation(*elbow, row, local_transform(*elbow, row).rotation * spin, row));
  }
  const auto r = compare_motion(turned, p, take, p);
  CHECK(r.bone_direction_p99_deg == Approx(30).epsilon(1e-6));
  // By bone: the forearm's bone, keyed by its end point, alone at 30 degrees.
  const auto& by_bone = r.bone_direction_p99_by_bone_deg;
  CHECK(by_bone.size() == p.joints.size() - 1);
  for (const auto& [name, p99] : by_bone)
    CHECK(p99 == Approx(name == "Hand_L" ? 30.0 : 0.0).margin(1e-4));
  CHECK(r.reference.foot_skate_weighted_mean_of_joints_cm_s ==
        r.take.foot_skate_weighted_mean_of_joints_cm_s);
}
