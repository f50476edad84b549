#include <catch2/catch.hpp>

#include <charconv>
#include <cstring>
#include <string>
#include <vector>

#include "strider/motion/bvh.h"
#include "support/test_data.h"

using namespace strider;
using namespace strider::motion;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void require_identical(const BvhDocument& a, const BvhDocument& b) {
  REQUIRE(a.joints.size() == b.joints.size());
  for (std::size_t j = 0; j < a.joints.size(); ++j) {
    const auto &x = a.joints[j], &y = b.joints[j];
    REQUIRE(x.name == y.name);
    REQUIRE(x.parent == y.parent);
    REQUIRE(x.end_site == y.end_site);
    REQUIRE(x.channels == y.channels);
    REQUIRE(x.first_channel == y.first_channel);
    REQUIRE((same_bits(x.offset.x, y.offset.x) && same_bits(x.offset.y, y.offset.y) &&
             same_bits(x.offset.z, y.offset.z)));
  }
  REQUIRE(a.frame_count == b.frame_count);
  REQUIRE(same_bits(a.frame_time, b.frame_time));
  REQUIRE(a.channel_count == b.channel_count);
  REQUIRE(a.motion.size() == b.motion.size());
  REQUIRE(std::memcmp(a.motion.data(), b.motion.data(), a.motion.size() * sizeof(double)) == 0);
}

}  // namespace

TEST_CASE("every shared BVH file parses, and parse -> write -> parse is exact", "[bvh][data]") {
  const auto files = test::all_bvh_files();
  REQUIRE(files.size() >= 700);  // 696 Bandai takes + 5 golden takes
  for (const auto& path : files) {
    CAPTURE(path.string());
    const auto doc = read_bvh_file(path.string());
    REQUIRE(doc.frame_count > 0);
    REQUIRE(static_cast<std::size_t>(doc.frame_count) * doc.channel_count == doc.motion.size());
    for (std::size_t j = 0; j < doc.joints.size(); ++j)
      REQUIRE(doc.joints[j].parent < static_cast<int>(j));
    const std::string text = write_bvh(doc);
    const auto again = parse_bvh(text, "rewritten");
    require_identical(doc, again);
    REQUIRE(write_bvh(again) == text);  // the writer is a fixed point
  }
}

TEST_CASE("golden takes have the layouts the design describes", "[bvh][data]") {
  const auto cmu = read_bvh_file(test::golden("cmu_131_01.bvh").string());
  CHECK(cmu.joint_count() == 31);
  CHECK(cmu.frame_count == 994);
  CHECK(cmu.frame_time == 0.0083333);
  CHECK(cmu.channel_count == 96);
  CHECK(cmu.joints[0].channels.size() == 6);
  const auto bandai = read_bvh_file(test::golden("dataset-2_walk_normal_013.bvh").string());
  CHECK(bandai.joint_count() == 22);
  CHECK(bandai.end_site_count() == 5);
  CHECK(bandai.frame_count == 210);
  for (const auto& j : bandai.joints) CHECK(j.channels.size() == (j.end_site ? 0u : 6u));
  CHECK(bandai.joints[0].channels[3] == Channel::Zrotation);
  CHECK(bandai.joints[0].channels[4] == Channel::Xrotation);
}

TEST_CASE("writer keeps names with spaces and colons, and extreme numbers exactly", "[bvh]") {
  const std::string text =
      "HIERARCHY\nROOT mixamorig:Hips\n{\n\tOFFSET 1e-300 -0 .5\n\tCHANNELS 3 Xposition Yposition "
      "Zposition\n"
      "\tJOINT Left Up Leg\n\t{\n\t\tOFFSET 0 0 0\n\t\tCHANNELS 1 Zrotation\n\t}\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.0083333\n1.7976931348623157e308 4.9e-324 0.1 "
      "0.30000000000000004\n";
  const auto doc = parse_bvh(text, "names");
  CHECK(doc.joints[0].name == "mixamorig:Hips");
  CHECK(doc.joints[1].name == "Left Up Leg");
  require_identical(doc, parse_bvh(write_bvh(doc), "again"));
}

TEST_CASE("write_bvh_file replaces the target atomically", "[bvh]") {
  const auto dir = std::filesystem::temp_directory_path() / "strider-roundtrip-test";
  std::filesystem::create_directories(dir);
  const auto path = (dir / "out.bvh").string();
  const auto doc = read_bvh_file(test::golden("dataset-2_run_normal_001.bvh").string());
  write_bvh_file(doc, path);
  require_identical(doc, read_bvh_file(path));
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
  CHECK(entries == 1);  // no temporary left behind
  CHECK_THROWS_WITH(write_bvh_file(doc, (dir / "missing-dir" / "x.bvh").string()),
                    Catch::Contains("missing-dir/x.bvh") && Catch::Contains("cannot"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("motion values parse to std::from_chars's double, bit for bit", "[bvh]") {
  // Plain decimals take the parser's exact fast path; the others (exponents, more than 2^53 in
  // the digits, more than 19 digits, a '+') go to std::from_chars. Both must agree with it.
  const std::vector<std::string> values = {"0",
                                           "-0",
                                           "0.1",
                                           "-0.1",
                                           "5.",
                                           ".5",
                                           "-.5",
                                           "1.25",
                                           "0.3",
                                           "2.675",
                                           "-12.345678",
                                           "1e5",
                                           "-1.5E-3",
                                           "+1.5",
                                           "9007199254740992",
                                           "9007199254740993",
                                           "123456789.123456789",
                                           "1.00000000000000000001",
                                           "0.0000000000000000000000001",
                                           "179.99999999999997",
                                           "0.1000000000000000055511151231257827",
                                           "000000000000000000012.5"};
  std::string text =
      "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 1 Xposition\n End Site\n"
      " {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: " +
      std::to_string(values.size()) + "\nFrame Time: 0.1\n";
  for (const auto& v : values) text += v + "\n";
  const BvhDocument doc = parse_bvh(text, "values.bvh");
  REQUIRE(doc.motion.size() == values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::string& v = values[i];
    double expected = 0;
    const char* first = v.data() + (v[0] == '+');
    REQUIRE(std::from_chars(first, v.data() + v.size(), expected).ec == std::errc());
    INFO(v);
    CHECK(same_bits(doc.motion[i], expected));
  }
}
