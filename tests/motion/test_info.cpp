#include <catch2/catch.hpp>

#include "strider/motion/info.h"
#include "test_data.h"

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
