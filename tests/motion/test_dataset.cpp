#include <catch2/catch.hpp>

#include "strider/motion/dataset.h"
#include "strider/motion/edit.h"
#include "test_data.h"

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
  const int root = 66;
  const auto& last = w.back();
  for (int t = 226; t < 240; ++t) {
    CHECK(last.values[std::size_t(root) * 240 + t] == 0.f);      // no root velocity in padding
    CHECK(last.values[std::size_t(root + 2) * 240 + t] == 0.f);  // no turning
    CHECK(last.values[std::size_t(5) * 240 + t] == float(f.row(825)[5]));  // pose repeats the edge
  }
  for (int c = 0; c < 73; ++c) CHECK(w[1].values[std::size_t(c) * 240 + 7] == float(f.row(127)[c]));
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
  for (int c = 1; c < 66; ++c) CHECK(n.std[std::size_t(c)] == n.std[0]);
  CHECK(n.std[0] > 0.03);
  CHECK(n.std[0] < 0.5);  // metres
  CHECK(n.std[66] != n.std[67]);
  for (int c = 69; c < 73; ++c) {
    CHECK(n.mean[std::size_t(c)] == 0.5);
    CHECK(n.std[std::size_t(c)] == 0.5);
  }
  auto w = windows[0];
  normalise(w, n);
  denormalise(w, n);
  for (std::size_t i = 0; i < w.values.size(); ++i)
    REQUIRE(w.values[i] == Approx(windows[0].values[i]).margin(1e-5));
}
