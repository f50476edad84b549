#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "strider/common/timing.h"
#include "strider/motion/edit.h"
#include "strider/motion/kinematics.h"
#include "strider/motion/metrics.h"
#include "strider/synth/repair.h"
#include "support/default_model.h"
#include "support/test_data.h"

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
  const Stopwatch call;
  const auto r = synth::repair(ws, noisy, bandai(), "noisy", synth::RepairOptions{});
  const double call_ms = call.elapsed_ms();
  REQUIRE(r.motion.frame_count == clean.frame_count);
  REQUIRE(r.motion.channel_count == clean.channel_count);
  CHECK(r.motion.frame_time == clean.frame_time);
  const auto before = compare_motion(noisy, bandai(), clean, bandai());
  const auto after = compare_motion(r.motion, bandai(), clean, bandai());
  INFO(to_json(after).dump(1));
  CHECK(after.mpjpe_cm <= 0.5 * before.mpjpe_cm);
  // Feet: the height-weighted skate (docs/design.md §13) within the clean take's + 2 cm/s, and
  // over the clean take's contact frames a twentieth of the corrupted take's sliding (15.3
  // against 346 cm/s, the clean take's own 13.3; 29.4 before the feet were held as one piece
  // up to 0.8 m/s).
  CHECK(after.take.foot_skate_weighted_mean_of_joints_cm_s <=
        after.reference.foot_skate_weighted_mean_of_joints_cm_s + 2);
  CHECK(after.take.foot_skate_cm_s <= 0.05 * before.take.foot_skate_cm_s);
  CHECK(after.root_path_error_m < 0.15);
  const auto costs = synth::to_json(r.report)["costs"];
  // The constraint pass holds the bones under a millimetre, and well under the projection's
  // (0.061 against 0.247 cm; a model that projects with longer bone errors is pulled further).
  CHECK(costs["repaired"]["bone_length_error_cm"].get<double>() < 0.1);
  CHECK(costs["repaired"]["bone_length_error_cm"].get<double>() * 3 <=
        costs["projected"]["bone_length_error_cm"].get<double>());
  // The second pass's costs are against the contacts of the first pass's motion (at the
  // features' own speed limit), not the input's: it ends at its best step, 0.56 against the
  // projection's 1.61 here with the input smoothed over 2.5 frames, whose noise the pass meets
  // (under 0.2 of it over 4 frames: 0.29 against 1.83 with an earlier model; 0.016 with the
  // old 1.5 m/s limit, which pinned toes leaving the floor and turned them by 30-40 degrees on
  // a clean run).
  CHECK(costs["repaired"]["total"].get<double>() < 0.4 * costs["projected"]["total"].get<double>());
  CHECK(synth::to_json(r.report)["iterations"].get<int>() > 10);
  CHECK(synth::to_json(r.report)["ik"]["mean_error_mm"].get<double>() < 5);
  // The stage times are consecutive laps of one call, in the order the stages run (the robust
  // method keeps the input between decoding and IK): their sum is the reported total and at
  // most the call's own wall-clock time.
  std::vector<std::string> stages;
  for (const auto& [name, ms] : r.report.ms.stages) stages.push_back(name);
  CHECK(stages ==
        std::vector<std::string>{"features", "encode", "optimise", "decode", "keep", "ik"});
  const auto ms = synth::to_json(r.report)["ms"];
  double sum = 0;
  for (const auto& name : stages) sum += ms.at(name).get<double>();
  CHECK(ms.at("total").get<double>() == Approx(sum));
  CHECK(sum <= call_ms);
}

TEST_CASE("zero iterations is the plain projection, a clean take stays close to itself",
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
  CHECK(compare_motion(p.motion, bandai(), clean, bandai()).mpjpe_cm < 3);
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
  CHECK(compare_motion(b.motion, bandai(), a.motion, bandai()).mpjpe_cm < 1.0);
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

TEST_CASE("repair options: the committed config loads, bad values name the file", "[repair]") {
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
  bool spike_goal;  // the bone-direction p99 is within the 10 degrees of the goal
};
const UnseenTake kUnseen[] = {
    {"bandai-locomotion/dataset-2_walk-turn-left_active_022.bvh", 3, false},  // validation walk
    {"bandai-locomotion/dataset-2_run_elderly_002.bvh", 2, false},            // validation run
    {"golden/cmu_131_01.bvh", 1, true},                                       // validation: CMU
    {"other-skeletons/m21/content_jumping-jack.bvh", 4, true},                // validation: m21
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
    INFO(to_json(after).dump(1));
    CHECK(after.mpjpe_cm <= 0.5 * before.mpjpe_cm);
    // The spikes' bone-direction tail shrinks to half or less (17-20 degrees corrupted), and to
    // the goal of 10 degrees on the CMU and m21 takes (8.4 and 6.3; the Bandai walk is at 10.1).
    CHECK(after.bone_direction_p99_deg < 0.55 * before.bone_direction_p99_deg);
    if (u.spike_goal) CHECK(after.bone_direction_p99_deg <= 10);
    CHECK(after.take.foot_skate_weighted_mean_of_joints_cm_s <=
          after.reference.foot_skate_weighted_mean_of_joints_cm_s + 2);
    CHECK(synth::to_json(repaired.report)["robust"]["outlier_share"].get<double>() > 0);
    // A clean take comes out within 1 cm of itself; the projection alone does not keep it.
    const auto kept = synth::repair(ws, clean, profile, "clean", robust);
    const auto projected = synth::repair(ws, clean, profile, "clean", projection);
    const double kept_cm = compare_motion(kept.motion, profile, clean, profile).mpjpe_cm;
    const double projected_cm = compare_motion(projected.motion, profile, clean, profile).mpjpe_cm;
    CHECK(kept_cm <= 1.0);
    CHECK(projected_cm > 2 * kept_cm);
    // Its last frame is its own, not a copy of the one before (which the features drop the
    // last pose for): the mean joint distance at the last frame, 2.9 cm on the Bandai takes
    // when it was the last but one, is under 1.5 cm (0.6) and within 4x the take's mean.
    {
      const auto map = map_profile(profile, clean, "clean");
      const auto a = profile_positions(kept.motion, profile, map, 1);
      const auto b = profile_positions(clean, profile, map, 1);
      const std::size_t J = profile.joints.size(), last = a.size() - J;
      double at_last = 0;
      for (std::size_t j = 0; j < J; ++j)
        at_last += 100 * length(a[last + j] - b[last + j]) / double(J);
      INFO("last frame " << at_last << " cm, take " << kept_cm << " cm");
      CHECK(at_last <= std::max(1.5, 4 * kept_cm));
    }
    CHECK_FALSE(synth::to_json(projected.report).contains("robust"));
  }
}

TEST_CASE(
    "the constraint pass with keep_best ends at its step of least cost, never above its "
    "start",
    "[repair][data]") {
  auto& ws = default_workspace();
  const auto take =
      at_frame_rate(read_bvh_file(test::golden("dataset-2_walk_normal_013.bvh").string()), 60);
  const auto profile = bandai();
  const auto features =
      compute_features(take, profile, map_profile(profile, take, "walk"), FeatureOptions{});
  const auto set = synth::cut_segments(features, ws.model);
  const auto targets = synth::targets_of(set.windows);
  const auto lengths = motion::profile_bone_lengths(take, profile);
  // A step size large enough that Adam's first steps overshoot: five steps end above the start
  // (64 times it with the committed model; 0.5 crossed the 1000-fold divergence guard).
  synth::OptimiseOptions options;
  options.learning_rate = 0.2;
  options.iterations = 5;
  options.tolerance = 0;
  auto last = ws.autoencoder.encode(set.x);
  const auto plain = synth::optimise_constraints(ws, profile, last, targets, lengths, options);
  INFO("start " << plain.before.total() << ", last step " << plain.after.total());
  CHECK(plain.after.total() > plain.before.total());
  options.keep_best = true;
  auto best = ws.autoencoder.encode(set.x);
  const auto kept = synth::optimise_constraints(ws, profile, best, targets, lengths, options);
  INFO("kept " << kept.after.total());
  CHECK(kept.after.total() <= kept.before.total());
  CHECK(kept.before.total() == Approx(plain.before.total()));
  // h holds the step reported: its costs, recomputed, are the ones returned.
  const auto again = synth::costs_of(ws, profile, best, targets, lengths, options.weights);
  CHECK(again.total() == Approx(kept.after.total()).epsilon(1e-4));
}
