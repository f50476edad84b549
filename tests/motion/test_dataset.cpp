#include <catch2/catch.hpp>

#include "strider/motion/dataset.h"
#include "strider/motion/edit.h"
#include "support/test_data.h"

using namespace strider;
using namespace strider::motion;

namespace {
Features walk_features(const char* name) {
  const auto p = load_profile(std::string(STRIDER_SOURCE_DIR) + "/configs/skeletons/bandai.json");
  const auto doc = resample(read_bvh_file(test::golden(name).string()), 60);
  return compute_features(doc, p, map_profile(p, doc, name));
}
}  // namespace

TEST_CASE("windows of 240 every 120 cover the take, padding repeats the edge without motion",
          "[dataset][data]") {
  const auto f =
      walk_features("dataset-2_walk_elderly_001.bvh");  // 414 frames at 30 -> 827 at 60 -> 826 rows
  REQUIRE(f.frames == 826);
  const auto w = make_windows(f, 3);
  REQUIRE(w.size() == 6);  // starts 0, 120, ..., 600; 600 + 240 >= 826
  CHECK(w.back().start == 600);
  CHECK(w[0].source == 3);
  double real = 0;
  for (float m : w.back().mask) real += m;
  CHECK(real == 226);
  const auto layout = FeatureLayout::of_channels(f.channels);
  const int pose = layout.position(0) + 2;  // a joint's z, which padding repeats
  const auto& last = w.back();
  for (int t = 226; t < 240; ++t) {
    for (int c : {layout.root_vx(), layout.root_vz(), layout.turning()})
      CHECK(last.values[std::size_t(c) * 240 + t] == 0.f);  // no root motion in padding
    CHECK(last.values[std::size_t(pose) * 240 + t] == float(f.row(825)[pose]));
  }
  for (int c = 0; c < layout.channels; ++c)
    CHECK(w[1].values[std::size_t(c) * 240 + 7] == float(f.row(127)[c]));
  const auto short_take = walk_features("dataset-2_run_normal_001.bvh");  // 134 rows
  const auto one = make_windows(short_take, 0);
  REQUIRE(one.size() == 1);
  double ones = 0;
  for (float m : one[0].mask) ones += m;
  CHECK(ones == short_take.frames);
}

TEST_CASE("normalisation: shared position std, own root stds, contacts 0.5/0.5, round trip",
          "[dataset][data]") {
  auto windows = make_windows(walk_features("dataset-2_walk_normal_013.bvh"), 0);
  const auto more = make_windows(walk_features("dataset-2_walk-turn-left_normal_001.bvh"), 1);
  windows.insert(windows.end(), more.begin(), more.end());
  const auto n = compute_normalisation(windows);
  const auto layout = FeatureLayout::of_channels(windows[0].channels);
  for (int c = layout.positions + 1; c < layout.root; ++c) CHECK(n.std[std::size_t(c)] == n.std[0]);
  CHECK(n.std[0] > 0.03);
  CHECK(n.std[0] < 0.5);  // metres
  CHECK(n.std[std::size_t(layout.root_vx())] != n.std[std::size_t(layout.root_vz())]);
  for (int c = layout.contacts; c < layout.channels; ++c) {
    CHECK(n.mean[std::size_t(c)] == 0.5);
    CHECK(n.std[std::size_t(c)] == 0.5);
  }
  auto w = windows[0];
  normalise(w, n);
  denormalise(w, n);
  for (std::size_t i = 0; i < w.values.size(); ++i)
    REQUIRE(w.values[i] == Approx(windows[0].values[i]).margin(1e-5));
}

namespace {
double direction_change_deg(vec3 a0, vec3 b0, vec3 a1, vec3 b1) {
  const vec3 u = b0 - a0, v = b1 - a1;
  const double c = dot(u, v) / (length(u) * length(v));
  return rad_to_deg(std::acos(std::clamp(c, -1.0, 1.0)));
}
vec3 point_at(const Window& w, int j, int t) {
  const int x = FeatureLayout(21).position(j);
  auto v = [&](int c) { return double(w.values[std::size_t(c) * std::size_t(w.frames) + t]); };
  return {v(x), v(x + 1), v(x + 2)};
}
}  // namespace

TEST_CASE("corrupt_window: the take's corruption as the features see it", "[dataset][data]") {
  const auto f = walk_features("dataset-2_walk_normal_013.bvh");
  const Window clean = make_windows(f, 0).front();  // 240 real frames
  const std::vector<int> parents(kSharedParents.begin(), kSharedParents.end());
  const FeatureLayout layout(21);
  auto corrupted = [&](Corruption c) {
    Window w = clean;
    corrupt_window(w, parents, c);
    return w;
  };

  SECTION("nothing to do leaves the window as it is") {
    CHECK(corrupted({0, 0, 30, 7, false}).values == clean.values);
  }
  SECTION("rotations about the points: bone lengths kept, the first joint's children fixed") {
    const Window w = corrupted({3, 0.02, 30, 7, false});
    double moved = 0;
    for (int t = 0; t < 240; ++t) {
      for (int j = 1; j < 21; ++j) {
        const int p = parents[std::size_t(j)];
        const double before = length(point_at(clean, j, t) - point_at(clean, p, t)),
                     after = length(point_at(w, j, t) - point_at(w, p, t));
        CHECK(after == Approx(before).margin(2e-6));
        if (p == 0) CHECK(length(point_at(w, j, t) - point_at(clean, j, t)) < 1e-6);
        moved += length(point_at(w, j, t) - point_at(clean, j, t));
      }
      CHECK(length(point_at(w, 0, t) - point_at(clean, 0, t)) == 0);
    }
    CHECK(moved > 0.001 * 240);
    // Reference point, trajectory and contacts untouched.
    for (int c = 0; c < 3; ++c)
      for (int t = 0; t < 240; ++t)
        CHECK(w.values[std::size_t(c) * 240 + t] == clean.values[std::size_t(c) * 240 + t]);
    for (int c = layout.trajectory(); c < layout.channels; ++c)
      for (int t = 0; t < 240; ++t)
        CHECK(w.values[std::size_t(c) * 240 + t] == clean.values[std::size_t(c) * 240 + t]);
  }
  SECTION("noise of 3 degrees turns a bone of one joint by the Rayleigh mean 3.76 degrees") {
    // The spine point turns the chest about itself alone: Euler angles of sigma 3 degrees each
    // turn a direction by sigma sqrt(pi / 2) = 3.76 degrees on average (two axes across it).
    const Window w = corrupted({3, 0, 30, 11, false});
    double sum = 0;
    for (int t = 0; t < 240; ++t)
      sum += direction_change_deg(point_at(clean, 1, t), point_at(clean, 2, t), point_at(w, 1, t),
                                  point_at(w, 2, t));
    CHECK(sum / 240 == Approx(3.76).margin(0.4));
  }
  SECTION("spikes: round(share x real frames) frames, each one joint turned by about 30 degrees") {
    const Window w = corrupted({0, 0.02, 30, 5, false});  // 240 x 0.02 = 4.8: 5 frames
    int frames = 0;
    for (int t = 0; t < 240; ++t) {
      double largest = 0;
      for (int j = 1; j < 21; ++j)
        largest = std::max(
            largest,
            direction_change_deg(point_at(clean, parents[std::size_t(j)], t), point_at(clean, j, t),
                                 point_at(w, parents[std::size_t(j)], t), point_at(w, j, t)));
      if (largest > 1e-3) {
        ++frames;
        CHECK(largest > 20);
        CHECK(largest < 80);
      }
    }
    CHECK(frames == 5);
  }
  SECTION("seeded: one seed, one window; another seed, another") {
    CHECK(corrupted({3, 0.02, 30, 9, false}).values == corrupted({3, 0.02, 30, 9, false}).values);
    CHECK(corrupted({3, 0.02, 30, 9, false}).values != corrupted({3, 0.02, 30, 10, false}).values);
  }
  SECTION("padding is left alone") {
    Window w = clean;
    std::fill(w.mask.begin() + 200, w.mask.end(), 0.f);
    corrupt_window(w, parents, {3, 0.02, 30, 3, false});
    for (int c = 0; c < layout.channels; ++c)
      for (int t = 200; t < 240; ++t)
        CHECK(w.values[std::size_t(c) * 240 + t] == clean.values[std::size_t(c) * 240 + t]);
  }
  SECTION("errors") {
    Window w = clean;
    CHECK_THROWS_AS(corrupt_window(w, {-1, 0, 1}, {}), std::invalid_argument);  // 3 joints
    auto bad = parents;
    bad[5] = 7;  // a parent after its child
    CHECK_THROWS_AS(corrupt_window(w, bad, {}), std::invalid_argument);
    CHECK_THROWS_AS(corrupt_window(w, parents, {-1, 0.02, 30, 1, false}), std::invalid_argument);
    CHECK_THROWS_AS(corrupt_window(w, parents, {3, 1.5, 30, 1, false}), std::invalid_argument);
    CHECK(w.values == clean.values);
  }
}
