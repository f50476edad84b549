#include <catch2/catch.hpp>

#include "strider/motion/edit.h"
#include "strider/motion/info.h"
#include "support/test_data.h"

using namespace strider;
using namespace strider::motion;

TEST_CASE("unit guess from height", "[info]") {
  CHECK(std::string(guess_length_unit(170).name) == "cm");
  CHECK(std::string(guess_length_unit(1.8).name) == "m");
  CHECK(std::string(guess_length_unit(1650).name) == "mm");
  CHECK(std::string(guess_length_unit(67).name) == "in");
  CHECK(std::string(guess_length_unit(30).name) == "cmu");
}

TEST_CASE("summaries of the golden takes", "[info][data]") {
  const auto bandai =
      summarize(read_bvh_file(test::golden("dataset-2_walk_normal_013.bvh").string()), "b");
  CHECK(bandai.joints == 22);
  CHECK(bandai.end_sites == 5);
  CHECK(bandai.channels == 132);
  CHECK(bandai.frames == 210);
  CHECK(bandai.frame_rate == Approx(30).epsilon(1e-5));
  CHECK(bandai.duration == Approx(7.0).epsilon(1e-5));
  CHECK(bandai.unit == "cm");
  CHECK(bandai.height_m > 1.2);
  CHECK(bandai.height_m < 1.8);
  CHECK(bandai.box_min.y >= -1.0);                   // feet on the floor at y = 0 (cm)
  CHECK(bandai.box_max.z - bandai.box_min.z > 500);  // walks about 9 m

  const auto cmu = summarize(read_bvh_file(test::golden("cmu_131_01.bvh").string()), "c");
  CHECK(cmu.joints == 31);
  CHECK(cmu.frames == 994);
  CHECK(cmu.frame_rate == Approx(120).epsilon(1e-4));
  CHECK(cmu.unit == "cmu");
  CHECK(cmu.height_m > 1.2);
  CHECK(cmu.height_m < 1.9);

  const auto given = summarize(read_bvh_file(test::golden("cmu_131_01.bvh").string()), "c", 0.0625);
  CHECK(given.unit == "given");
  CHECK(given.height_m == Approx(cmu.height_units * 0.0625));
  const auto j = to_json(given);
  CHECK(j["frames"] == 994);
  CHECK(j["bbox_min_m"].size() == 3);
}

TEST_CASE("summaries along the real up axis, with the humanoid mapping", "[info][data]") {
  const auto doc = read_bvh_file(test::golden("dataset-2_walk_normal_013.bvh").string());
  const auto y = summarize(doc, "y");
  REQUIRE(y.humanoid);
  CHECK(to_string(y.up) == "+y");
  CHECK(y.forward == "+z");
  CHECK(std::fabs(y.floor_units) < 2);  // feet on the floor at y = 0 (cm)
  // The same take Z up in millimetres: the same person, not a 4.8 m one.
  BvhDocument z = change_up_axis(doc, {1, 1}, {2, 1});
  scale_lengths(z, 10);
  const auto s = summarize(z, "z");
  CHECK(s.unit == "mm");
  CHECK(to_string(s.up) == "+z");
  CHECK(s.forward == "-y");
  CHECK(s.height_m == Approx(y.height_m).epsilon(1e-9));
  CHECK(s.floor_units * s.metres_per_unit ==
        Approx(y.floor_units * y.metres_per_unit).margin(1e-9));
  const auto j = to_json(s);
  CHECK(j["up"] == "+z");
  CHECK(j["humanoid"]["metres_per_unit"] == 0.001);
  CHECK(j["humanoid"]["bones"]["LeftFoot"] == "Foot_L");
  CHECK(!j.contains("humanoid_error"));
  // --scale reaches the mapping too, so that the printed mapping is what the user asked for.
  CHECK(to_json(summarize(z, "z", 0.002))["humanoid"]["metres_per_unit"] == 0.002);
  // No humanoid: null, the reason, and the old height guess along +y.
  BvhDocument one = trim(doc, 0, 1);
  one.joints.resize(2);  // joint_Root and Hips only: Hips' End Site is gone with the rest
  one.joints[1].end_site = false;
  one.renumber_channels();
  one.motion.resize(std::size_t(one.channel_count));
  const auto n = to_json(summarize(one, "two.bvh"));
  CHECK(n["humanoid"].is_null());
  CHECK(n["humanoid_error"] ==
        "two.bvh: not a humanoid: no Hips: no joint has two legs and a spine hanging from it");
  CHECK(n["up"] == "+y");
  CHECK(n["forward"].is_null());
}
