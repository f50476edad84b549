#include <catch2/catch.hpp>

#include "strider/common/fileio.h"
#include "strider/motion/edit.h"
#include "strider/motion/ik.h"
#include "strider/motion/kinematics.h"
#include "support/test_data.h"

using namespace strider;
using namespace strider::motion;

namespace {

SkeletonProfile profile_for(const std::string& file) {
  return load_profile(std::string(STRIDER_SOURCE_DIR) + "/configs/skeletons/" +
                      (file.rfind("cmu", 0) == 0 ? "cmu" : "bandai") + ".json");
}

// World positions (m) of the profile joints in every frame.
std::vector<vec3> profile_positions(const BvhDocument& doc, const SkeletonProfile& p) {
  const auto map = map_profile(p, doc, "test");
  const auto fk = forward_kinematics(doc);
  std::vector<vec3> out;
  for (int f = 0; f < doc.frame_count; ++f)
    for (int n : map) out.push_back(fk.positions_at(f)[n] * p.metres_per_unit);
  return out;
}

// The take with seeded noise of `degrees` (uniform) on every rotation channel of the profile's
// joints (the others are kept from the source by design, noise and all).
BvhDocument noisy(BvhDocument doc, const SkeletonProfile& p, double degrees, unsigned seed) {
  std::uint64_t s = seed * 0x9E3779B97F4A7C15ULL + 1;
  for (int n : map_profile(p, doc, "test"))
    for (int c : rotation_channels(doc.joints[std::size_t(n)]))
      for (int f = 0; f < doc.frame_count; ++f) {
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        doc.frame(f)[doc.joints[std::size_t(n)].first_channel + c] +=
            degrees * (double(s >> 11) / double(1ULL << 53) * 2 - 1);
      }
  return doc;
}

struct Errors {
  double mean = 0, max = 0;
};
Errors position_errors(const std::vector<vec3>& a, const std::vector<vec3>& b) {
  REQUIRE(a.size() == b.size());
  Errors e;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = length(a[i] - b[i]);
    e.mean += d / double(a.size());
    e.max = std::max(e.max, d);
  }
  return e;
}

// The largest amount (degrees) by which a joint's frame-to-frame rotation change in `out`
// exceeds that of `truth`, and where.
struct ExtraTurn {
  double degrees = 0;
  std::string joint;
  int frame = 0;
};
ExtraTurn worst_extra_turn(const BvhDocument& out, const BvhDocument& truth) {
  ExtraTurn worst;
  for (const auto& j : out.joints) {
    if (j.channels.empty()) continue;
    for (int f = 0; f + 1 < out.frame_count; ++f) {
      auto change = [&](const BvhDocument& d) {
        return rad_to_deg(angle_of(conjugate(local_transform(j, d.frame(f)).rotation) *
                                   local_transform(j, d.frame(f + 1)).rotation));
      };
      const double extra = change(out) - change(truth);
      if (extra > worst.degrees) worst = {extra, j.name, f};
    }
  }
  return worst;
}

}  // namespace

TEST_CASE("IK onto the same skeleton reproduces every golden take's profile joints", "[ik][data]") {
  for (const char* name :
       {"cmu_131_01.bvh", "dataset-2_run_normal_001.bvh", "dataset-2_walk-turn-left_normal_001.bvh",
        "dataset-2_walk_elderly_001.bvh", "dataset-2_walk_normal_013.bvh"}) {
    INFO(name);
    const auto take = read_bvh_file(test::golden(name).string());
    const auto p = profile_for(name);
    const auto targets = profile_positions(take, p);
    // From a noisy copy of the motion (as motion-repair sees it) and from a single frame (as
    // synthesis from a path sees the model's rest skeleton).
    const auto noisy_take = noisy(take, p, 3, 7);
    for (const auto* skeleton_ptr : {&noisy_take, static_cast<const BvhDocument*>(nullptr)}) {
      const BvhDocument skeleton = skeleton_ptr ? *skeleton_ptr : trim(take, 0, 1);
      INFO((skeleton_ptr ? "from the noisy motion" : "from the first frame"));
      const auto r = fit_positions(skeleton, p, targets, take.frame_count, take.frame_time);
      REQUIRE(r.motion.frame_count == take.frame_count);
      REQUIRE(r.motion.channel_count == take.channel_count);
      const auto e = position_errors(profile_positions(r.motion, p), targets);
      CHECK(e.mean <= 0.001);
      CHECK(e.max <= 0.005);
      CHECK(r.mean_error_m == Approx(e.mean).margin(1e-9));
      // No flips: each joint turns between frames by at most the clean take's turn plus a few
      // degrees. From the noisy motion, the twist of one-child bones keeps the noise (two
      // frames of +-3 degrees on three axes: up to 2 * 3 * sqrt(3) = 10.4 degrees apart), so 5
      // more than that; from one frame, the twist of a one-child bone is the smallest turn from
      // that frame, not the take's own: measured 1.4-5.5 degrees, bound 6.
      const auto turn = worst_extra_turn(r.motion, take);
      INFO(turn.joint << " frame " << turn.frame << ": " << turn.degrees);
      CHECK(turn.degrees <= (skeleton_ptr ? 5 + 6 * std::sqrt(3.0) : 6.0));
      // What IK writes parses back to the same values.
      const auto again = parse_bvh(write_bvh(r.motion), "ik");
      CHECK(again.motion == r.motion.motion);
    }
  }
}

TEST_CASE("IK onto a skeleton with other bone lengths keeps the target's lengths exactly",
          "[ik][data]") {
  const auto take = read_bvh_file(test::golden("dataset-2_walk_normal_013.bvh").string());
  const auto p = profile_for("dataset-2");
  BvhDocument bigger = trim(take, 0, 1);
  scale_lengths(bigger, 1.1);
  const auto r =
      fit_positions(bigger, p, profile_positions(take, p), take.frame_count, take.frame_time);
  for (std::size_t j = 0; j < bigger.joints.size(); ++j)
    CHECK(r.motion.joints[j].offset.x == bigger.joints[j].offset.x);
  const auto map = map_profile(p, bigger, "test");
  const auto rest = forward_kinematics(bigger);
  const auto fk = forward_kinematics(r.motion);
  double worst = 0;
  for (int f = 0; f < r.motion.frame_count; f += 7)
    for (std::size_t j = 1; j < map.size(); ++j) {
      const int a = map[j], b = map[std::size_t(p.parents[j])];
      const double want = length(rest.positions_at(0)[a] - rest.positions_at(0)[b]);
      worst =
          std::max(worst, std::abs(length(fk.positions_at(f)[a] - fk.positions_at(f)[b]) - want));
    }
  CHECK(worst < 1e-9);
  // The hips follow the targets; the limbs, 10 % longer, point at theirs.
  CHECK(r.mean_error_m < 0.05);
}

TEST_CASE("IK rejects targets of the wrong size and skeletons that do not fit", "[ik]") {
  const auto take = read_bvh_file(test::golden("dataset-2_walk_normal_013.bvh").string());
  const auto p = profile_for("dataset-2");
  CHECK_THROWS_AS(fit_positions(take, p, std::vector<vec3>(5), 2, 1.0 / 60), std::invalid_argument);
  const auto cmu = read_bvh_file(test::golden("cmu_131_01.bvh").string());
  CHECK_THROWS_WITH(fit_positions(cmu, p, std::vector<vec3>(21), 1, 1.0 / 60),
                    Catch::Contains("no joint"));
}
