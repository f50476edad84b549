// The robust keep of repair (motion/robust.h) by hand: hand-made residuals, spikes, noise and
// planted feet, no network.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "strider/motion/robust.h"

using namespace strider;
using namespace strider::motion;

TEST_CASE(
    "keep_input by hand: a constant residual is kept, a spike is dropped, the fit is symmetric",
    "[repair]") {
  using motion::vec3;
  const int N = 61, J = 1;
  motion::RobustOptions o;
  o.keep_sigma = 0.1;  // 6 frames at 60 fps
  std::vector<vec3> manifold(N, vec3{0, 1, 0}), input(N);
  for (int t = 0; t < N; ++t) input[std::size_t(t)] = manifold[std::size_t(t)] + vec3{0.02, 0, 0};
  auto kept = motion::keep_input(input, manifold, J, 60, 1, o);
  for (int t = 0; t < N; ++t)
    CHECK(length(kept.positions[std::size_t(t)] - input[std::size_t(t)]) < 1e-12);
  CHECK(kept.outlier_share == 0);
  CHECK(kept.kept_residual_cm == Approx(2));
  // A 30 cm spike at frame 30: dropped there (its weight (4 * 5 mm / 30 cm)^2), and its
  // neighbours keep the constant residual but for its small weighted share.
  input[30] = input[30] + vec3{0, 0.3, 0};
  kept = motion::keep_input(input, manifold, J, 60, 1, o);
  CHECK(kept.outlier_share == Approx(1.0 / N));
  CHECK(length(kept.positions[30] - (manifold[30] + vec3{0.02, 0, 0})) < 0.002);
  CHECK(length(kept.positions[10] - input[10]) < 1e-12);  // beyond 3 sigma of the spike
  // Each frame's fit reads the residual, not what was kept before it: a residual symmetric
  // about frame 30 (a 4 cm bump over +-1 mm alternating noise, so that the detail is shrunk)
  // is kept symmetric about it.
  for (int t = 0; t < N; ++t)
    input[std::size_t(t)] =
        manifold[std::size_t(t)] +
        vec3{0.04 * std::exp(-0.5 * (t - 30) * (t - 30) / 9.0) + (t % 2 ? 0.001 : -0.001), 0, 0};
  kept = motion::keep_input(input, manifold, J, 60, 1, o);
  for (int k = 1; k <= 30; ++k)
    CHECK(kept.positions[std::size_t(30 - k)].x ==
          Approx(kept.positions[std::size_t(30 + k)].x).margin(1e-12));
  CHECK_THROWS_AS(motion::keep_input(input, {}, J, 60, 1, o), std::invalid_argument);
}

TEST_CASE("hold_planted by hand: a slow planted foot is held at its mean, a fast one is not",
          "[repair]") {
  using motion::vec3;
  const int N = 61, J = 2;  // joint 0 the hips (never held), joint 1 a foot
  motion::RobustOptions o;  // hold_sigma 0.1 s
  o.plant_speed = 0.3;      // m/s
  // The foot jitters +-2 mm about (0.1, 0.05, 0) (60 fps: 0.24 m/s frame to frame, still once
  // smoothed) and is flagged planted in frames 10-50.
  std::vector<vec3> still(std::size_t(N) * J);
  for (int t = 0; t < N; ++t) {
    still[std::size_t(t) * J] = {0, 1, 0.01 * t};
    still[std::size_t(t) * J + 1] = {0.1 + (t % 2 ? 0.002 : -0.002), 0.05, 0};
  }
  std::vector<std::vector<bool>> planted = {{}, std::vector<bool>(N, false)};
  for (int t = 10; t <= 50; ++t) planted[1][std::size_t(t)] = true;
  auto held = still;
  motion::hold_planted(held, J, 60, planted, o);
  for (int t = 0; t < N; ++t)
    CHECK(length(held[std::size_t(t) * J] - still[std::size_t(t) * J]) == 0);
  // Inside the run, beyond the 3-frame fades: within 0.2 mm of the mean, 0.1 m.
  for (int t = 14; t <= 46; ++t) CHECK(std::abs(held[std::size_t(t) * J + 1].x - 0.1) < 2e-4);
  for (int t : {0, 9, 51, 60})
    CHECK(held[std::size_t(t) * J + 1].x == still[std::size_t(t) * J + 1].x);
  // The fade: frame 10 moves a third of the way (1 / (0.5 * 6 frames)) towards the held value.
  CHECK(held[10 * J + 1].x - 0.1 ==
        Approx((still[10 * J + 1].x - 0.1) * (1 - 1.0 / 3)).margin(5e-5));
  // A foot flagged planted but sliding at 0.6 m/s is not held.
  auto sliding = still;
  for (int t = 0; t < N; ++t) sliding[std::size_t(t) * J + 1] = {0.01 * t, 0.05, 0};
  auto moved = sliding;
  motion::hold_planted(moved, J, 60, planted, o);
  for (int t = 0; t < N; ++t)
    CHECK(moved[std::size_t(t) * J + 1].x == sliding[std::size_t(t) * J + 1].x);
  // plant_speed 0 holds nothing; a run touching the take's first frame is not faded there.
  o.plant_speed = 0;
  held = still;
  motion::hold_planted(held, J, 60, planted, o);
  for (std::size_t i = 0; i < held.size(); ++i) CHECK(length(held[i] - still[i]) == 0);
  o.plant_speed = 0.3;
  planted[1].assign(std::size_t(N), true);
  held = still;
  motion::hold_planted(held, J, 60, planted, o);
  CHECK(std::abs(held[1].x - 0.1) < 2e-4);
  CHECK(std::abs(held[std::size_t(N - 1) * J + 1].x - 0.1) < 2e-4);
  CHECK_THROWS_AS(motion::hold_planted(held, 3, 60, planted, o), std::invalid_argument);
}

TEST_CASE("hold_planted by hand: a foot with a partner is held as one piece", "[repair]") {
  using motion::vec3;
  const int N = 61, J = 3;  // joint 0 the hips, 1 an ankle, 2 its toe
  motion::RobustOptions o;  // hold_sigma 0.1 s
  o.plant_speed = 0.3;      // m/s
  // The chain above the foot jitters +-2 mm (the ankle and the toe together); the foot itself
  // turns slowly, so the toe's vector from the ankle changes from frame to frame.
  std::vector<vec3> still(std::size_t(N) * J);
  for (int t = 0; t < N; ++t) {
    const vec3 wander{t % 2 ? 0.002 : -0.002, 0, t % 3 ? 0.001 : -0.002};
    still[std::size_t(t) * J] = {0, 1, 0};
    still[std::size_t(t) * J + 1] = vec3{0.1, 0.08, 0} + wander;
    still[std::size_t(t) * J + 2] = still[std::size_t(t) * J + 1] + vec3{0.15, -0.07, 0.001 * t};
  }
  // The ankle is planted in frames 10-50, the toe in frames 30-60.
  std::vector<std::vector<bool>> planted = {
      {}, std::vector<bool>(N, false), std::vector<bool>(N, false)};
  for (int t = 10; t <= 50; ++t) planted[1][std::size_t(t)] = true;
  for (int t = 30; t <= 60; ++t) planted[2][std::size_t(t)] = true;
  auto held = still, alone = still;
  motion::hold_planted(held, J, 60, planted, o, {-1, 2, 1});
  motion::hold_planted(alone, J, 60, planted, o);
  for (int t = 0; t < N; ++t) {
    const auto i = std::size_t(t) * J;
    // The foot's own vector is what it was in every frame, held or not.
    CHECK(length((held[i + 2] - held[i + 1]) - (still[i + 2] - still[i + 1])) < 1e-12);
    // Frames 0-9: neither is held, nothing moves; frames 14-26: the ankle alone is held (past
    // its fade-in), at its mean (0.1, 0.08, ~0), and the toe moves with it.
    if (t < 10) CHECK(length(held[i + 1] - still[i + 1]) == 0);
    if (t >= 14 && t <= 26) {
      CHECK(length(held[i + 1] - alone[i + 1]) < 1e-12);
      CHECK(std::abs(held[i + 1].x - 0.1) < 2e-4);
    }
    // Frames 34-46, both held: each moves by the mean of the two translations.
    if (t >= 34 && t <= 46) {
      const vec3 mean = ((alone[i + 1] - still[i + 1]) + (alone[i + 2] - still[i + 2])) * 0.5;
      CHECK(length(held[i + 1] - still[i + 1] - mean) < 1e-12);
    }
  }
  // Held alone, the ankle and the toe are averaged apart and the foot turns.
  CHECK(length((alone[20 * J + 2] - alone[20 * J + 1]) - (still[20 * J + 2] - still[20 * J + 1])) >
        1e-3);
  CHECK_THROWS_AS(motion::hold_planted(held, J, 60, planted, o, {-1, 2, 0}), std::invalid_argument);
  CHECK_THROWS_AS(motion::hold_planted(held, J, 60, planted, o, {-1, 2}), std::invalid_argument);
}

TEST_CASE(
    "hold_planted by hand: a foot standing still loses its slow wander, a moving one keeps "
    "the narrow hold",
    "[repair]") {
  using motion::vec3;
  const int N = 181, J = 2;  // 3 s at 60 fps; joint 0 the hips, joint 1 a foot planted throughout
  motion::RobustOptions o;   // hold_sigma 0.1 s, still_sigma 0.5 s, still_reach 1.5 cm
  const std::vector<std::vector<bool>> planted = {{}, std::vector<bool>(N, true)};
  // Standing: a wander of 4 mm at 1 Hz, which the 0.1 s average follows (its gain there is
  // exp(-2 pi^2 0.1^2) = 0.82) and the 0.5 s one removes (gain 0.007).
  std::vector<vec3> still(std::size_t(N) * J);
  for (int t = 0; t < N; ++t) {
    still[std::size_t(t) * J] = {0, 1, 0};
    still[std::size_t(t) * J + 1] = {0.1 + 0.004 * std::sin(2 * kPi * t / 60.0), 0.05, 0};
  }
  auto held = still, narrow = still;
  motion::hold_planted(held, J, 60, planted, o);
  auto only_narrow = o;
  only_narrow.still_reach = 0;
  motion::hold_planted(narrow, J, 60, planted, only_narrow);
  double wander = 0, narrow_wander = 0;
  for (int t = 60; t <= 120; ++t) {  // a second from either end of the contact
    wander = std::max(wander, std::abs(held[std::size_t(t) * J + 1].x - 0.1));
    narrow_wander = std::max(narrow_wander, std::abs(narrow[std::size_t(t) * J + 1].x - 0.1));
  }
  CHECK(wander < 2e-4);
  CHECK(narrow_wander > 3e-3);
  // Sliding at 0.3 m/s (under plant_speed), then stopped at frame 90: in frames 77-103 the wide
  // average lies 3.1-4.7 cm from the narrow one, beyond twice still_reach, so the narrow hold
  // alone is taken.
  std::vector<vec3> sliding = still;
  for (int t = 0; t < N; ++t)
    sliding[std::size_t(t) * J + 1] = {0.3 * std::min(t, 90) / 60.0, 0.05, 0};
  held = sliding;
  narrow = sliding;
  motion::hold_planted(held, J, 60, planted, o);
  motion::hold_planted(narrow, J, 60, planted, only_narrow);
  for (int t = 77; t <= 103; ++t)
    CHECK(length(held[std::size_t(t) * J + 1] - narrow[std::size_t(t) * J + 1]) < 1e-12);
  o.still_sigma = 0;
  CHECK_THROWS_AS(motion::hold_planted(held, J, 60, planted, o), std::invalid_argument);
}

TEST_CASE(
    "keep_input by hand: a bone that swings out and back is an outlier, a manifold that "
    "lags behind fast smooth motion is not",
    "[repair]") {
  using motion::vec3;
  const int N = 61, J = 2;  // point 0 the hips, point 1 a 10 cm bone vector
  motion::RobustOptions o;  // outlier_turn 0.35: a swing of 3.5 cm
  o.keep_sigma = 0.1;       // a running median over +-6 frames, wider than the 5-frame bump
  std::vector<vec3> input(std::size_t(N) * J), manifold;
  for (int t = 0; t < N; ++t) {
    const double a = 0.05 * t;  // turning at 3 rad/s, smoothly
    input[std::size_t(t) * J] = {0, 1, 0};
    input[std::size_t(t) * J + 1] = {0.1 * std::cos(a), 0.1 * std::sin(a), 0};
  }
  // The manifold is 3 cm off the bone in frames 28-32 alone: its residual is far from its
  // running median there (robust z 6 against the 5 mm floor), but the input is smooth.
  manifold = input;
  for (int t = 28; t <= 32; ++t) manifold[std::size_t(t) * J + 1].z += 0.03;
  auto kept = motion::keep_input(input, manifold, J, 60, 1, o, true);
  CHECK(kept.outlier_share == 0);
  for (std::size_t i = 0; i < input.size(); ++i) CHECK(length(kept.positions[i] - input[i]) < 1e-6);
  // Read as plain positions (no swing test), the same frames are outliers and lose much of the
  // input (the narrowest fit, which a noise-free residual gets, still follows a quarter of it).
  kept = motion::keep_input(input, manifold, J, 60, 1, o, false);
  CHECK(kept.outlier_share > 0);
  CHECK(length(kept.positions[30 * J + 1] - input[30 * J + 1]) > 0.005);
  // A spike: the input's bone swings 50 degrees out in frame 30 and back. An outlier either way.
  manifold = input;
  const vec3 v = input[30 * J + 1];
  const double c = std::cos(0.87), s = std::sin(0.87);
  input[30 * J + 1] = {v.x, v.y * c, v.y * s + v.z * c};
  kept = motion::keep_input(input, manifold, J, 60, 1, o, true);
  CHECK(kept.outlier_share == Approx(1.0 / (N * J)));
  // Of the 8.4 cm spike, its weight (4 * 5 mm / 8.4 cm)^2 keeps about 5 mm.
  CHECK(length(kept.positions[30 * J + 1] - manifold[30 * J + 1]) < 0.006);
}

namespace {

// splitmix64 in [-0.5, 0.5), seeded.
struct Uniform {
  std::uint64_t state;
  double operator()() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return double((z ^ (z >> 31)) >> 11) / double(1ull << 53) - 0.5;
  }
};

// A constant 2 cm residual plus uniform noise (2.9 mm rms per axis) at each source frame of a
// take at 60 / step fps, interpolated up to 60 fps, kept by keep_input: the noise's rms and
// what is left of it (m), and the point's chosen width.
struct NoiseKept {
  double noise = 0, left = 0, width = 0;
};
NoiseKept keep_noise(int step, std::uint64_t seed) {
  using motion::vec3;
  const int N = 601;
  Uniform uniform{seed};
  std::vector<vec3> manifold(N, vec3{0, 1, 0}), input(N);
  std::vector<vec3> source(std::size_t(N / step + 2));
  for (auto& n : source) n = {0.01 * uniform(), 0.01 * uniform(), 0.01 * uniform()};
  NoiseKept r;
  for (int t = 0; t < N; ++t) {
    const double at = double(t) / step, share = at - std::floor(at);
    const auto k = std::size_t(at);
    const vec3 n = source[k] * (1 - share) + source[k + 1] * share;
    input[std::size_t(t)] = manifold[std::size_t(t)] + vec3{0.02, 0, 0} + n;
    r.noise += dot(n, n) / N;
  }
  const auto kept = motion::keep_input(input, manifold, 1, 60, step, motion::RobustOptions{});
  for (int t = 0; t < N; ++t) {
    const vec3 d = kept.positions[std::size_t(t)] - manifold[std::size_t(t)] - vec3{0.02, 0, 0};
    r.left += dot(d, d) / N;
  }
  r.noise = std::sqrt(r.noise);
  r.left = std::sqrt(r.left);
  r.width = kept.widths.at(0);
  return r;
}

}  // namespace

TEST_CASE(
    "keep_input by hand: a residual that is only noise is kept near its mean (Wiener "
    "gain), at 60 fps and from 30 fps",
    "[repair]") {
  const double keep_sigma = motion::RobustOptions{}.keep_sigma;
  // A local quadratic alone passes about 0.3 of white noise's rms; with the Wiener gain 0.03 is
  // left. From 30 fps (step 2) the noise is measured at the source's own frames: read at every
  // frame, the interpolated frames' fourth differences (norm sqrt(7) n, not sqrt(70) n) halved
  // the level, and 0.48 of the noise's rms was left (0.04 now).
  for (int step : {1, 2}) {
    const NoiseKept k = keep_noise(step, 7 + step);
    INFO("step " << step << ": noise rms " << k.noise << " m, left " << k.left << " m");
    CHECK(k.left < 0.15 * k.noise);
    CHECK(k.width == Approx(1.7 * keep_sigma));  // pure noise: the widest of the five fits
  }
}

TEST_CASE(
    "keep_input by hand: a spike in a take's first frames is an outlier, a fast noise-free "
    "residual gets the narrowest fit",
    "[repair]") {
  using motion::vec3;
  const int N = 61;
  motion::RobustOptions o;  // keep_sigma 0.07 s: a running median over 9 frames at 60 fps
  std::vector<vec3> manifold(N, vec3{0, 1, 0}), input(N);
  for (int t = 0; t < N; ++t) input[std::size_t(t)] = manifold[std::size_t(t)] + vec3{0.02, 0, 0};
  // 30 cm off in frames 0-2: medians cut short at the take's start (frames 0-4 for frame 0,
  // 0-5 for frame 1) would be the spike itself, and only frame 2 would be an outlier. (What is
  // kept there is less sure: the smooth part extrapolates from one side.)
  for (int t = 0; t <= 2; ++t) input[std::size_t(t)].y += 0.3;
  auto kept = motion::keep_input(input, manifold, 1, 60, 1, o);
  CHECK(kept.outlier_share == Approx(3.0 / N));
  for (int t = 0; t <= 2; ++t) CHECK(kept.positions[std::size_t(t)].y - 1 < 0.25);
  // A residual swinging at 3 Hz without noise: the narrowest fit follows it best.
  for (int t = 0; t < N; ++t)
    input[std::size_t(t)] =
        manifold[std::size_t(t)] + vec3{0.03 * std::sin(2 * kPi * 3 * t / 60.0), 0, 0};
  kept = motion::keep_input(input, manifold, 1, 60, 1, o);
  CHECK(kept.widths[0] == Approx(0.6 * o.keep_sigma));
}

TEST_CASE(
    "bone vectors relative to their parent bone: a parent's turn is taken out of its "
    "children, and the round trip is exact",
    "[repair]") {
  using motion::vec3;
  // Hips, spine, chest, neck in a chain; a shoulder off the chest.
  const std::vector<int> parents = {-1, 0, 1, 2, 2};
  const std::vector<vec3> reference = {
      {0, 1, 0}, {0, 0.1, 0}, {0, 0.15, 0.02}, {0, 0.1, 0.01}, {0.15, 0.02, 0}};
  // The chest bone turned by 30 degrees about x, at right angles to it (so the smallest turn
  // taking the reference's chest onto it is that turn), the neck and shoulder carried along.
  const motion::quat turn =
      motion::rotation_between(reference[2], vec3{0, 0.15 * std::cos(0.5) - 0.02 * std::sin(0.5),
                                                  0.15 * std::sin(0.5) + 0.02 * std::cos(0.5)});
  std::vector<vec3> bones = reference;
  for (int j : {2, 3, 4}) bones[std::size_t(j)] = motion::rotate(turn, reference[std::size_t(j)]);
  const auto relative = motion::relative_to_parents(bones, reference, parents);
  CHECK(length(relative[2] - bones[2]) == 0);  // the chest's own turn stays in the chest
  for (int j : {3, 4}) CHECK(length(relative[std::size_t(j)] - reference[std::size_t(j)]) < 1e-12);
  // Left as it is: the shoulder.
  const std::vector<char> as_is = {0, 0, 0, 0, 1};
  CHECK(length(motion::relative_to_parents(bones, reference, parents, as_is)[4] - bones[4]) == 0);
  // The round trip over noisy frames, with and without points left as they are.
  Uniform uniform{3};
  std::vector<vec3> b, m;
  for (int t = 0; t < 20; ++t)
    for (std::size_t j = 0; j < parents.size(); ++j) {
      const vec3 n{uniform(), uniform(), uniform()};
      m.push_back(reference[j] + n * 0.02);
      b.push_back(reference[j] + n * 0.05 + vec3{uniform(), uniform(), uniform()} * 0.03);
    }
  for (const auto& keep : {std::vector<char>{}, as_is}) {
    const auto back = motion::absolute_from_parents(
        motion::relative_to_parents(b, m, parents, keep), m, parents, keep);
    for (std::size_t i = 0; i < b.size(); ++i) CHECK(length(back[i] - b[i]) < 1e-12);
  }
  CHECK_THROWS_AS(motion::relative_to_parents(b, reference, parents), std::invalid_argument);
  CHECK_THROWS_AS(motion::relative_to_parents(b, m, {-1, 2, 0, 2, 2}), std::invalid_argument);
}

TEST_CASE(
    "keep_input by hand: at a take's ends noise is damped nearly as inside it, and a clean "
    "residual is kept to its last frame",
    "[repair]") {
  using motion::vec3;
  // 200 points, each a residual swinging 5 cm (a sine of 0.7-1.5 Hz, so the Wiener gain keeps it)
  // plus white noise of 1 cm per coordinate, 60 fps. A local quadratic fitted at the first
  // frame sees one side only and passes five times the interior's noise power; leaning to the
  // line there, the end frames' squared error is 3.6x the interior's (4.4x before).
  const int N = 241, points = 200;
  Uniform uniform{11};
  std::vector<vec3> manifold(std::size_t(N) * points, vec3{0, 1, 0}), input(manifold),
      clean(manifold);
  std::vector<vec3> signal(manifold.size());
  for (int j = 0; j < points; ++j) {
    const double hz = 0.7 + 0.004 * j, phase = 0.3 * j;
    for (int t = 0; t < N; ++t) {
      const std::size_t at = std::size_t(t) * points + std::size_t(j);
      signal[at] = {0.05 * std::sin(2 * M_PI * hz * t / 60.0 + phase), 0, 0};
      clean[at] = manifold[at] + signal[at];
      const double spread = std::sqrt(12.0) * 0.01;  // uniform() is in [-0.5, 0.5): rms 1/sqrt(12)
      input[at] = clean[at] + vec3{spread * uniform(), spread * uniform(), spread * uniform()};
    }
  }
  const auto kept = motion::keep_input(input, manifold, points, 60, 1, motion::RobustOptions{});
  double ends = 0, inside = 0;
  for (int j = 0; j < points; ++j)
    for (int t = 0; t < N; ++t) {
      const std::size_t at = std::size_t(t) * points + std::size_t(j);
      const vec3 e = kept.positions[at] - clean[at];
      if (t == 0 || t == N - 1)
        ends += dot(e, e) / (2.0 * points);
      else if (t > 20 && t < N - 21)
        inside += dot(e, e) / (double(N - 41) * points);
    }
  INFO("end frames' squared error / the interior's: " << ends / inside);
  CHECK(ends < 4 * inside);
  // The same residuals without noise come back to within 1 mm at every frame, the ends too.
  const auto exact = motion::keep_input(clean, manifold, points, 60, 1, motion::RobustOptions{});
  double worst = 0;
  for (std::size_t i = 0; i < clean.size(); ++i)
    worst = std::max(worst, length(exact.positions[i] - clean[i]));
  INFO("clean residual, worst frame " << worst << " m");
  CHECK(worst < 0.001);
}
