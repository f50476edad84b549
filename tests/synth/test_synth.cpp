#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "strider/motion/edit.h"
#include "strider/motion/kinematics.h"
#include "strider/motion/metrics.h"
#include "strider/synth/classify.h"
#include "strider/synth/synth.h"
#include "support/default_model.h"
#include "support/test_data.h"

using namespace strider;
using namespace strider::motion;

namespace {

const std::string& kSource = test::kSourceDir;
using test::default_model;
using test::default_workspace;
SkeletonProfile bandai() { return test::bandai_profile(); }

}  // namespace

TEST_CASE("synthesis: an elderly walk along a normal walker's turn keeps the style and the path",
          "[synth][data]") {
  auto& ws = default_workspace();
  const auto& model = ws.model;
  const auto content = read_bvh_file(test::golden("dataset-2_walk_elderly_001.bvh").string());
  const auto path_clip =
      read_bvh_file(test::golden("dataset-2_walk-turn-left_normal_001.bvh").string());
  const auto path = synth::path_from_clip(model, path_clip, bandai(), "path");
  const auto style = synth::style_of_clip(ws, content, bandai());
  for (const auto method : {synth::SynthMethod::seed, synth::SynthMethod::holden}) {
    INFO(synth::to_string(method));
    synth::SynthOptions options;
    options.method = method;
    const auto r = synth::synthesize(ws, path, style, content, bandai(), options);
    const auto scores = synth::to_json(r.report)["scores"];
    INFO(synth::to_json(r.report).dump(1));
    // Style: at most half as far from the content's style as the path clip is.
    CHECK(scores["style_distance"].get<double>() <=
          0.5 * scores["path_clip_style_distance"].get<double>());
    const auto m = compare_motion(r.motion, bandai(), path_clip, bandai());
    CHECK(m.root_path_error_m <= 0.15);
    CHECK(m.heading_error_median_deg <= 10);
    CHECK(m.take.foot_skate_cm_s <= m.reference.foot_skate_cm_s + 2);
    CHECK(synth::to_json(r.report)["ik"]["mean_error_mm"].get<double>() < 5);
    // On the content's skeleton: its joints, channels and bone lengths.
    REQUIRE(r.motion.channel_count == content.channel_count);
    for (std::size_t j = 0; j < content.joints.size(); ++j)
      CHECK(r.motion.joints[j].offset.y == content.joints[j].offset.y);
    CHECK(r.motion.frame_count == path.trajectory.frames + 1);
  }
}

TEST_CASE("synthesis: feet lift off and land with mocap's ramps, not a snap", "[synth][data]") {
  // Measured at the sources' 30 fps (DESIGN §13): the foot's largest frame-to-frame change of
  // speed, joint jerk and the height-weighted skate of the output against its two sources.
  auto& ws = default_workspace();
  const auto content = read_bvh_file(test::golden("dataset-2_walk_elderly_001.bvh").string());
  const auto path_clip = read_bvh_file(test::golden("dataset-2_walk_normal_013.bvh").string());
  const auto path = synth::path_from_clip(ws.model, path_clip, bandai(), "path");
  const auto style = synth::style_of_clip(ws, content, bandai());
  const auto a = motion_measures(content, bandai()), b = motion_measures(path_clip, bandai());
  auto measured = [&](const synth::SynthOptions& options) {
    const auto r = synth::synthesize(ws, path, style, content, bandai(), options);
    return motion_measures(at_frame_rate(r.motion, 30), bandai());
  };
  const auto m = measured({});
  const double jump = std::max(a.foot_speed_jump_max_cm_s, b.foot_speed_jump_max_cm_s);
  const double jerk = 0.5 * (a.jerk_m_s3 + b.jerk_m_s3);
  INFO(to_json(m).dump(1) << "\nsources " << to_json(a).dump(1) << to_json(b).dump(1));
  CHECK(m.foot_speed_jump_max_cm_s <= jump);
  CHECK(m.jerk_m_s3 <= 1.3 * jerk);
  CHECK(m.foot_skate_weighted_mean_of_joints_cm_s <=
        std::min(a.foot_skate_weighted_mean_of_joints_cm_s,
                 b.foot_skate_weighted_mean_of_joints_cm_s) +
            2);
  // Without the fade and the smoothing the same synthesis snaps: a larger jump, more jerk.
  synth::SynthOptions snap;
  snap.smoothing = 0;
  snap.foot_smoothing = 0;
  snap.constraints.contact_fade_frames = 0;
  const auto s = measured(snap);
  CHECK(s.foot_speed_jump_max_cm_s > 1.2 * m.foot_speed_jump_max_cm_s);
  CHECK(s.jerk_m_s3 > 1.5 * m.jerk_m_s3);
}

TEST_CASE("synthesis along a path spec in a named style follows its geometry and speed",
          "[synth][data]") {
  auto& ws = default_workspace();
  const auto& model = ws.model;
  // straight.json gives no speed: it walks at the elderly walks' typical pace.
  const double pace = synth::typical_speed(model, "elderly", "walk");
  CHECK(pace > 0.5);
  CHECK(pace < 0.9);
  const auto spec =
      motion::with_speed(motion::load_path_spec(kSource + "/samples/paths/straight.json"), pace);
  const auto planned = motion::trajectory_of(spec, model.fps);
  const auto path = synth::path_from_spec(model, spec, "straight.json");
  const auto skeleton = parse_bvh(model.skeleton, "model skeleton");
  const auto r = synth::synthesize(ws, path, synth::style_of_name(model, "elderly", "walk"),
                                   skeleton, bandai(), {});
  // The output's reference point (hips on the floor, as features see it) against the plan.
  const auto f = compute_features(r.motion, bandai(), map_profile(bandai(), r.motion, "out"));
  double distance = 0, cruise = 0, planned_cruise = 0;
  int cruising = 0;
  const double top = *std::max_element(planned.speed.begin(), planned.speed.end());
  for (int t = 0; t < f.frames; ++t) {
    vec3 d = f.reference[std::size_t(t)] - planned.reference[std::size_t(t)];
    d.y = 0;
    distance += length(d) / f.frames;
    if (planned.speed[std::size_t(t)] > 0.99 * top) {
      cruise += length(f.reference[std::size_t(t) + 1] - f.reference[std::size_t(t)]) * model.fps;
      planned_cruise += planned.speed[std::size_t(t)];
      ++cruising;
    }
  }
  REQUIRE(cruising > 60);
  CHECK(distance <= 0.2);
  CHECK(cruise / cruising == Approx(planned_cruise / cruising).epsilon(0.10));
  CHECK(synth::to_json(r.report)["scores"]["style_distance"].get<double>() < 1.0);
}

TEST_CASE(
    "synthesis errors: Holden's method needs a clip, styles are listed, a spec needs a gait model",
    "[synth][data]") {
  auto& ws = default_workspace();
  const auto& model = ws.model;
  const auto spec =
      motion::with_speed(motion::load_path_spec(kSource + "/samples/paths/circle.json"), 1.1);
  const auto path = synth::path_from_spec(model, spec, "circle.json");
  synth::SynthOptions holden;
  holden.method = synth::SynthMethod::holden;
  const auto skeleton = parse_bvh(model.skeleton, "model skeleton");
  CHECK_THROWS_WITH(synth::synthesize(ws, path, synth::style_of_name(model, "normal"), skeleton,
                                      bandai(), holden),
                    Catch::Contains("use --method seed"));
  CHECK_THROWS_WITH(synth::style_of_name(model, "pirate"),
                    Catch::Contains("no style 'pirate' in the style bank (active, angry"));
  CHECK_THROWS_WITH(synth::style_of_name(model, "elderly", "swim"),
                    Catch::Contains("style 'elderly' has no content kind 'swim' (run, walk)"));
}

TEST_CASE("a named style on a path spec without speeds reads as that style and as a walk",
          "[synth][data]") {
  auto& ws = default_workspace();
  const auto& model = ws.model;
  // The style bank has one entry per style and content kind; the kind follows the path's pace.
  REQUIRE(model.style_kinds.count("elderly"));
  CHECK(model.style_kinds.at("elderly").size() == 2);
  CHECK(synth::choose_content_kind(model, "elderly", 0.7) == "walk");
  CHECK(synth::choose_content_kind(model, "elderly", 1.6) == "run");
  CHECK(synth::choose_content_kind(model, "active", 1.6) == "walk");
  CHECK(synth::typical_speed(model, "elderly", "walk") <
        synth::typical_speed(model, "active", "walk") - 0.4);
  const std::string out = std::filesystem::temp_directory_path() / "strider_test_named_style.bvh";
  synth::SynthFiles files;
  files.style = "elderly";
  files.path = kSource + "/samples/paths/circle.json";
  files.output = out;
  const auto r = synth::synthesize_files(ws, files, {}, test::kConfigsDir + "/skeletons");
  CHECK(r.report.content_kind == "walk");
  CHECK(r.report.default_speed == synth::typical_speed(model, "elderly", "walk"));
  CHECK(r.report.scores.written_path_error_max_m < 0.2);
  CHECK(r.report.scores.written_path_error_m <= r.report.scores.written_path_error_max_m);
  // The report's style score is the classifier's reading of the written take.
  REQUIRE(r.report.scores.wanted_style_probability);
  CHECK(r.report.scores.wanted_style == "elderly");
  CHECK(r.report.scores.classified_style == "elderly");
  // The model's classifier, trained on real takes only, reads the output as elderly walking.
  const auto written = read_bvh_file(out);
  const auto verdict =
      synth::classify_features(ws, synth::path_from_clip(model, written, bandai(), out).motion);
  INFO(verdict.style.at("elderly"));
  CHECK(verdict.best_style == "elderly");
  CHECK(verdict.style.at("elderly") > 0.9);
  CHECK(verdict.best_content == "walk");
  std::filesystem::remove(out);
}

TEST_CASE("a content take that does not travel walks a speedless path spec at its style's pace",
          "[synth][data]") {
  auto& ws = default_workspace();
  const auto& model = ws.model;
  // The golden elderly walk's first frame held for 3 s: a body standing on the spot.
  auto still = read_bvh_file(test::golden("dataset-2_walk_elderly_001.bvh").string());
  still = trim(still, 0, 1);
  const auto c = static_cast<std::ptrdiff_t>(still.channel_count);
  while (still.frame_count < int(3 / still.frame_time))
    still.motion.insert(still.motion.end(), still.motion.begin(), still.motion.begin() + c),
        ++still.frame_count;
  const std::string dir = std::filesystem::temp_directory_path();
  const std::string content = dir + "/strider_test_standing.bvh",
                    out = dir + "/strider_test_standing_out.bvh";
  write_bvh_file(still, content);
  synth::SynthFiles files;
  files.content = content;
  files.path = kSource + "/samples/paths/straight.json";  // its segment names no speed
  files.output = out;
  const auto r = synth::synthesize_files(ws, files, {}, test::kConfigsDir + "/skeletons");
  const std::string style = r.report.scores.wanted_style;  // the classifier's reading of it
  REQUIRE_FALSE(style.empty());
  CHECK(r.report.default_speed > 0);
  CHECK(r.report.default_speed == synth::typical_speed(model, style, "walk"));
  CHECK(r.report.scores.written_path_error_max_m < 0.2);
  std::filesystem::remove(content);
  std::filesystem::remove(out);
}

TEST_CASE("synthesis options: the committed config loads, bad values name the file", "[synth]") {
  const auto& schema = synth::synth_settings();
  const auto o = schema.load(kSource + "/configs/synth.json");
  CHECK(o.method == synth::SynthMethod::seed);
  CHECK(o.alpha == 200);
  CHECK(o.constraints.weights.foot == 4);
  const auto dir = std::filesystem::temp_directory_path() / "strider-synth-test";
  std::filesystem::create_directories(dir);
  const auto bad = (dir / "bad.json").string();
  std::ofstream(bad) << R"({"method": "fast"})";
  CHECK_THROWS_WITH(schema.load(bad), bad + ": method must be one of seed, holden, got \"fast\"");
  std::ofstream(bad) << R"({"constraints": {"steps": 3}})";
  CHECK_THROWS_WITH(schema.load(bad), Catch::Contains("unknown key 'constraints.steps'"));
  std::ofstream(bad) << R"({"alpha": -1})";
  CHECK_THROWS_WITH(schema.load(bad), Catch::StartsWith(bad + ": alpha must be a number in [0, "));
  std::ofstream(bad) << R"({"seed": -1})";
  CHECK_THROWS_WITH(schema.load(bad), Catch::StartsWith(bad + ": seed must be an integer"));
}
