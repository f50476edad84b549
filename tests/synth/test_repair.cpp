#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "../motion/test_data.h"
#include "default_model.h"
#include "strider/motion/edit.h"
#include "strider/motion/kinematics.h"
#include "strider/motion/metrics.h"
#include "strider/synth/repair.h"

using namespace strider;
using namespace strider::motion;

namespace {

const std::string& kConfigs = test::kConfigsDir;
using test::default_model;
using test::default_workspace;
SkeletonProfile bandai() { return test::bandai_profile(); }

}  // namespace

TEST_CASE("repair of a corrupted golden take: closer to the clean take, feet planted, bones held",
          "[repair][data]") {
  auto& ws = default_workspace();
  const auto clean = read_bvh_file(test::golden("dataset-2_walk_normal_013.bvh").string());
  const auto noisy =
      corrupt(clean, {});  // 3 degrees of noise, 30-degree spikes in 2 % of frames, seed 1
  const auto r = synth::repair(ws, noisy, bandai(), "noisy", synth::RepairOptions{});
  REQUIRE(r.motion.frame_count == clean.frame_count);
  REQUIRE(r.motion.channel_count == clean.channel_count);
  CHECK(r.motion.frame_time == clean.frame_time);
  const auto before = compare_motion(noisy, bandai(), clean, bandai());
  const auto after = compare_motion(r.motion, bandai(), clean, bandai());
  INFO(after.dump(1));
  CHECK(after["mpjpe_cm"].get<double>() <= 0.5 * before["mpjpe_cm"].get<double>());
  CHECK(after["take"]["foot_skate_cm_s"].get<double>() <=
        after["reference"]["foot_skate_cm_s"].get<double>() + 2);
  CHECK(after["root_path_error_m"].get<double>() < 0.15);
  const auto costs = synth::to_json(r.report)["costs"];
  CHECK(costs["repaired"]["bone_length_error_cm"].get<double>() * 5 <=
        costs["projected"]["bone_length_error_cm"].get<double>());
  CHECK(costs["repaired"]["total"].get<double>() < 0.1 * costs["projected"]["total"].get<double>());
  CHECK(synth::to_json(r.report)["iterations"].get<int>() > 10);
  CHECK(synth::to_json(r.report)["ik"]["mean_error_mm"].get<double>() < 5);
  for (const char* stage : {"features", "encode", "optimise", "decode", "ik"})
    CHECK(synth::to_json(r.report)["ms"][stage].get<double>() >= 0);
}

TEST_CASE("zero iterations is the plain projection; a clean take stays close to itself",
          "[repair][data]") {
  auto& ws = default_workspace();
  const auto clean = read_bvh_file(test::golden("dataset-2_walk_elderly_001.bvh").string());
  synth::RepairOptions projection;
  projection.method = synth::RepairMethod::projection;
  projection.optimise.iterations = 0;
  projection.smoothing = 0;
  const auto p = synth::repair(ws, clean, bandai(), "clean", projection);
  CHECK(synth::to_json(p.report)["iterations"] == 0);
  CHECK(synth::to_json(p.report)["costs"]["projected"]["total"] ==
        synth::to_json(p.report)["costs"]["repaired"]["total"]);
  CHECK(compare_motion(p.motion, bandai(), clean, bandai())["mpjpe_cm"].get<double>() < 3);
}

TEST_CASE("a long take cut into overlapping segments repairs like one piece, without seams",
          "[repair][data]") {
  auto& ws = default_workspace();
  const auto take =
      read_bvh_file(test::golden("dataset-2_walk_elderly_001.bvh").string());  // 826 rows at 60 fps
  synth::RepairOptions whole, pieces;
  pieces.segment_frames = 480;  // three segments overlapping by 240 rows
  const auto a = synth::repair(ws, take, bandai(), "whole", whole);
  const auto b = synth::repair(ws, take, bandai(), "pieces", pieces);
  REQUIRE(synth::to_json(a.report)["segments"] == 1);
  REQUIRE(synth::to_json(b.report)["segments"] == 3);
  CHECK(compare_motion(b.motion, bandai(), a.motion, bandai())["mpjpe_cm"].get<double>() < 1.0);
  // No seam: no joint jumps between frames by much more than anywhere in the one-piece result.
  auto largest_step = [](const BvhDocument& d) {
    const auto fk = forward_kinematics(d);
    double worst = 0;
    for (int f = 0; f + 1 < d.frame_count; ++f)
      for (int n = 0; n < fk.nodes; ++n)
        worst = std::max(worst, length(fk.positions_at(f + 1)[n] - fk.positions_at(f)[n]));
    return worst;
  };
  CHECK(largest_step(b.motion) < 1.25 * largest_step(a.motion));
}

TEST_CASE("repair options: the committed config loads; bad values name the file", "[repair]") {
  const auto& schema = synth::repair_settings();
  const auto o = schema.load(kConfigs + "/repair.json");
  CHECK(o.optimise.iterations == 100);
  CHECK(o.optimise.weights.foot == 4);
  const auto dir = std::filesystem::temp_directory_path() / "strider-repair-test";
  std::filesystem::create_directories(dir);
  const auto bad = (dir / "bad.json").string();
  std::ofstream(bad) << R"({"iterations": -1})";
  CHECK_THROWS_WITH(schema.load(bad),
                    bad + ": iterations must be an integer in [0, 100000], got -1");
  std::ofstream(bad) << R"({"iterations": 10.7})";
  CHECK_THROWS_WITH(schema.load(bad),
                    bad + ": iterations must be an integer in [0, 100000], got 10.7");
  std::ofstream(bad) << R"({"smoothing": -1})";
  CHECK_THROWS_WITH(schema.load(bad), Catch::StartsWith(bad + ": smoothing must be a number in"));
  std::ofstream(bad) << R"({"weights": {"feet": 1}})";
  CHECK_THROWS_WITH(schema.load(bad), Catch::Contains("unknown key 'weights.feet'"));
  std::ofstream(bad) << R"({"weights": 3})";
  CHECK_THROWS_WITH(schema.load(bad), bad + ": weights must be a JSON object, got 3");
  std::ofstream(bad) << R"({"learning_rate": true})";
  CHECK_THROWS_WITH(schema.load(bad), Catch::Contains("learning_rate must be a number"));
  // What the loader reads back is what the writer wrote.
  CHECK(schema.to_json(schema.load(kConfigs + "/repair.json")) == schema.to_json(o));
}

namespace {

// Takes the default model never trained on, one line per family: the file under the data
// directory and the seed of its corruption. The profile is found as motion-repair finds it.
struct UnseenTake {
  const char* path;
  std::uint64_t seed;
  // Whether the spikes' bone-direction p99 comes out below the corrupted take's. Not yet on
  // CMU's skeleton, whose hands and clavicles the manifold places 20-25 degrees off.
  bool spikes_reduced = true;
};
const UnseenTake kUnseen[] = {
    {"bandai-locomotion/dataset-2_walk-turn-left_active_022.bvh", 3},  // validation walk
    {"bandai-locomotion/dataset-2_run_elderly_002.bvh", 2},            // validation run
    {"golden/cmu_131_01.bvh", 1, false},                               // validation: CMU
    {"other-skeletons/m21/content_jumping-jack.bvh", 4},               // validation: m21
};

}  // namespace

TEST_CASE("robust repair of unseen takes: corruption halved, clean takes kept, unlike projection",
          "[repair][data]") {
  auto& ws = default_workspace();
  for (const UnseenTake& u : kUnseen) {
    const auto path = (test::data_dir() / u.path).string();
    INFO(u.path);
    const auto clean = read_bvh_file(path);
    const auto profile =
        synth::profile_for_take(ws.model, clean, u.path, "", kConfigs + "/skeletons");
    Corruption c;
    c.seed = u.seed;
    const auto noisy = corrupt(clean, c);
    synth::RepairOptions robust, projection;
    projection.method = synth::RepairMethod::projection;
    const auto repaired = synth::repair(ws, noisy, profile, "noisy", robust);
    const auto before = compare_motion(noisy, profile, clean, profile);
    const auto after = compare_motion(repaired.motion, profile, clean, profile);
    INFO(after.dump(1));
    CHECK(after["mpjpe_cm"].get<double>() <= 0.5 * before["mpjpe_cm"].get<double>());
    if (u.spikes_reduced)
      CHECK(after["bone_direction_p99_deg"].get<double>() <
            before["bone_direction_p99_deg"].get<double>());
    CHECK(after["take"]["foot_skate_weighted_cm_s"].get<double>() <=
          after["reference"]["foot_skate_weighted_cm_s"].get<double>() + 2);
    CHECK(synth::to_json(repaired.report)["robust"]["outlier_share"].get<double>() > 0);
    // A clean take comes out within 1 cm of itself; the projection alone does not keep it.
    const auto kept = synth::repair(ws, clean, profile, "clean", robust);
    const auto projected = synth::repair(ws, clean, profile, "clean", projection);
    const double kept_cm = compare_motion(kept.motion, profile, clean, profile)["mpjpe_cm"];
    const double projected_cm =
        compare_motion(projected.motion, profile, clean, profile)["mpjpe_cm"];
    CHECK(kept_cm <= 1.0);
    CHECK(projected_cm > 2 * kept_cm);
    CHECK_FALSE(synth::to_json(projected.report).contains("robust"));
  }
}

TEST_CASE("keep_input by hand: a constant residual is kept, a spike is dropped", "[repair]") {
  using motion::vec3;
  const int N = 61, J = 1;
  synth::RepairOptions o;  // keep_sigma 0.1 s: 6 frames at 60 fps
  std::vector<vec3> manifold(N, vec3{0, 1, 0}), input(N);
  for (int t = 0; t < N; ++t) input[std::size_t(t)] = manifold[std::size_t(t)] + vec3{0.02, 0, 0};
  auto kept = synth::keep_input(input, manifold, J, 60, 1, o);
  for (int t = 0; t < N; ++t)
    CHECK(length(kept.positions[std::size_t(t)] - input[std::size_t(t)]) < 1e-12);
  CHECK(kept.outlier_share == 0);
  CHECK(kept.kept_residual_cm == Approx(2));
  // A 30 cm spike at frame 30: dropped there (its weight (4 * 5 mm / 30 cm)^2), and its
  // neighbours keep the constant residual but for its small weighted share.
  input[30] = input[30] + vec3{0, 0.3, 0};
  kept = synth::keep_input(input, manifold, J, 60, 1, o);
  CHECK(kept.outlier_share == Approx(1.0 / N));
  CHECK(length(kept.positions[30] - (manifold[30] + vec3{0.02, 0, 0})) < 0.002);
  CHECK(length(kept.positions[10] - input[10]) < 1e-12);  // beyond 3 sigma of the spike
  // A planted run holds a wide average of its residual: a residual ramping 0 -> 6 cm over
  // frames 0-60, planted throughout, is held at 3 cm in the middle of the run (the average of
  // a ramp over a window symmetric about it), and nearer the mean than the ramp elsewhere.
  for (int t = 0; t < N; ++t)
    input[std::size_t(t)] = manifold[std::size_t(t)] + vec3{0.001 * t, 0, 0};
  const std::vector<std::vector<bool>> planted = {std::vector<bool>(N, true)};
  kept = synth::keep_input(input, manifold, J, 60, 1, o, planted);
  CHECK(kept.positions[30].x - manifold[30].x == Approx(0.03).epsilon(1e-9));
  CHECK(kept.positions[20].x - manifold[20].x > 0.0201);
  CHECK(kept.positions[20].x - manifold[20].x < 0.03);
  CHECK_THROWS_AS(synth::keep_input(input, {}, J, 60, 1, o), std::invalid_argument);
}
