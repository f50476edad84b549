#include <catch2/catch.hpp>

#include <filesystem>

#include "strider/motion/gait.h"
#include "strider/motion/prep.h"
#include "strider/nn/checkpoint.h"
#include "support/test_data.h"

using namespace strider;
using namespace strider::motion;

namespace {

ClipSet golden_clip_set() {
  std::vector<std::string> files;
  for (const char* n : {"dataset-2_run_normal_001.bvh", "dataset-2_walk-turn-left_normal_001.bvh",
                        "dataset-2_walk_elderly_001.bvh", "dataset-2_walk_normal_013.bvh"})
    files.push_back(test::golden(n).string());
  const std::string configs = std::string(STRIDER_SOURCE_DIR) + "/configs";
  return prepare_clips(files, {"bandai", configs + "/skeletons"},
                       prep_settings().load(configs + "/prep.json"));
}

std::vector<int> all_windows(const ClipSet& c) {
  std::vector<int> idx;
  for (std::size_t i = 0; i < c.windows.size(); ++i) idx.push_back(int(i));
  return idx;
}

}  // namespace

TEST_CASE("the gait model of the golden takes: walks step slower and stand longer than runs",
          "[gait][data]") {
  const ClipSet clips = golden_clip_set();
  const auto gait = motion::fit_gait(clips, all_windows(clips), 0.25, 1);
  REQUIRE(gait.bins.size() >= 2);
  const auto walk = gait.at(1.2), run = gait.at(3.0);
  CHECK(walk.cadence > 0.7);
  CHECK(walk.cadence < 1.2);
  CHECK(walk.duty_ankle > 0.45);
  CHECK(walk.duty_ankle < 0.75);
  CHECK(run.cadence > walk.cadence);
  CHECK(run.duty_ankle < walk.duty_ankle - 0.15);
  for (std::size_t i = 1; i < gait.bins.size(); ++i)
    CHECK(gait.bins[i].speed > gait.bins[i - 1].speed);
  // Interpolation between two bins and clamping outside them.
  const auto& a = gait.bins[0];
  const auto& b = gait.bins[1];
  CHECK(gait.at(0.5 * (a.speed + b.speed)).cadence == Approx(0.5 * (a.cadence + b.cadence)));
  CHECK(gait.at(-1).cadence == a.cadence);
  CHECK(gait.at(100).cadence == gait.bins.back().cadence);
  // Per style and content kind: the elderly walk steps slower than the normal walks, the run
  // faster; the turn counts as a walk.
  REQUIRE(gait.styles.count("elderly"));
  REQUIRE(gait.styles.at("normal").count("walk"));
  REQUIRE(gait.styles.at("normal").count("run"));
  CHECK(gait.styles.at("normal").size() == 2);
  CHECK(gait.styles.at("elderly").at("walk").speed < gait.styles.at("normal").at("walk").speed);
  CHECK(gait.styles.at("normal").at("run").speed > 2 * gait.styles.at("normal").at("walk").speed);
}

TEST_CASE("content kinds are a content label up to its first dash", "[gait]") {
  CHECK(motion::content_kind("walk-turn-left") == "walk");
  CHECK(motion::content_kind("run") == "run");
  CHECK(motion::content_kind("") == "");
}

TEST_CASE("contacts from the gait model step at its cadence and duty, feet half a cycle apart",
          "[gait]") {
  motion::GaitModel gait;
  gait.bins = {{1.0, 1.0, 0.6, 0.65, 0.1, 10}, {2.0, 1.5, 0.3, 0.35, 0.05, 10}};
  const double fps = 60;
  const std::vector<double> speed(600, 1.0);  // 10 s at 1 m/s: 10 cycles
  const auto c = motion::gait_contacts(gait, speed, fps);
  REQUIRE(c.size() == 4 * speed.size());
  double ankle_l = 0, toe_l = 0, both_ankles = 0;
  int onsets = 0;
  for (std::size_t t = 0; t < speed.size(); ++t) {
    ankle_l += c[4 * t] / 600;
    toe_l += c[4 * t + 1] / 600;
    both_ankles += c[4 * t] * c[4 * t + 2] / 600;
    if (t > 0 && c[4 * t] > c[4 * (t - 1)]) ++onsets;
  }
  CHECK(ankle_l == Approx(0.6).margin(0.01));
  CHECK(toe_l == Approx(0.65).margin(0.01));
  CHECK(onsets == 9);  // the first contact starts at frame 0, then one per cycle
  // Duty 0.6 with the feet half a cycle apart: both planted 0.6 + 0.6 - 1 = 20 % of the time.
  CHECK(both_ankles == Approx(0.2).margin(0.01));
  // A style stepping at 1.2 cycles/s where the bins say 1.0 at its speed: scale 1.2, 12 cycles.
  gait.styles["brisk"]["walk"] = {1.0, 1.2, 10};
  const double scale = motion::style_cadence_scale(gait, "brisk", "walk");
  CHECK(scale == Approx(1.2));
  CHECK(motion::style_cadence_scale(gait, "brisk", "run") == 1.0);
  CHECK(motion::style_cadence_scale(gait, "other", "walk") == 1.0);
  const auto brisk = motion::gait_contacts(gait, speed, fps, scale);
  int brisk_onsets = 0;
  for (std::size_t t = 1; t < speed.size(); ++t)
    if (brisk[4 * t] > brisk[4 * (t - 1)]) ++brisk_onsets;
  CHECK(brisk_onsets == 11);
  // A standing root plants every foot joint.
  const auto still = motion::gait_contacts(gait, std::vector<double>(10, 0.0), fps);
  for (double v : still) CHECK(v == 1.0);
}

TEST_CASE("the gait model goes through a checkpoint, a model without one says so", "[gait]") {
  motion::GaitModel gait;
  gait.bins = {{1.0, 1.0, 0.6, 0.65, 0.1, 10}, {2.0, 1.5, 0.3, 0.35, 0.05, 12}};
  gait.styles["elderly"]["walk"] = {0.7, 0.95, 40};
  nn::Checkpoint ck;
  motion::put_gait(ck, gait);
  const auto back = motion::get_gait(nn::Checkpoint::parse(ck.serialize(), "test.ckpt"));
  REQUIRE(back.bins.size() == 2);
  CHECK(back.bins[1].cadence == 1.5);
  CHECK(back.bins[1].windows == 12);
  CHECK(back.standing_speed == gait.standing_speed);
  REQUIRE(back.styles.count("elderly"));
  CHECK(back.styles.at("elderly").at("walk").speed == 0.7);
  CHECK(back.styles.at("elderly").at("walk").cadence == 0.95);
  CHECK(back.styles.at("elderly").at("walk").windows == 40);
  CHECK_THROWS_WITH(motion::get_gait(nn::Checkpoint()), Catch::Contains("holds no gait model"));
}
