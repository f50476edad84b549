#include <catch2/catch.hpp>

#include <filesystem>

#include "strider/common/fileio.h"
#include "strider/common/tensor_file.h"
#include "strider/motion/prep.h"
#include "test_data.h"

using namespace strider;
using namespace strider::motion;

namespace {
const std::string kConfigs = std::string(STRIDER_SOURCE_DIR) + "/configs";
std::vector<std::string> golden_bandai() {
  std::vector<std::string> files;
  for (const char* n : {"dataset-2_run_normal_001.bvh", "dataset-2_walk-turn-left_normal_001.bvh",
                        "dataset-2_walk_elderly_001.bvh", "dataset-2_walk_normal_013.bvh"})
    files.push_back(test::golden(n).string());
  return files;
}
}  // namespace

TEST_CASE("prep config: defaults, the committed file, and clear errors", "[prep]") {
  const auto c = prep_settings().load(kConfigs + "/prep.json");
  CHECK(c.fps == 60);
  CHECK(c.window == 240);
  CHECK(c.mirror);
  const auto dir = std::filesystem::temp_directory_path() / "strider-prep-test";
  std::filesystem::create_directories(dir);
  const auto bad = (dir / "bad.json").string();
  write_file_atomic(bad, R"({"fps": 60, "windw": 240})");
  CHECK_THROWS_WITH(prep_settings().load(bad), Catch::Contains("bad.json: unknown key 'windw'"));
  write_file_atomic(bad, R"({"window": 241})");
  CHECK_THROWS_WITH(prep_settings().load(bad), Catch::Contains("window must be even"));
  write_file_atomic(bad, R"({"style_group": 99})");
  CHECK_THROWS_WITH(prep_settings().load(bad),
                    Catch::Contains("must be groups of label_regex (it has 2)"));
}

TEST_CASE("profiles are detected from joint names; a misfit lists what it lacks", "[prep][data]") {
  const auto cmu = read_bvh_file(test::golden("cmu_131_01.bvh").string());
  CHECK(detect_profile(cmu, "cmu", kConfigs + "/skeletons").name == "cmu");
  const auto bandai = read_bvh_file(test::golden("dataset-2_run_normal_001.bvh").string());
  CHECK(detect_profile(bandai, "b", kConfigs + "/skeletons").name == "bandai");
  BvhDocument odd = bandai;
  for (auto& j : odd.joints)
    if (j.name == "Head") j.name = "Skull";
  CHECK_THROWS_WITH(detect_profile(odd, "odd.bvh", kConfigs + "/skeletons"),
                    Catch::Contains("odd.bvh: fits no skeleton profile") &&
                        Catch::Contains("'bandai': no joint Head"));
}

TEST_CASE("prepared clips: labels, mirrored windows, statistics, and an exact round trip",
          "[prep][data]") {
  const auto profile = resolve_profile("bandai", kConfigs + "/skeletons");
  const auto clips = prepare_clips(golden_bandai(), {"bandai", kConfigs + "/skeletons"},
                                   prep_settings().load(kConfigs + "/prep.json"));
  // 134, 202, 826 and 418 feature rows -> 1 + 1 + 6 + 3 windows, twice with mirroring.
  REQUIRE(clips.windows.size() == 22);
  CHECK(clips.labels[0].content == "run");
  CHECK(clips.labels[0].style == "normal");
  CHECK(clips.labels[2].content == "walk-turn-left");
  CHECK(clips.labels[4].style == "elderly");
  CHECK(clips.labels[1].mirrored);
  CHECK(!clips.labels[0].mirrored);
  CHECK(clips.stats.std[0] == clips.stats.std[10]);
  const auto path =
      (std::filesystem::temp_directory_path() / "strider-prep-test" / "clips.bin").string();
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  save_clips(clips, path);
  const auto back = load_clips(path);
  REQUIRE(back.windows.size() == clips.windows.size());
  for (std::size_t i = 0; i < clips.windows.size(); ++i) {
    REQUIRE(back.windows[i].values == clips.windows[i].values);
    REQUIRE(back.windows[i].mask == clips.windows[i].mask);
    REQUIRE(back.labels[i].file == clips.labels[i].file);
    REQUIRE(back.labels[i].start == clips.labels[i].start);
    REQUIRE(back.labels[i].mirrored == clips.labels[i].mirrored);
  }
  CHECK(back.stats.mean == clips.stats.mean);
  CHECK(back.profile == "bandai");
  // The clip set carries its profile and the first take's skeleton (one frame at the set's rate).
  CHECK(back.profile_definition == clips.profile_definition);
  CHECK(profile_from_json(back.profile_definition, "clips").joints.size() == 21);
  const auto skeleton = parse_bvh(back.skeleton, "skeleton");
  CHECK(skeleton.frame_count == 1);
  CHECK(skeleton.frame_time == Approx(1.0 / 60));
  CHECK(skeleton.joint_count() == 22);
  auto bytes = read_text_file(path);
  bytes[bytes.size() / 3] ^= 1;
  write_file_atomic(path, bytes);
  CHECK_THROWS_WITH(load_clips(path), Catch::Contains("clips.bin: CRC mismatch"));
  write_file_atomic(path, "STRIDRNN not a clip set");
  CHECK_THROWS_WITH(load_clips(path), Catch::Contains("not a strider clip set (wrong magic)"));
}

TEST_CASE("write_file_atomic writes through to a device instead of replacing it", "[prep]") {
  write_file_atomic("/dev/null", "discarded");
  CHECK(std::filesystem::is_character_file("/dev/null"));
}

TEST_CASE("shards merged give the file of one run over all the takes, byte for byte",
          "[prep][data]") {
  const SkeletonChoice profile{"", kConfigs + "/skeletons"};  // each take's own
  const auto config = prep_settings().load(kConfigs + "/prep.json");
  auto files = golden_bandai();  // 4 takes; the third of another skeleton, which starts shard 2
  files[2] = (test::data_dir() / "other-skeletons/m21/content_walk.bvh").string();
  const auto whole = prepare_clips(files, profile, config);
  REQUIRE(whole.take_moments.size() == 4);
  // Shards 0..2 of 3: takes [0, 1), [1, 2), [2, 4); merged in any order.
  std::vector<ClipSet> shards;
  for (int k : {2, 0, 1}) shards.push_back(prepare_shard(files, profile, config, {k, 3}));
  CHECK(shards[0].shard.first_take == 2);
  CHECK(shards[0].take_moments.size() == 2);
  CHECK(shards[0].windows.front().source == 2);     // sources count in the whole list
  CHECK(shards[0].stats.mean != whole.stats.mean);  // a shard's own statistics
  const std::vector<std::string> names = {"s2", "s0", "s1"};
  const auto merged = merge_shards(shards, names);
  CHECK(serialize_clips(merged) == serialize_clips(whole));
  // Each take's moments are its windows' own: frames 2 x 134 for the first (mirrored too).
  CHECK(whole.take_moments[0].frames == 268);
  // The shard header and the moments survive a file.
  const auto back = parse_clips(serialize_clips(shards[0]), "shard");
  CHECK(back.shard.index == 2);
  CHECK(back.shard.count == 3);
  CHECK(back.shard.takes == 4);
  CHECK(serialize_clips(back) == serialize_clips(shards[0]));

  CHECK_THROWS_WITH(merge_shards({shards[0], shards[1]}, {"s2", "s0"}),
                    "the shards given are 0 2 of 3: each of 0 to 2 is needed exactly once");
  CHECK_THROWS_WITH(merge_shards({shards[1], shards[1], shards[2]}, {"a", "b", "c"}),
                    "b: shard 0 is given twice");
  CHECK_THROWS_WITH(merge_shards({whole}, {"all.bin"}),
                    "all.bin: is a whole clip set, not a shard (motion-prep --shard K/N)");
  auto other = config;
  other.stride = 60;
  auto foreign = shards;
  foreign[2] = prepare_shard(files, profile, other, {1, 3});
  CHECK_THROWS_WITH(merge_shards(foreign, names),
                    "s1: shard 1 is not of the same preparation as s0 (the prep config differs)");
  // Shard 0 of 5 of 4 takes is takes [0 * 4 / 5, 1 * 4 / 5) = [0, 0): none.
  CHECK_THROWS_WITH(prepare_shard(files, profile, config, {0, 5}),
                    "shard 0/5 has no takes: there are only 4 takes for 5 shards");
  CHECK(parse_shard("3/8").index == 3);
  CHECK(parse_shard("3/8").count == 8);
  for (const char* bad : {"8/8", "1", "a/2", "-1/2", "1/0", "1/2/3", ""})
    CHECK_THROWS_AS(parse_shard(bad), std::invalid_argument);
}
