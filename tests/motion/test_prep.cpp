#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <set>

#include "strider/common/fileio.h"
#include "strider/common/tensor_file.h"
#include "strider/motion/augment.h"
#include "strider/motion/edit.h"
#include "strider/motion/humanoid.h"
#include "strider/motion/kinematics.h"
#include "strider/motion/prep.h"
#include "support/test_data.h"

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

TEST_CASE("profiles are detected from joint names, a misfit lists what it lacks", "[prep][data]") {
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

TEST_CASE("bone-length factors: seeded, symmetric, within the spread", "[prep]") {
  const auto profile = resolve_profile("bandai", kConfigs + "/skeletons");
  const auto f = bone_length_factors(profile, 0.12, 7, 1);
  REQUIRE(f.size() == 21);
  CHECK(f[0] == 1);
  for (double x : f) {
    CHECK(x >= 1 / 1.12 - 1e-12);
    CHECK(x <= 1.12 + 1e-12);
  }
  for (const auto& [a, b] : profile_mirror_pairs(profile))
    CHECK(f[std::size_t(a)] == f[std::size_t(b)]);
  CHECK(bone_length_factors(profile, 0.12, 7, 1) == f);  // the same stream on every call
  CHECK(bone_length_factors(profile, 0.12, 7, 2) != f);  // another copy, other lengths
  CHECK(bone_length_factors(profile, 0.12, 8, 1) != f);  // another take, other lengths
  for (double x : bone_length_factors(profile, 0, 7, 1)) CHECK(x == 1);
  CHECK_THROWS_WITH(bone_length_factors(profile, 1.5, 7, 1), Catch::Contains("spread"));
}

TEST_CASE("with_bone_lengths scales each bone by its factor and keeps the feet on the floor",
          "[prep][data]") {
  const auto doc = read_bvh_file(test::golden("dataset-2_walk_normal_013.bvh").string());
  const auto profile = resolve_profile("bandai", kConfigs + "/skeletons");
  const auto map = map_profile(profile, doc, "walk");
  std::vector<double> factors(21, 1.0);
  factors[14] = factors[18] = 1.1;  // thighs (hip socket to knee)
  factors[15] = factors[19] = 0.9;  // shins (knee to ankle)
  factors[7] = 1.2;                 // the left upper arm only
  const auto varied = with_bone_lengths(doc, profile, map, factors);
  const auto before = profile_positions(doc, profile, map, 1);
  const auto after = profile_positions(varied, profile, map, 1);
  const std::size_t J = 21;
  const auto bone = [&](const std::vector<vec3>& p, int frame, int j) {
    return length(p[std::size_t(frame) * J + std::size_t(j)] -
                  p[std::size_t(frame) * J + std::size_t(profile.parents[std::size_t(j)])]);
  };
  for (int frame : {0, doc.frame_count / 2, doc.frame_count - 1}) {
    CHECK(bone(after, frame, 14) == Approx(1.1 * bone(before, frame, 14)).epsilon(1e-9));
    CHECK(bone(after, frame, 19) == Approx(0.9 * bone(before, frame, 19)).epsilon(1e-9));
    CHECK(bone(after, frame, 7) == Approx(1.2 * bone(before, frame, 7)).epsilon(1e-9));
    CHECK(bone(after, frame, 11) == Approx(bone(before, frame, 11)).epsilon(1e-9));
    CHECK(bone(after, frame, 2) == Approx(bone(before, frame, 2)).epsilon(1e-9));
  }
  // The legs changed from thigh + shin to 1.1 thigh + 0.9 shin; the hips' translation follows, so
  // a foot's height above the floor changes by about as much as the legs do, not by the change.
  const double legs = leg_length_m(varied, profile, map) / leg_length_m(doc, profile, map);
  const double thigh = bone(before, 0, 14), shin = bone(before, 0, 15);
  CHECK(legs == Approx((1.1 * thigh + 0.9 * shin) / (thigh + shin)).epsilon(1e-6));
  double lowest_before = 1e9, lowest_after = 1e9;
  for (int frame = 0; frame < doc.frame_count; ++frame) {
    lowest_before = std::min(lowest_before, before[std::size_t(frame) * J + 16].y);
    lowest_after = std::min(lowest_after, after[std::size_t(frame) * J + 16].y);
  }
  CHECK(std::abs(lowest_after - lowest_before) < 0.01);  // m: the toes still reach the floor
  CHECK(varied.frame_count == doc.frame_count);
  CHECK(varied.joints.size() == doc.joints.size());
  CHECK_THROWS_WITH(with_bone_lengths(doc, profile, map, std::vector<double>(20, 1.0)),
                    Catch::Contains("20 factors"));
}

TEST_CASE("prep with varied bone lengths: one more window per window, labelled, round trip",
          "[prep][data]") {
  auto config = prep_settings().load(kConfigs + "/prep.json");
  const std::vector<std::string> files = {golden_bandai()[0]};
  const auto plain = prepare_clips(files, {"bandai", kConfigs + "/skeletons"}, config);
  config.proportion_copies = 1;
  const auto clips = prepare_clips(files, {"bandai", kConfigs + "/skeletons"}, config);
  REQUIRE(plain.windows.size() == 2);  // one window and its mirror image
  REQUIRE(clips.windows.size() == 4);
  CHECK(clips.labels[0].proportions == 0);
  CHECK(clips.labels[2].proportions == 1);
  CHECK(clips.labels[2].content == "run");
  CHECK(clips.windows[2].source == clips.windows[0].source);  // one take: split together
  CHECK(clips.windows[0].values == plain.windows[0].values);
  CHECK(clips.windows[2].values != plain.windows[0].values);
  const auto dir = std::filesystem::temp_directory_path() / "strider-prep-test";
  std::filesystem::create_directories(dir);
  const auto path = (dir / "varied.clips.bin").string();
  save_clips(clips, path);
  const auto back = load_clips(path);
  REQUIRE(back.labels.size() == 4);
  CHECK(back.labels[2].proportions == 1);
  CHECK(back.labels[0].proportions == 0);
  // The exported varied window is the take with its bone lengths varied.
  const auto out = dir / "varied-export";
  std::filesystem::remove_all(out);
  CHECK(export_window_bvh(back, out.string()) == 4);
  const auto exported = read_bvh_file((out / "dataset-2_run_normal_001_0_p1.bvh").string());
  const auto take = resample(read_bvh_file(files[0]), 60);
  const auto profile = resolve_profile("bandai", kConfigs + "/skeletons");
  const auto map = map_profile(profile, take, "run");
  const auto expected =
      with_bone_lengths(take, profile, map, bone_length_factors(profile, 0.12, 0, 1));
  const auto head = [](const BvhDocument& d) { return length(d.joints[5].offset); };
  CHECK(head(exported) == Approx(head(expected)));
  CHECK(std::abs(head(exported) - head(take)) > 1e-3);
}

TEST_CASE(
    "varied placements: torso points, hip sockets, shoulders and toes move on their parents, "
    "limbs keep their bones",
    "[prep][data]") {
  const auto doc = read_bvh_file(test::golden("dataset-2_walk_normal_013.bvh").string());
  const auto profile = resolve_profile("bandai", kConfigs + "/skeletons");
  const auto map = map_profile(profile, doc, "walk");
  const auto turns = placement_turns(doc, profile, map, 10, 3, 1);
  REQUIRE(turns.size() == 21);
  const double limit = 10 * std::acos(-1.0) / 180;
  for (int j : {1, 2, 3, 4, 5, 6, 9, 10, 13, 16, 17, 20}) {
    CHECK(angle_of(turns[std::size_t(j)]) <= limit + 1e-12);
    CHECK(angle_of(turns[std::size_t(j)]) > 0);
  }
  for (int j : {0, 7, 8, 11, 12, 14, 15, 18, 19}) CHECK(turns[std::size_t(j)].w == 1);
  // The right hip socket's turn is the left's mirrored: the same angle.
  CHECK(angle_of(turns[17]) == Approx(angle_of(turns[13])));
  CHECK(angle_of(turns[20]) == Approx(angle_of(turns[16])));
  // Seeded: the same take and copy give the same turns, another copy others.
  CHECK(placement_turns(doc, profile, map, 10, 3, 1)[13].x == turns[13].x);
  CHECK(placement_turns(doc, profile, map, 10, 3, 2)[13].x != turns[13].x);
  CHECK(placement_turns(doc, profile, map, 0, 3, 1)[13].w == 1);
  CHECK_THROWS_WITH(placement_turns(doc, profile, map, 31, 3, 1),
                    Catch::Contains("[0, 30] degrees"));

  const auto varied = with_placements(doc, profile, map, turns);
  const auto before = profile_positions(doc, profile, map, 1);
  const auto after = profile_positions(varied, profile, map, 1);
  const std::size_t J = 21;
  const auto bone = [&](const std::vector<vec3>& p, int frame, int j) {
    return p[std::size_t(frame) * J + std::size_t(j)] -
           p[std::size_t(frame) * J + std::size_t(profile.parents[std::size_t(j)])];
  };
  for (int frame : {0, doc.frame_count / 2, doc.frame_count - 1}) {
    for (int j = 1; j < 21; ++j)  // every bone keeps its length
      CHECK(length(bone(after, frame, j)) == Approx(length(bone(before, frame, j))).epsilon(1e-9));
    // A limb's bones below a moved point keep their direction (the leg moves as one piece) ...
    for (int j : {14, 15, 7, 8})
      CHECK(length(bone(after, frame, j) - bone(before, frame, j)) < 1e-9);
    // ... and a moved point's bone turns by its turn's angle, seen in the frame of its parent.
    for (int j : {13, 16}) {
      const vec3 a = bone(before, frame, j), b = bone(after, frame, j);
      const double cosine = dot(a, b) / (length(a) * length(b));
      CHECK(std::acos(std::min(1.0, cosine)) <= angle_of(turns[std::size_t(j)]) + 1e-9);
      CHECK(length(a - b) > 1e-4);
    }
  }
  CHECK_THROWS_WITH(with_placements(doc, profile, map, std::vector<quat>(20)),
                    Catch::Contains("one turn and one mapped joint per point"));
}

TEST_CASE("a shifted hips joint moves along the pelvis alone, every other point stays",
          "[prep][data]") {
  for (const char* file : {"dataset-2_walk_normal_013.bvh", "cmu_131_01.bvh"}) {
    const auto doc = read_bvh_file(test::golden(file).string());
    const auto profile = detect_profile(doc, file, kConfigs + "/skeletons");
    const auto map = map_profile(profile, doc, file);
    const auto moved = with_hips_shift(doc, profile, map, 0.08);
    const auto before = profile_positions(doc, profile, map, 1);  // metres
    const auto after = profile_positions(moved, profile, map, 1);
    const std::size_t J = profile.joints.size();
    for (int frame : {0, doc.frame_count / 2, doc.frame_count - 1}) {
      const std::size_t row = std::size_t(frame) * J;
      for (std::size_t j = 1; j < J; ++j) CHECK(length(after[row + j] - before[row + j]) < 1e-9);
      // 8 cm up the spine (the body as it is: body_scale 1 here), towards the head.
      const vec3 d = after[row] - before[row];
      CHECK(length(d) == Approx(0.08).epsilon(1e-9));
      const vec3 up = before[row + 4] - before[row];
      CHECK(dot(d, up) / (length(d) * length(up)) > 0.8);
    }
    CHECK(with_hips_shift(doc, profile, map, 0).motion == doc.motion);
  }
  CHECK(hips_shift_draw(0.1, 4, 1) == hips_shift_draw(0.1, 4, 1));
  CHECK(hips_shift_draw(0.1, 4, 1) != hips_shift_draw(0.1, 4, 2));
  CHECK(std::abs(hips_shift_draw(0.1, 4, 1)) <= 0.1);
  CHECK_THROWS_WITH(hips_shift_draw(0.5, 4, 1), Catch::Contains("[0, 0.3] m"));
}

TEST_CASE("shoulder augmentation: the shoulders' two bones scale by their seeded factors alone",
          "[prep][data]") {
  const auto doc = read_bvh_file(test::golden("dataset-2_walk_normal_013.bvh").string());
  const auto profile = detect_profile(doc, "walk", kConfigs + "/skeletons");
  const auto map = map_profile(profile, doc, "walk");
  PrepConfig config;
  config.proportion_jitter = 0;  // every other bone as it is
  config.shoulder_jitter = 1;
  const auto [inner, outer] = shoulder_factors(1, 3, 1);
  CHECK(inner >= 0.5 - 1e-12);
  CHECK(inner <= 2 + 1e-12);
  CHECK(outer >= 0.5 - 1e-12);
  CHECK(outer <= 2 + 1e-12);
  CHECK(std::abs(std::log(inner)) + std::abs(std::log(outer)) > 0.01);  // something changes
  const auto varied = varied_take(doc, profile, map, config, 3, 1);
  const auto a = profile_positions(doc, profile, map, 1),
             b = profile_positions(varied, profile, map, 1);
  const std::size_t J = profile.joints.size();
  auto bone = [&](const std::vector<vec3>& x, int f, int j) {
    return length(x[std::size_t(f) * J + std::size_t(j)] -
                  x[std::size_t(f) * J + std::size_t(profile.parents[std::size_t(j)])]);
  };
  for (int f : {0, doc.frame_count - 1})
    for (int j = 1; j < int(J); ++j) {
      INFO(profile.joints[std::size_t(j)] << " frame " << f);
      const double factor = j == 5 || j == 9 ? inner : j == 6 || j == 10 ? outer : 1.0;
      CHECK(bone(b, f, j) == Approx(factor * bone(a, f, j)).epsilon(1e-9));
    }
  CHECK(shoulder_factors(1, 3, 1) == shoulder_factors(1, 3, 1));
  CHECK(shoulder_factors(1, 3, 2) != shoulder_factors(1, 3, 1));
  CHECK(shoulder_factors(0, 3, 1) == std::array<double, 2>{1, 1});
  CHECK_THROWS_WITH(shoulder_factors(4, 3, 1), Catch::Contains("[0, 3]"));
}

TEST_CASE(
    "a varied copy is seen through its take's mapping, even where it no longer reads "
    "as upright",
    "[prep][data]") {
  // The draws depend on the take's place in the list: Xia's old_13_000 as take 61 turns its
  // torso in copy 2 so far that the copy alone is not found upright.
  const std::string file = (test::data_dir() / "other-skeletons/xia/old_13_000.bvh").string();
  const std::vector<std::string> files(62, file);
  const int take = 61, copy = 2;
  const auto config = prep_settings().load(kConfigs + "/default-model-prep.json");
  const SkeletonChoice given{"", kConfigs + "/skeletons"};
  SkeletonChoice choice = given;
  choice.canonical_leg_length_m = config.canonical_leg_length_m;
  const auto doc = copy_source(read_bvh_file(file), config, take, 0);
  const auto profile = profile_for_doc(doc, file, choice);  // a humanoid mapping: Xia's names
  const auto map = map_profile(profile, doc, file);
  const auto varied = varied_take(doc, profile, map, config, take, copy);
  CHECK_THROWS_WITH(profile_for_doc(varied, file, choice), Catch::Contains("not an upright body"));

  const auto clips = prepare_clips(files, given, config);
  // Its windows are its features through the take's own mapping, scaled by its own legs.
  auto scaled = profile;
  scaled.body_scale = config.canonical_leg_length_m / leg_length_m(varied, profile, map);
  CHECK(std::abs(scaled.body_scale - profile.body_scale) > 1e-3);  // the bones were varied
  const auto expected = make_windows(compute_features(varied, scaled, map, config.features), take,
                                     config.window, config.stride);
  std::vector<const Window*> got;
  for (std::size_t i = 0; i < clips.labels.size(); ++i)
    if (clips.windows[i].source == take && clips.labels[i].proportions == copy &&
        !clips.labels[i].mirrored)
      got.push_back(&clips.windows[i]);
  REQUIRE(!got.empty());
  REQUIRE(got.size() == expected.size());
  CHECK(got[0]->values == expected[0].values);
}

TEST_CASE("speed augmentation: a varied copy plays its take faster or slower over the same path",
          "[prep][data]") {
  const auto file = test::golden("dataset-2_walk_normal_013.bvh").string();
  const auto raw = read_bvh_file(file);
  auto config = prep_settings().load(kConfigs + "/prep.json");
  config.proportion_copies = 2;  // copy 1's draw is 0.998; copy 2's, 0.872, shows the change
  config.proportion_jitter = 0;  // bones as they are: a copy differs by its speed alone
  config.speed_jitter = 0.25;
  const int copy = 2;
  const double f = speed_factor_draw(0.25, 0, copy);
  CHECK(f >= 0.8 - 1e-12);
  CHECK(f <= 1.25 + 1e-12);
  CHECK(std::abs(std::log(f)) > 0.01);
  CHECK(speed_factor_draw(0.25, 0, copy) == f);
  CHECK(speed_factor_draw(0.25, 0, 1) != f);
  CHECK(speed_factor_draw(0.25, 1, copy) != f);
  CHECK(speed_factor_draw(0, 0, 1) == 1);
  CHECK_THROWS_WITH(speed_factor_draw(1.5, 0, 1), Catch::Contains("[0, 1]"));

  const auto own = copy_source(raw, config, 0, 0);  // copy 0: the take as it is, at 60 fps
  CHECK(own.frame_count == resample(raw, 60).frame_count);
  const auto played = copy_source(raw, config, 0, copy);
  CHECK(played.frame_time == Approx(1.0 / 60));
  // The same duration of the source over f times fewer frames (within a frame's rounding).
  CHECK(std::abs((played.frame_count - 1) - (own.frame_count - 1) / f) <= 1.0);
  // The same path: the forward distance summed over frames is the same, covered f times faster.
  const auto profile = detect_profile(raw, "walk", kConfigs + "/skeletons");
  const auto map = map_profile(profile, raw, "walk");
  const FeatureLayout layout(int(profile.joints.size()));
  auto forward = [&](const BvhDocument& d) {
    const Features x = compute_features(d, profile, map, config.features);
    double sum = 0;
    for (int t = 0; t < x.frames; ++t) sum += x.row(t)[layout.root_vz()];
    return std::pair{sum, sum / x.frames};
  };
  const auto [distance, speed] = forward(own);
  const auto [played_distance, played_speed] = forward(played);
  REQUIRE(distance > 1.0);  // metres: the walk covers ground
  CHECK(played_distance == Approx(distance).epsilon(0.01));
  CHECK(played_speed == Approx(f * speed).epsilon(0.01));

  // Prepared and exported: the varied copy's windows are made from, and export, the played take.
  const auto clips = prepare_clips({file}, {"bandai", kConfigs + "/skeletons"}, config);
  const auto plain = [&] {
    auto c = config;
    c.speed_jitter = 0;
    return prepare_clips({file}, {"bandai", kConfigs + "/skeletons"}, c);
  }();
  int real_played = 0, real_plain = 0;
  for (std::size_t i = 0; i < clips.windows.size(); ++i)
    if (clips.labels[i].proportions == copy && !clips.labels[i].mirrored)
      for (float m : clips.windows[i].mask) real_played += m > 0;
  for (std::size_t i = 0; i < plain.windows.size(); ++i)
    if (plain.labels[i].proportions == copy && !plain.labels[i].mirrored)
      for (float m : plain.windows[i].mask) real_plain += m > 0;
  CHECK(real_plain > 0);
  CHECK(real_played != real_plain);
  const auto dir = std::filesystem::temp_directory_path() / "strider-prep-speed-test";
  std::filesystem::remove_all(dir);
  const int written = export_window_bvh(clips, dir.string());
  CHECK(written == int(clips.windows.size()));
  const auto exported = read_bvh_file((dir / "dataset-2_walk_normal_013_0_p2.bvh").string());
  REQUIRE(exported.frame_count > 1);
  // Its first two frames are the played take's (every channel, bones unvaried; as written).
  REQUIRE(exported.channel_count == played.channel_count);
  for (int t = 0; t < 2; ++t)
    for (int c = 0; c < exported.channel_count; ++c)
      CHECK(exported.frame(t)[c] == Approx(played.frame(t)[c]).margin(1e-4));
  std::filesystem::remove_all(dir);
}

namespace {

// Checks that `swung` turns the rotation channels of the joints of `points` by at most
// `degrees` and by more than a quarter of it somewhere, leaves every other channel as `doc` has
// it, and keeps every bone's length. Returns the swung take's points at frame 1.
std::vector<vec3> check_swung_points(const BvhDocument& doc, const BvhDocument& swung,
                                     const SkeletonProfile& profile, const std::vector<int>& map,
                                     double degrees, std::initializer_list<int> points) {
  std::set<int> channels;
  for (int point : points) {
    const BvhJoint& joint = doc.joints[std::size_t(map[std::size_t(point)])];
    for (int ch : rotation_channels(joint)) channels.insert(joint.first_channel + ch);
  }
  REQUIRE(channels.size() == 3 * points.size());
  double largest = 0;
  for (int f = 0; f < doc.frame_count; ++f)
    for (int c = 0; c < doc.channel_count; ++c) {
      const double d = swung.frame(f)[c] - doc.frame(f)[c];
      if (channels.count(c))
        largest = std::max(largest, std::abs(d));
      else
        CHECK(d == 0);
    }
  CHECK(largest <= degrees + 1e-9);
  CHECK(largest > degrees / 4);
  const auto a = profile_positions(doc, profile, map, 1),
             b = profile_positions(swung, profile, map, 1);
  for (std::size_t j = 1; j < profile.joints.size(); ++j) {
    const auto p = std::size_t(profile.parents[j]);
    CHECK(length(b[j] - b[p]) == Approx(length(a[j] - a[p])).epsilon(1e-9));
  }
  return b;
}

}  // namespace

TEST_CASE(
    "limb swing: the upper arms and legs, the joints either side, or the torso turn on slow seeded "
    "courses, nothing else moves",
    "[prep][data]") {
  const auto doc = read_bvh_file(test::golden("dataset-2_walk_normal_013.bvh").string());
  const auto profile = detect_profile(doc, "walk", kConfigs + "/skeletons");
  const auto map = map_profile(profile, doc, "walk");
  const double degrees = 20;
  const auto swung = with_limb_swing(doc, profile, map, degrees, degrees, 3, 1);
  REQUIRE(swung.frame_count == doc.frame_count);
  std::set<int> limb_channels;
  for (int point :
       {profile.left_shoulder, profile.right_shoulder, profile.left_hip, profile.right_hip}) {
    const BvhJoint& joint = doc.joints[std::size_t(map[std::size_t(point)])];
    for (int ch : rotation_channels(joint)) limb_channels.insert(joint.first_channel + ch);
  }
  REQUIRE(limb_channels.size() == 12);  // four ball joints, three rotation channels each
  for (int f = 0; f < doc.frame_count; ++f)
    for (int c = 0; c < doc.channel_count; ++c)
      if (!limb_channels.count(c)) CHECK(swung.frame(f)[c] == doc.frame(f)[c]);
  // The largest turn added to a limb channel and its largest change from one frame to the next.
  const auto course_extent = [&](const BvhDocument& turned) {
    double largest = 0, fastest = 0;
    for (int f = 0; f < doc.frame_count; ++f)
      for (int c : limb_channels) {
        const double d = turned.frame(f)[c] - doc.frame(f)[c];
        largest = std::max(largest, std::abs(d));
        if (f > 0)
          fastest = std::max(fastest, std::abs(d - (turned.frame(f - 1)[c] - doc.frame(f - 1)[c])));
      }
    return std::pair{largest, fastest};
  };
  const auto [largest, fastest] = course_extent(swung);
  CHECK(largest <= degrees + 1e-9);
  CHECK(largest > degrees / 4);  // the swing is there
  // At most pi x degrees per second: 2.1 degrees a frame at 30 fps.
  CHECK(fastest <= kPi * degrees * doc.frame_time + 1e-9);
  // The bones keep their lengths: the points move on their spheres.
  const auto a = profile_positions(doc, profile, map, 1),
             b = profile_positions(swung, profile, map, 1);
  const std::size_t J = profile.joints.size();
  for (std::size_t j = 1; j < J; ++j) {
    const auto p = std::size_t(profile.parents[j]);
    CHECK(length(b[j] - b[p]) == Approx(length(a[j] - a[p])).epsilon(1e-9));
  }
  CHECK(length(b[std::size_t(profile.left_hip) + 2] - a[std::size_t(profile.left_hip) + 2]) >
        0.01);  // the foot
  CHECK(with_limb_swing(doc, profile, map, degrees, degrees, 3, 1).motion == swung.motion);
  CHECK(with_limb_swing(doc, profile, map, degrees, degrees, 3, 2).motion != swung.motion);
  CHECK(with_limb_swing(doc, profile, map, 0, 0, 3, 1).motion == doc.motion);
  // The arms alone: their six channels turn as in the swing of both, the legs' stay.
  const auto arms = with_limb_swing(doc, profile, map, degrees, 0, 3, 1);
  std::set<int> arm_channels;
  for (int point : {profile.left_shoulder, profile.right_shoulder}) {
    const BvhJoint& joint = doc.joints[std::size_t(map[std::size_t(point)])];
    for (int ch : rotation_channels(joint)) arm_channels.insert(joint.first_channel + ch);
  }
  REQUIRE(arm_channels.size() == 6);
  for (int f = 0; f < doc.frame_count; f += 7)
    for (int c = 0; c < doc.channel_count; ++c)
      CHECK(arms.frame(f)[c] == (arm_channels.count(c) ? swung.frame(f)[c] : doc.frame(f)[c]));
  CHECK_THROWS_WITH(with_limb_swing(doc, profile, map, 91, 0, 3, 1), Catch::Contains("[0, 90]"));
  CHECK_THROWS_WITH(with_limb_swing(doc, profile, map, 0, -1, 3, 1), Catch::Contains("[0, 90]"));
  CHECK_THROWS_WITH(with_limb_swing(doc, profile, {0, 1}, 10, 10, 3, 1),
                    Catch::Contains("joint map"));
  // The shortest period 1 s is the default's draw exactly; shorter periods swing faster but
  // stay within the angle and within pi x degrees / period per second.
  CHECK(with_limb_swing(doc, profile, map, degrees, degrees, 3, 1, 1.0).motion == swung.motion);
  const double shortest = 0.3;
  const auto quick = with_limb_swing(doc, profile, map, degrees, degrees, 3, 1, shortest);
  const auto [quick_largest, quick_fastest] = course_extent(quick);
  CHECK(quick_largest <= degrees + 1e-9);
  CHECK(quick_fastest <= kPi * degrees / shortest * doc.frame_time + 1e-9);
  CHECK(quick_fastest > fastest);
  CHECK_THROWS_WITH(with_limb_swing(doc, profile, map, degrees, degrees, 3, 1, 0.2),
                    Catch::Contains("[0.25, 4]"));
  CHECK_THROWS_WITH(with_torso_swing(doc, profile, map, degrees, 3, 1, 5),
                    Catch::Contains("[0.25, 4]"));

  // The joints either side: clavicles, elbows, knees and ankles turn, within the angle, bones
  // kept; nothing else moves.
  const auto bent = with_joint_swing(doc, profile, map, degrees, 3, 1);
  const auto c = check_swung_points(
      doc, bent, profile, map, degrees,
      {profile.parents[std::size_t(profile.left_shoulder)], profile.left_shoulder + 1,
       profile.parents[std::size_t(profile.right_shoulder)], profile.right_shoulder + 1,
       profile.left_hip + 1, profile.left_hip + 2, profile.right_hip + 1, profile.right_hip + 2});
  CHECK(length(c[std::size_t(profile.left_hip) + 3] - a[std::size_t(profile.left_hip) + 3]) >
        0.005);  // the toe
  CHECK(with_joint_swing(doc, profile, map, degrees, 3, 1).motion == bent.motion);
  CHECK(with_joint_swing(doc, profile, map, 0, 3, 1).motion == doc.motion);
  CHECK_THROWS_WITH(with_joint_swing(doc, profile, map, 95, 3, 1), Catch::Contains("[0, 90]"));

  // The torso: the spine, chest and neck points' joints (1, 2, 3 of the shared order) turn,
  // the head (no child) and the hips do not; the hands move with the chest.
  const auto leaned = with_torso_swing(doc, profile, map, degrees, 3, 1);
  const auto t = check_swung_points(doc, leaned, profile, map, degrees, {1, 2, 3});
  CHECK(length(t[std::size_t(profile.left_shoulder) + 2] -
               a[std::size_t(profile.left_shoulder) + 2]) > 0.02);  // the hand
  CHECK(length(t[0] - a[0]) < 1e-9);
  CHECK(with_torso_swing(doc, profile, map, degrees, 3, 2).motion != leaned.motion);
  CHECK(with_torso_swing(doc, profile, map, 0, 3, 1).motion == doc.motion);
  CHECK_THROWS_WITH(with_torso_swing(doc, profile, map, -1, 3, 1), Catch::Contains("[0, 90]"));
}
