// Retargeting between the shared skeleton conventions.
#include <catch2/catch.hpp>

#include <cmath>

#include "strider/motion/edit.h"
#include "strider/motion/kinematics.h"
#include "strider/motion/metrics.h"
#include "strider/motion/retarget.h"
#include "support/rest_pose.h"
#include "support/test_data.h"

using namespace strider;
using namespace strider::motion;

namespace {

BvhDocument take(const std::string& file, int frames = 0) {
  auto d = read_bvh_file((test::data_dir() / file).string());
  return frames > 0 && d.frame_count > frames ? trim(d, 0, frames) : d;
}

// Largest distance (metres) between the world positions of the mapped joints of two takes on
// the same skeleton.
double mapped_distance(const BvhDocument& a, const BvhDocument& b, const HumanoidMap& map) {
  const auto j = resolve_bones(map, a, "a");
  const auto fa = forward_kinematics(a), fb = forward_kinematics(b);
  double worst = 0;
  for (int f = 0; f < a.frame_count; ++f)
    for (int k : j)
      if (k >= 0) worst = std::max(worst, length(fa.positions_at(f)[k] - fb.positions_at(f)[k]));
  return worst * map.metres_per_unit;
}

// Mean angle (degrees) between the world directions of the mapped bones (towards the next mapped
// bone down the limbs and up the spine) of two takes on the same skeleton.
double mean_direction_error(const BvhDocument& a, const BvhDocument& b, const HumanoidMap& map) {
  const auto j = resolve_bones(map, a, "a");
  using B = HumanBone;
  const std::pair<B, B> bones[] = {{B::Hips, B::Head},
                                   {B::LeftUpperArm, B::LeftLowerArm},
                                   {B::LeftLowerArm, B::LeftHand},
                                   {B::RightUpperArm, B::RightLowerArm},
                                   {B::RightLowerArm, B::RightHand},
                                   {B::LeftUpperLeg, B::LeftLowerLeg},
                                   {B::LeftLowerLeg, B::LeftFoot},
                                   {B::RightUpperLeg, B::RightLowerLeg},
                                   {B::RightLowerLeg, B::RightFoot},
                                   {B::LeftFoot, B::LeftToes},
                                   {B::RightFoot, B::RightToes}};
  const auto fa = forward_kinematics(a), fb = forward_kinematics(b);
  double sum = 0;
  int count = 0;
  for (int f = 0; f < a.frame_count; ++f)
    for (auto [from, to] : bones) {
      const int p = j[std::size_t(from)], c = j[std::size_t(to)];
      if (p < 0 || c < 0) continue;
      const vec3 da = fa.positions_at(f)[c] - fa.positions_at(f)[p];
      const vec3 db = fb.positions_at(f)[c] - fb.positions_at(f)[p];
      const double cosine = dot(da, db) / (length(da) * length(db));
      sum += rad_to_deg(std::acos(std::clamp(cosine, -1.0, 1.0)));
      ++count;
    }
  return sum / count;
}

}  // namespace

TEST_CASE("retargeting a take onto its own skeleton is the identity", "[retarget][data]") {
  for (const char* file :
       {"golden/dataset-2_walk_normal_013.bvh", "golden/cmu_131_01.bvh",
        "other-skeletons/m21/content_walk.bvh", "other-skeletons/xia/angry_13_000.bvh"}) {
    INFO(file);
    const auto doc = take(file, 240);
    const auto r = retarget(doc, file, doc, file);
    CHECK(r.leg_ratio == Approx(1));
    CHECK(r.motion.channel_count == doc.channel_count);
    CHECK(mapped_distance(doc, r.motion, r.target) <= 1e-4);  // 0.1 mm
  }
}

TEST_CASE("Bandai -> CMU -> Bandai keeps the bones' world directions", "[retarget][data]") {
  const auto cmu = take("golden/cmu_131_01.bvh", 2);
  for (const char* file :
       {"golden/dataset-2_walk_normal_013.bvh", "golden/dataset-2_walk-turn-left_normal_001.bvh",
        "golden/dataset-2_run_normal_001.bvh"}) {
    INFO(file);
    const auto bandai = take(file);
    const auto there = retarget(bandai, file, cmu, "cmu");
    CHECK(there.motion.joints.size() == cmu.joints.size());
    CHECK(there.motion.frame_count == bandai.frame_count);
    CHECK(there.leg_ratio == Approx(1.0).margin(0.1));
    // The CMU take itself: bones point where the Bandai bones point.
    const auto back = retarget(there.motion, "there", bandai, file);
    CHECK(mean_direction_error(bandai, back.motion, back.target) < 3.0);
    // And the hips follow the same path.
    CHECK(mapped_distance(bandai, back.motion, back.target) < 0.10);
  }
}

TEST_CASE("retargeted walks skate no more than their source", "[retarget][data]") {
  const auto bandai_profile =
      load_profile(std::string(STRIDER_SOURCE_DIR) + "/configs/skeletons/bandai.json");
  const auto cmu_profile =
      load_profile(std::string(STRIDER_SOURCE_DIR) + "/configs/skeletons/cmu.json");
  const auto cmu = take("golden/cmu_131_01.bvh", 2);
  for (const char* file :
       {"golden/dataset-2_walk_normal_013.bvh", "golden/dataset-2_walk_elderly_001.bvh",
        "golden/dataset-2_walk-turn-left_normal_001.bvh"}) {
    INFO(file);
    const auto bandai = take(file);
    const auto out = retarget(bandai, file, cmu, "cmu").motion;
    // Both measured on the source's contact frames (a CMU ankle sits at another height, so its
    // own contact labels would count other frames).
    const auto c = compare_motion(out, cmu_profile, bandai, bandai_profile);
    const double before = c.reference.foot_skate_cm_s, after = c.take.foot_skate_cm_s;
    UNSCOPED_INFO(file << ": foot skate " << before << " -> " << after << " cm/s");
    CHECK(after <= before + 1.0);
  }
}

TEST_CASE("retargeting writes the target's layout, unit and up axis", "[retarget][data]") {
  const auto bandai = take("golden/dataset-2_walk_normal_013.bvh", 60);
  auto cmu = take("golden/cmu_131_01.bvh", 2);
  cmu = convert_up_and_units(cmu, "cmu", SignedAxis{2, 1}, 0.001);
  const auto r = retarget(bandai, "bandai", cmu, "cmu z mm");
  CHECK(r.target.metres_per_unit == 0.001);
  CHECK(to_string(r.target.up) == "+z");
  for (std::size_t k = 0; k < cmu.joints.size(); ++k) {
    CHECK(r.motion.joints[k].name == cmu.joints[k].name);
    CHECK(r.motion.joints[k].channels == cmu.joints[k].channels);
  }
  const auto m = detect_humanoid(r.motion, "out");
  CHECK(to_string(m.up) == "+z");
  CHECK(m.metres_per_unit == 0.001);
  // Unmapped target joints stay at rest: the CMU finger joints have zero rotations.
  const int fingers = r.motion.find_joint("LFingers");
  for (int f = 0; f < r.motion.frame_count; ++f)
    for (int c : rotation_channels(r.motion.joints[std::size_t(fingers)]))
      CHECK(r.motion.frame(f)[r.motion.joints[std::size_t(fingers)].first_channel + c] == 0.0);
  // A target that is no humanoid.
  BvhDocument chain = bandai;
  chain.joints.resize(2);
  chain.joints[1].end_site = false;
  chain.renumber_channels();
  chain.motion.resize(std::size_t(chain.channel_count) * std::size_t(chain.frame_count));
  CHECK_THROWS_WITH(retarget(bandai, "bandai", chain, "two.bvh"),
                    Catch::StartsWith("two.bvh: not a humanoid: no Hips"));
}

TEST_CASE("retargeting does not depend on the target's rest pose", "[retarget][data]") {
  const auto bandai = take("golden/dataset-2_walk_normal_013.bvh", 90);
  const auto cmu = take("golden/cmu_131_01.bvh", 2);
  // The CMU skeleton with its arms in an A-pose and every limb bone's rest turned at random.
  BvhDocument other = cmu;
  std::uint64_t state = 12345;
  auto uniform = [&] {  // a small LCG: the test only needs some spread of turns
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return double(state >> 11) / 9007199254740992.0 * 2 - 1;
  };
  for (const char* name : {"LeftShoulder", "RightShoulder", "LeftElbow", "RightElbow", "LeftHip",
                           "RightHip", "LeftKnee", "RightKnee", "lowerback"}) {
    const vec3 axis{uniform(), uniform(), uniform()};
    test::turn_rest_below(other, other.find_joint(name), test::axis_angle(axis, 0.8 * uniform()));
  }
  test::turn_rest_below(other, other.find_joint("LeftShoulder"),
                        test::axis_angle({0, 0, 1}, -kPi / 4));
  REQUIRE(length(other.joints[std::size_t(other.find_joint("LeftElbow"))].offset -
                 cmu.joints[std::size_t(cmu.find_joint("LeftElbow"))].offset) > 1);
  const auto a = retarget(bandai, "bandai", cmu, "cmu");
  const auto b = retarget(bandai, "bandai", other, "other");
  CHECK(b.target.bones == a.target.bones);
  CHECK(mapped_distance(a.motion, b.motion, a.target) < 1e-6);
}

TEST_CASE("retargeting keeps the facing across rest poses", "[retarget][data]") {
  // Bandai's rest lies along +x, CMU's stands up: the shoulders must still face where the
  // source's face (the rest alignment fixes the turn about each bone, not only its direction).
  const auto bandai_profile =
      load_profile(std::string(STRIDER_SOURCE_DIR) + "/configs/skeletons/bandai.json");
  const auto cmu_profile =
      load_profile(std::string(STRIDER_SOURCE_DIR) + "/configs/skeletons/cmu.json");
  const auto cmu = take("golden/cmu_131_01.bvh", 480);
  const auto bandai = take("golden/dataset-2_walk_normal_013.bvh");
  const auto to_bandai = retarget(cmu, "cmu", bandai, "bandai").motion;
  const auto c1 = compare_motion(to_bandai, bandai_profile, cmu, cmu_profile);
  CHECK(c1.heading_error_deg < 3.0);
  CHECK(c1.root_path_error_m < 0.01);
  const auto to_cmu = retarget(bandai, "bandai", cmu, "cmu").motion;
  const auto c2 = compare_motion(to_cmu, cmu_profile, bandai, bandai_profile);
  CHECK(c2.heading_error_deg < 3.0);
}
