#include <catch2/catch.hpp>

#include "strider/motion/constraints.h"
#include "strider/nn/rng.h"
#include "support/gradcheck.h"

using namespace strider;
using namespace strider::motion;

namespace {

SkeletonProfile bandai() {
  return load_profile(std::string(STRIDER_SOURCE_DIR) + "/configs/skeletons/bandai.json");
}

// A motion of F frames in which every profile joint stands still at a made-up local position,
// with bone lengths `lengths` from those positions, no root motion, all feet planted.
struct Still {
  SkeletonProfile profile = bandai();
  FeatureLayout layout = profile.layout();
  int F = 8, C = layout.channels, J = layout.joints, root = layout.root;
  std::vector<double> v = std::vector<double>(std::size_t(C) * F, 0.0);
  std::vector<double> lengths;
  motion::ConstraintTargets targets;
  Still() {
    for (int j = 0; j < J; ++j)
      for (int t = 0; t < F; ++t) {
        set(layout.position(j), t, 0.01 * j);
        set(layout.position(j) + 1, t, 0.05 * (j % 5) + 0.02);
        set(layout.position(j) + 2, t, -0.02 * j);
      }
    lengths.assign(std::size_t(J), 0.0);
    for (int j = 1; j < J; ++j) {
      const int p = profile.parents[std::size_t(j)];
      double d2 = 0;
      for (int k = 0; k < 3; ++k)
        d2 += std::pow(get(layout.position(j) + k, 0) - get(layout.position(p) + k, 0), 2);
      lengths[std::size_t(j)] = std::sqrt(d2);
    }
    targets.contacts.assign(std::size_t(4) * F, 1.f);
    targets.trajectory.assign(std::size_t(3) * F, 0.f);
    targets.mask.assign(std::size_t(F), 1.f);
  }
  void set(int c, int t, double x) { v[std::size_t(c) * F + t] = x; }
  double get(int c, int t) const { return v[std::size_t(c) * F + t]; }
  motion::ConstraintCosts costs(std::vector<double>* grad = nullptr) const {
    return motion::constraint_costs<double>(v.data(), F, profile, lengths, targets, {},
                                            grad ? grad->data() : nullptr);
  }
};

}  // namespace

TEST_CASE("constraint costs by hand: still motion costs nothing, each violation its square",
          "[constraints]") {
  Still s;
  const auto zero = s.costs();
  CHECK(zero.total() == Approx(0).margin(1e-18));
  CHECK(zero.bone_length_error_cm == Approx(0).margin(1e-9));

  // The left ankle slides 1 cm along local x in every frame step: each of its 7 planted steps
  // costs 1 cm^2; mean over the 4 x 7 planted steps.
  Still slide;
  const int ankle = slide.layout.position(slide.profile.contacts[0]);
  for (int t = 0; t < slide.F; ++t) slide.set(ankle, t, slide.get(ankle, t) + 0.01 * t);
  slide.lengths = s.lengths;
  CHECK(slide.costs().foot == Approx(7.0 / 28).epsilon(1e-9));

  // The same slide exactly cancelled by the root moving back 1 cm per frame: the foot stays put
  // in the world. The trajectory cost then sees a velocity 1 cm/frame off its target: 1 cm^2
  // on 8 of the 24 trajectory terms.
  Still cancelled = slide;
  for (int t = 0; t < cancelled.F; ++t) cancelled.set(cancelled.root, t, -0.01);
  const auto c = cancelled.costs();
  CHECK(c.foot > 0);  // the other three foot joints now slide by 1 cm per step
  CHECK(c.foot == Approx(3 * 7.0 / 28).epsilon(1e-9));
  CHECK(c.trajectory == Approx(8.0 / 24).epsilon(1e-9));

  // A toe 2 cm below the floor in every frame: 4 cm^2 on 8 of the 4 x 8 floor terms.
  Still below = s;
  const int toe_y = below.layout.position(below.profile.contacts[1]) + 1;
  for (int t = 0; t < below.F; ++t) below.set(toe_y, t, -0.02);
  CHECK(below.costs().floor == Approx(4.0 * 8 / 32).epsilon(1e-9));

  // Every bone 1 cm too long: the bone cost is 1 cm^2, the mean error 1 cm.
  Still longer = s;
  for (auto& l : longer.lengths) l = l > 0 ? l - 0.01 : 0;
  CHECK(longer.costs().bone == Approx(1).epsilon(1e-9));
  CHECK(longer.costs().bone_length_error_cm == Approx(1).epsilon(1e-9));
}

TEST_CASE("constraint costs: analytic gradient matches central differences (double)",
          "[constraints][gradcheck]") {
  Still s;
  nn::Rng rng(3);
  for (auto& x : s.v) x += 0.05 * rng.normal();
  for (int t = 0; t < s.F; ++t)
    s.set(s.layout.turning(), t, 0.3 * rng.normal());  // turning matters in the foot cost
  // Labels and weights in between (faded contacts), and one out of range (clamped to 1).
  for (std::size_t i = 0; i < s.targets.contacts.size(); ++i)
    s.targets.contacts[i] =
        rng.uniform(0, 1) < 0.6 ? float(rng.uniform(0, 1) < 0.5 ? 1 : 0.3) : 0.f;
  s.targets.contacts[1] = 1.5f;
  for (auto& x : s.targets.trajectory) x = float(0.01 * rng.normal());
  s.targets.mask[std::size_t(s.F) - 1] = 0;  // a padded frame
  // Feet partly below the floor, so the floor term is active.
  for (int k = 0; k < 4; ++k)
    s.set(s.layout.position(s.profile.contacts[std::size_t(k)]) + 1, 2, -0.03);
  std::vector<double> grad(s.v.size(), 0.0);
  const auto c = s.costs(&grad);
  REQUIRE(c.foot > 0);
  REQUIRE(c.floor > 0);
  REQUIRE(c.bone > 0);
  REQUIRE(c.trajectory > 0);
  const double error = nn::test::gradient_error(s.v, grad, [&] { return s.costs().total(); });
  CHECK(error < 1e-6);
  // The gradient accumulates.
  std::vector<double> twice = grad;
  s.costs(&twice);
  for (std::size_t i = 0; i < grad.size(); ++i)
    CHECK(twice[i] == Approx(2 * grad[i]).margin(1e-12));
}

TEST_CASE("faded contacts by hand: sin^2 ramps at each contact change, none at a window end",
          "[constraints]") {
  // One joint, 12 frames, the last padded: planted over frames 0-3 (reaching the window's
  // start: no change there) and 6-10 (ending at the last real frame).
  const std::vector<float> labels = {1, 1, 1, 1, 0, 0, 1, 1, 1, 1, 1, 1};
  std::vector<float> mask(12, 1.f);
  mask[11] = 0;
  const auto w = motion::faded_contacts(labels, mask, 12, 2);
  // d = frames to the nearer change: weights sin^2(30 deg) = 0.25, sin^2(60 deg) = 0.75, then 1.
  const std::vector<float> want = {1, 1, 0.75f, 0.25f, 0, 0, 0.25f, 0.75f, 1, 1, 1, 0};
  for (int t = 0; t < 12; ++t)
    CHECK(w[std::size_t(t)] == Approx(want[std::size_t(t)]).margin(1e-6));
  // A one-frame contact between two changes: d = 0 at both ends.
  const auto single = motion::faded_contacts({0, 1, 0}, {1, 1, 1}, 3, 2);
  CHECK(single[1] == Approx(0.25).margin(1e-6));
  // No fading: the labels themselves; two joints are faded independently.
  const auto none =
      motion::faded_contacts({0, 1, 1, 0, 1, 0, 0, 1}, std::vector<float>(4, 1.f), 4, 0);
  CHECK(none == std::vector<float>({0, 1, 1, 0, 1, 0, 0, 1}));
}

TEST_CASE("constraint costs by hand: the foot cost weighs each step by its contact weight",
          "[constraints]") {
  // The left ankle slides 1 cm per frame step in a still motion; only it has weights: 0.5 on
  // its first 4 steps, 1 on the other 3. Each sliding step costs 1 cm^2, so the weighted mean is
  // (4 * 0.5 + 3 * 1) / (4 * 0.5 + 3 * 1) = 1, and halving every weight changes nothing.
  Still slide;
  const int ankle = slide.layout.position(slide.profile.contacts[0]);
  for (int t = 0; t < slide.F; ++t) slide.set(ankle, t, slide.get(ankle, t) + 0.01 * t);
  std::fill(slide.targets.contacts.begin(), slide.targets.contacts.end(), 0.f);
  for (int t = 0; t < 7; ++t) slide.targets.contacts[std::size_t(t)] = t < 4 ? 0.5f : 1.f;
  CHECK(slide.costs().foot == Approx(1).epsilon(1e-9));
  for (int t = 0; t < 7; ++t) slide.targets.contacts[std::size_t(t)] /= 2;
  CHECK(slide.costs().foot == Approx(1).epsilon(1e-9));
  // The right toe planted and still at weight 1 over the same 7 steps: the mean takes its
  // weight, (0.25 * 4 + 0.5 * 3) / (0.25 * 4 + 0.5 * 3 + 7).
  for (int t = 0; t < 7; ++t) slide.targets.contacts[std::size_t(3 * slide.F + t)] = 1.f;
  CHECK(slide.costs().foot == Approx(2.5 / 9.5).epsilon(1e-9));
}
