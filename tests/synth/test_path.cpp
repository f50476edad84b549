#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "strider/motion/edit.h"
#include "strider/motion/features.h"
#include "strider/motion/path.h"
#include "support/test_data.h"

using namespace strider;
using namespace strider::motion;
using motion::PathTrajectory;

namespace {

motion::PathSpec spec_of(const char* text) {
  return motion::parse_path_spec(nlohmann::json::parse(text), "p.json");
}
motion::PathTrajectory trajectory(const char* text) { return motion::trajectory_of(spec_of(text)); }

// The root path from the feature channels alone, integrated as world_positions does it:
// frames + 1 points from reference[0] and yaw[0].
std::vector<vec3> integrate(const motion::PathTrajectory& p) {
  std::vector<vec3> out{p.reference[0]};
  double yaw = p.yaw[0];
  vec3 r = p.reference[0];
  for (int t = 0; t < p.frames; ++t) {
    yaw += p.turning[std::size_t(t)];
    r = r + turn(-yaw, {p.vx[std::size_t(t)], 0, p.vz[std::size_t(t)]});
    out.push_back(r);
  }
  return out;
}

double sum(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s;
}

// The longest stretch of frames with zero speed and zero turning: {first, count}.
std::pair<int, int> longest_stand(const motion::PathTrajectory& p) {
  int best = 0, best_first = -1, run = 0;
  for (int t = 0; t < p.frames; ++t) {
    if (p.speed[std::size_t(t)] < 1e-9 && std::fabs(p.turning[std::size_t(t)]) < 1e-12) {
      if (++run > best) {
        best = run;
        best_first = t - run + 1;
      }
    } else {
      run = 0;
    }
  }
  return {best_first, best};
}

}  // namespace

TEST_CASE("a segment without a speed walks at the speed filled in by with_speed", "[path]") {
  const auto spec = spec_of(R"({"segments": [{"line": 3}, {"stop": 1}, {"arc": 90, "radius": 2,
                                 "speed": 0.5}]})");
  CHECK(motion::needs_speed(spec));
  CHECK(spec.segments[0].speed == 0);
  CHECK_THROWS_WITH(motion::trajectory_of(spec, 60),
                    "path: segment 1 gives no speed (with_speed fills it)");
  const auto filled = motion::with_speed(spec, 0.7);
  CHECK_FALSE(motion::needs_speed(filled));
  CHECK(filled.segments[0].speed == 0.7);
  CHECK(filled.segments[1].speed == 0);    // a stop has none
  CHECK(filled.segments[2].speed == 0.5);  // a given speed stays
  CHECK_THROWS_AS(motion::with_speed(spec, 0), std::invalid_argument);
  // 3 m at 0.7 m/s with 1 m/s^2: cruising at 0.7 m/s, so the moving mean is a little below it.
  const auto t = motion::trajectory_of(filled, 60);
  const double cruise = motion::moving_speed(t.speed, 0.15);
  CHECK(cruise < 0.7);
  CHECK(cruise > 0.5);
  CHECK(motion::moving_speed({0.1, 0.2, 0.4, 0.0}, 0.15) == Approx(0.3));
  CHECK(motion::moving_speed({0.1}, 0.15) == 0);
}

TEST_CASE("bad path specs fail with one line naming the file and the segment", "[path]") {
  using Catch::Matchers::Contains;
  using Catch::Matchers::Equals;
  using Catch::Matchers::StartsWith;
  CHECK_THROWS_WITH(spec_of(R"({"acceleration": 1})"), Equals("p.json: no segments"));
  CHECK_THROWS_WITH(spec_of(R"({"segments": []})"), Equals("p.json: empty segments"));
  CHECK_THROWS_WITH(spec_of(R"({"segments": {"line": 1, "speed": 1}})"),
                    Equals("p.json: segments must be an array"));
  CHECK_THROWS_WITH(spec_of(R"({"segments": [{"line": 1, "speed": 1}], "segmnts": []})"),
                    StartsWith("p.json: unknown key 'segmnts'"));
  CHECK_THROWS_WITH(
      spec_of(R"({"segments": [{"line": 1, "speed": 1}, {"spiral": 3, "speed": 1}]})"),
      StartsWith("p.json: segment 2: unknown key 'spiral'"));
  CHECK_THROWS_WITH(spec_of(R"({"segments": [{"speed": 1}]})"),
                    StartsWith("p.json: segment 1: no kind"));
  CHECK_THROWS_WITH(spec_of(R"({"segments": [{"line": 1, "arc": 90, "radius": 1, "speed": 1}]})"),
                    Equals("p.json: segment 1: two kinds: arc and line"));
  CHECK_THROWS_WITH(
      spec_of(R"({"segments": [{"line": 3, "speed": 1.2}, {"line": 2, "speed": -1}]})"),
      Equals("p.json: segment 2: negative speed -1"));
  CHECK_THROWS_WITH(spec_of(R"({"segments": [{"line": 3, "speed": 0}]})"),
                    Equals("p.json: segment 1: speed must be > 0, not 0"));

  CHECK_THROWS_WITH(spec_of(R"({"segments": [{"arc": 90, "radius": 0, "speed": 1}]})"),
                    Equals("p.json: segment 1: arc radius must be > 0, not 0"));
  CHECK_THROWS_WITH(spec_of(R"({"segments": [{"arc": 90, "radius": -2, "speed": 1}]})"),
                    Equals("p.json: segment 1: arc radius must be > 0, not -2"));
  CHECK_THROWS_WITH(spec_of(R"({"segments": [{"arc": 90, "speed": 1}]})"),
                    Equals("p.json: segment 1: arc needs a radius (m)"));
  CHECK_THROWS_WITH(spec_of(R"({"segments": [{"arc": 0, "radius": 2, "speed": 1}]})"),
                    Equals("p.json: segment 1: arc angle must not be 0"));
  CHECK_THROWS_WITH(spec_of(R"({"segments": [{"line": 0, "speed": 1}]})"),
                    Equals("p.json: segment 1: line length must be > 0, not 0"));
  CHECK_THROWS_WITH(spec_of(R"({"segments": [{"line": -4, "speed": 1}]})"),
                    Equals("p.json: segment 1: line length must be > 0, not -4"));
  CHECK_THROWS_WITH(spec_of(R"({"segments": [{"line": 1, "speed": 1}, {"stop": -0.5}]})"),
                    Equals("p.json: segment 2: negative stop -0.5"));
  CHECK_THROWS_WITH(spec_of(R"({"segments": [{"stop": 1, "speed": 1}]})"),
                    Equals("p.json: segment 1: a stop takes no speed or radius"));
  CHECK_THROWS_WITH(spec_of(R"({"segments": [{"line": "3", "speed": 1}]})"),
                    Equals("p.json: segment 1: line must be a number, not \"3\""));
  CHECK_THROWS_WITH(spec_of(R"({"segments": [{"line": 3, "speed": true}]})"),
                    Equals("p.json: segment 1: speed must be a number, not true"));
  CHECK_THROWS_WITH(spec_of(R"({"segments": [3]})"),
                    Equals("p.json: segment 1: must be an object, not 3"));
  CHECK_THROWS_WITH(spec_of(R"({"segments": [{"line": 3, "speed": 1}], "acceleration": 0})"),
                    Equals("p.json: acceleration must be > 0, not 0"));
  CHECK_THROWS_WITH(spec_of(R"({"segments": [{"line": 3, "speed": 1}], "start": {"y": 1}})"),
                    StartsWith("p.json: start: unknown key 'y'"));
  CHECK_THROWS_WITH(motion::load_path_spec("/nonexistent/q.json"),
                    StartsWith("/nonexistent/q.json: "));
  // Paths too long to sample fail before sampling.
  CHECK_THROWS_WITH(
      motion::trajectory_of(spec_of(R"({"segments": [{"line": 1e5, "speed": 10}, {"stop": 1}]})")),
      Equals("path: lasts at least 10001 s, more than the 3600 s limit"));
  CHECK_THROWS_WITH(motion::trajectory_of(spec_of(
                        R"({"segments": [{"line": 1e5, "speed": 50}], "acceleration": 1e-3})")),
                    StartsWith("path: lasts 20000 s, more than the 3600 s limit"));
  // Within the duration cap, the frames a path may produce are bounded too.
  CHECK_THROWS_WITH(
      motion::trajectory_of(spec_of(R"({"segments": [{"line": 4600, "speed": 1.3}]})")),
      Contains("more than the 18000 frames a path may produce"));
  // Absurd lengths, radii, speeds and start coordinates are rejected when read.
  CHECK_THROWS_WITH(
      spec_of(R"({"segments": [{"line": 1e13, "speed": 1}]})"),
      Equals("p.json: segment 1: line length 1e+13 m is more than the 100000 m limit"));
  CHECK_THROWS_WITH(spec_of(R"({"segments": [{"line": 1, "speed": 1e9}]})"),
                    Equals("p.json: segment 1: speed 1e+09 m/s is more than the 50 m/s limit"));
  CHECK_THROWS_WITH(spec_of(R"({"segments": [{"line": 1, "speed": 1}], "start": {"x": 1e300}})"),
                    Equals("p.json: start: x and z must be within +-100000 m"));
  CHECK_THROWS_WITH(motion::trajectory_of(spec_of(R"({"segments": [{"stop": 1}]})"), 0),
                    StartsWith("path: fps must be > 0"));
  // A good one reads back what it says.
  const auto ok = spec_of(
      R"({"segments": [{"line": 3.0, "speed": 1.2}, {"arc": -45, "radius": 2.0, "speed": 1.0},
                              {"stop": 1.5}], "acceleration": 0.5, "start": {"x": 1, "z": -2, "heading": 30}})");
  REQUIRE(ok.segments.size() == 3);
  CHECK(ok.segments[1].kind == motion::PathSegment::Kind::arc);
  CHECK(ok.segments[1].angle == -45);
  CHECK(ok.segments[1].path_length() == Approx(kPi / 4 * 2));
  CHECK(ok.segments[2].seconds == 1.5);
  CHECK(ok.acceleration == 0.5);
  CHECK(ok.start_position.x == 1);
  CHECK(ok.start_position.z == -2);
  CHECK(ok.start_heading == 30);
}

TEST_CASE("a straight line: 6 m ahead, cruising at its speed, from and to standing", "[path]") {
  const auto p = trajectory(R"({"segments": [{"line": 6, "speed": 1.2}]})");
  // 1.2 s up at 1 m/s^2, 0.72 m each ramp, 4.56 m at 1.2 m/s.
  CHECK(p.duration == Approx(2 * 1.2 + 4.56 / 1.2).margin(0.01));
  REQUIRE(p.frames == int(std::ceil(p.duration * 60 - 1e-9)));
  REQUIRE(p.vx.size() == std::size_t(p.frames));
  REQUIRE(p.reference.size() == std::size_t(p.frames) + 1);
  const auto path = integrate(p);
  CHECK(path.back().x == Approx(0).margin(0.01));
  CHECK(path.back().z == Approx(6).margin(0.01));
  CHECK(length(p.reference.back() - vec3{0, 0, 6}) < 1e-6);
  CHECK(p.speed.front() < 0.05);
  CHECK(p.speed.back() < 0.05);
  int cruising = 0;
  double top = 0;
  for (int t = 0; t < p.frames; ++t) {
    const double time = (t + 0.5) / 60;
    top = std::max(top, p.speed[std::size_t(t)]);
    CHECK(std::fabs(p.turning[std::size_t(t)]) < 1e-12);
    CHECK(std::fabs(p.vx[std::size_t(t)]) < 1e-9);
    if (t + 1 < p.frames)
      CHECK(std::fabs(p.speed[std::size_t(t) + 1] - p.speed[std::size_t(t)]) * 60 < 1.05);
    if (time > 1.3 && time < p.duration - 1.3) {
      ++cruising;
      CHECK(p.speed[std::size_t(t)] == Approx(1.2).epsilon(0.01));
      CHECK(p.vz[std::size_t(t)] * 60 == Approx(1.2).epsilon(0.01));
    }
  }
  CHECK(cruising > 200);
  CHECK(top < 1.2 * 1.001);
}

TEST_CASE("a 90-degree left arc of radius 2 ends at the exact point, facing +X", "[path]") {
  const auto p = trajectory(R"({"segments": [{"arc": 90, "radius": 2, "speed": 1}]})");
  CHECK(length(p.reference.back() - vec3{2, 0, 2}) < 1e-3);
  CHECK(length(integrate(p).back() - vec3{2, 0, 2}) < 1e-3);
  CHECK(p.yaw.back() == Approx(-kPi / 2).margin(1e-9));
  CHECK(sum(p.turning) == Approx(-kPi / 2).margin(1e-9));
  // Early on, the root moves forward (+Z) and to its left (+X).
  CHECK(p.reference[30].x > 0);
  CHECK(p.reference[30].z > 0);
  // A start heading and position move and turn it all: heading 90 faces +X, and left of +X is -Z.
  const auto q = trajectory(
      R"({"segments": [{"arc": 90, "radius": 2, "speed": 1}], "start": {"x": 1, "z": 1, "heading": 90}})");
  CHECK(length(q.reference.back() - vec3{3, 0, -1}) < 1e-3);
  CHECK(length(integrate(q).back() - vec3{3, 0, -1}) < 1e-3);
}

TEST_CASE("a full left circle returns to its start, 2 m from the centre all the way, turning -2 pi",
          "[path]") {
  const auto p = trajectory(R"({"segments": [{"arc": 360, "radius": 2, "speed": 1}]})");
  const vec3 centre{2, 0, 0};  // on the left of the start (facing +Z)
  const auto path = integrate(p);
  CHECK(length(path.back() - path.front()) < 0.01);
  double worst = 0, worst_integrated = 0;
  for (std::size_t k = 0; k < path.size(); ++k) {
    worst = std::max(worst, std::fabs(length(p.reference[k] - centre) - 2));
    worst_integrated = std::max(worst_integrated, std::fabs(length(path[k] - centre) - 2));
  }
  CHECK(worst < 0.01);
  CHECK(worst_integrated < 0.01);
  CHECK(sum(p.turning) == Approx(-2 * kPi).margin(1e-6));
  // Cruising at 1 m/s on a circle of 2 m: turning 0.5 rad/s.
  CHECK(p.turning[std::size_t(p.frames / 2)] * 60 == Approx(-0.5).epsilon(0.01));
  // A right circle mirrors it.
  const auto r = trajectory(R"({"segments": [{"arc": -360, "radius": 2, "speed": 1}]})");
  CHECK(sum(r.turning) == Approx(2 * kPi).margin(1e-6));
  CHECK(r.reference[std::size_t(r.frames / 2)].x == Approx(-4).margin(0.01));
}

TEST_CASE(
    "the turning sign matches real data: the golden walk-turn-left take turns like a left arc",
    "[path][data]") {
  const auto profile =
      load_profile(std::string(STRIDER_SOURCE_DIR) + "/configs/skeletons/bandai.json");
  const auto doc =
      resample(read_bvh_file(test::golden("dataset-2_walk-turn-left_normal_001.bvh").string()), 60);
  const auto f = compute_features(doc, profile, map_profile(profile, doc, "turn-left"), {});
  REQUIRE(f.frames > 100);
  const int turning = 3 * (int(profile.joints.size()) + 1) + 2;
  double mean = 0;
  for (int t = 0; t < f.frames; ++t) mean += f.row(t)[turning];
  mean /= f.frames;
  const auto arc = trajectory(R"({"segments": [{"arc": 90, "radius": 2, "speed": 1}]})");
  const double arc_mean = sum(arc.turning) / arc.frames;
  CAPTURE(mean, arc_mean);
  CHECK(mean < -1e-4);
  CHECK(arc_mean < -1e-4);
  CHECK((mean < 0) == (arc_mean < 0));
}

TEST_CASE("a stop holds position and heading for its seconds, with ramps down and up around it",
          "[path]") {
  const auto p = trajectory(R"({"segments": [{"arc": 90, "radius": 2, "speed": 1.2}, {"stop": 1.5},
                                              {"arc": 90, "radius": 2, "speed": 1.2}]})");
  const auto [first, count] = longest_stand(p);
  CAPTURE(first, count);
  CHECK(count >= 90 - 1);
  CHECK(count <= 90 + 1);
  // Where it stands: the end of the first quarter circle.
  CHECK(length(p.reference[std::size_t(first) + 1] - vec3{2, 0, 2}) < 1e-3);
  CHECK(p.yaw[std::size_t(first) + 1] == Approx(-kPi / 2).margin(1e-9));
  // Slowing into the stop and speeding up out of it within the acceleration.
  CHECK(p.speed[std::size_t(first) - 1] < 0.05);
  CHECK(p.speed[std::size_t(first) - 60] ==
        Approx(1.0).margin(0.05));  // 1 s before standing: 1 m/s
  CHECK(p.speed[std::size_t(first + count)] < 0.05);
  // The whole: half a circle, then back to standing.
  CHECK(length(p.reference.back() - vec3{4, 0, 0}) < 1e-3);
  CHECK(sum(p.turning) == Approx(-kPi).margin(1e-9));
  CHECK(p.speed.back() < 0.05);
}

TEST_CASE(
    "a path of stops only stands still, the longest fast line the frame limit allows ends right",
    "[path]") {
  const auto p =
      trajectory(R"({"segments": [{"stop": 2}], "start": {"x": 1, "z": 2, "heading": 45}})");
  CHECK(p.frames == 120);
  CHECK(longest_stand(p).second == 120);
  CHECK(length(p.reference.back() - vec3{1, 0, 2}) < 1e-12);
  CHECK(p.yaw.back() == Approx(-kPi / 4));
  // The highest speed the limits allow (path.h) over nearly the most frames: 14 km at 50 m/s
  // with 0.05 s ramps at 1000 m/s^2 (half speed over each: +0.05 s), 280.05 s of the 300.
  const auto q = trajectory(R"({"segments": [{"line": 14000, "speed": 50}], "acceleration": 1e3})");
  CHECK(q.duration == Approx(280 + 0.05).epsilon(1e-6));
  CHECK(std::abs(q.frames - 16803) <= 1);  // 280.05 s at 60 fps, to the ramps' rounding
  CHECK(length(q.reference.back() - vec3{0, 0, 14000}) < 1e-3);
  // The longest line (100 km) at that speed lasts 2000 s, more frames than a path may produce.
  CHECK_THROWS_WITH(
      trajectory(R"({"segments": [{"line": 1e5, "speed": 50}], "acceleration": 1e3})"),
      Catch::Contains("120003 frames at 60 fps, more than the 18000 frames a path may produce"));
}

TEST_CASE("a slower segment is entered slowed down, a faster one left at the slower speed",
          "[path]") {
  const auto p =
      trajectory(R"({"segments": [{"line": 5, "speed": 1.5}, {"line": 5, "speed": 0.8}]})");
  // Past z = 5 it moves at most 0.8 m/s (it slowed before), the frame across z = 5 barely more ...
  int past = 0;
  for (int t = 0; t < p.frames; ++t) {
    if (p.reference[std::size_t(t)].z >= 5 - 1e-9) {
      ++past;
      CHECK(p.speed[std::size_t(t)] < 0.8 * 1.001);
    } else if (p.reference[std::size_t(t) + 1].z > 5) {
      CHECK(p.speed[std::size_t(t)] < 0.8 + 1.0 / 60);
    }
  }
  CHECK(past > 5 * 60);
  // ... and it reached 1.5 m/s before.
  double top = 0;
  for (double s : p.speed) top = std::max(top, s);
  CHECK(top == Approx(1.5).epsilon(0.01));
}

TEST_CASE("the samples in samples/paths load and give walkable trajectories", "[path]") {
  const std::filesystem::path dir = std::filesystem::path(STRIDER_SOURCE_DIR) / "samples" / "paths";
  // Every sample in the folder is one of those checked here: a new one needs its own checks.
  std::vector<std::string> samples;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".json") samples.push_back(e.path().stem().string());
  std::sort(samples.begin(), samples.end());
  CHECK(samples == std::vector<std::string>{"circle", "s-curve", "stop-and-go", "straight"});
  for (const char* name : {"straight", "circle", "s-curve", "stop-and-go"}) {
    CAPTURE(name);
    // The samples walk at the style's own pace: here 1.3 m/s, a brisk normal walk.
    auto spec = motion::load_path_spec((dir / (std::string(name) + ".json")).string());
    CHECK(motion::needs_speed(spec));
    spec = motion::with_speed(spec, 1.3);
    const auto p = motion::trajectory_of(spec, 60);
    REQUIRE(p.frames > 120);
    double travelled = 0, planned = 0, top = 0;
    for (double s : p.speed) {
      travelled += s / 60;
      top = std::max(top, s);
    }
    for (const auto& s : spec.segments) planned += s.path_length();
    CHECK(travelled == Approx(planned).margin(0.01));
    CHECK(top >= 0.8);
    CHECK(top <= 1.6);
    CHECK(p.speed.front() < 0.05);
    CHECK(p.speed.back() < 0.05);
    const auto path = integrate(p);
    const std::string n = name;
    if (n == "straight") CHECK(length(path.back() - vec3{0, 0, 8}) < 0.01);
    if (n == "circle") {
      CHECK(length(path.back() - path.front()) < 0.01);
      CHECK(sum(p.turning) == Approx(-2 * kPi).margin(1e-6));
    }
    if (n == "s-curve") {
      CHECK(length(path.back() - vec3{6, 0, 9}) <
            0.01);  // 1.5 ahead, left 90 r 3, right 90 r 3, 1.5 ahead
      CHECK(sum(p.turning) == Approx(0).margin(1e-9));
    }
    if (n == "stop-and-go") {
      CHECK(longest_stand(p).second >= 2 * 60 - 1);
      CHECK(length(path.back() - vec3{0, 0, 8}) < 0.01);
    }
  }
}

TEST_CASE("path channels: the root motion, then contacts from the gait model", "[path]") {
  motion::GaitModel gait;
  gait.bins = {{1.0, 1.0, 0.6, 0.65, 0.1, 10}, {2.0, 1.5, 0.3, 0.35, 0.05, 10}};
  const auto p = trajectory(R"({"segments": [{"line": 6, "speed": 1.2}]})");
  const auto c = motion::path_channels(gait, p);
  REQUIRE(c.size() == std::size_t(p.frames) * 7);
  const auto contacts = motion::gait_contacts(gait, p.speed, 60);
  int planted = 0;
  for (std::size_t t = 0; t < std::size_t(p.frames); ++t) {
    constexpr std::size_t T = FeatureLayout::kTrajectoryChannels;
    CHECK(c[T * t] == p.vx[t]);
    CHECK(c[T * t + 1] == p.vz[t]);
    CHECK(c[T * t + 2] == p.turning[t]);
    for (std::size_t k = 0; k < 4; ++k) CHECK(c[T * t + 3 + k] == contacts[4 * t + k]);
    planted += int(c[T * t + 3]);
  }
  // Standing at the start plants both feet; walking lifts them part of the time.
  CHECK(c[3] == 1);
  CHECK(c[5] == 1);
  CHECK(planted > 0);
  CHECK(planted < p.frames);
}
