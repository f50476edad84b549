#include "strider/motion/robust.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "strider/common/timing.h"

namespace strider::motion {

const settings::Schema<RobustOptions>& robust_settings() {
  static const auto schema = [] {
    settings::Schema<RobustOptions> s("the robust keep");
    s.number("keep_sigma", &RobustOptions::keep_sigma, 0.001, 10,
             "Method robust: Gaussian sigma (seconds) of the kept input residual's smooth part "
             "and half-width of its running median")
        .number("outlier_threshold", &RobustOptions::outlier_threshold, 0.1, 1000,
                "Method robust: robust z beyond which a joint's frame is an outlier")
        .number("detail_threshold", &RobustOptions::detail_threshold, 0, 1000,
                "Method robust: multiple of the input's noise level below which the residual's "
                "detail is dropped")
        .number("outlier_turn", &RobustOptions::outlier_turn, 0, 10,
                "Method robust: how far (times its length) a bone must swing out and back within "
                "a source frame for its frame to be an outlier (0: the residual test alone)")
        .number("plant_speed", &RobustOptions::plant_speed, 0, 100,
                "Method robust: speed limit (m/s) of a foot's smoothed position for the frames "
                "that hold it planted (0: no hold)")
        .number("hold_sigma", &RobustOptions::hold_sigma, 0.001, 10,
                "Method robust: Gaussian sigma (seconds) of a planted foot's smoothed speed test "
                "and of its held position's average")
        .number("still_sigma", &RobustOptions::still_sigma, 0.001, 10,
                "Method robust: Gaussian sigma (seconds) of the wider average a held foot takes "
                "where that stays within still_reach of the hold_sigma one")
        .number("still_reach", &RobustOptions::still_reach, 0, 1,
                "Method robust: metres; how far the wider average may move a held foot from "
                "the narrower (fading out by twice that; 0: hold_sigma alone)");
    return s;
  }();
  return schema;
}

namespace {

// The running median of a point's residual `r`, coordinate by coordinate, over 2 half + 1
// frames: those within `half`, the window shifted inwards near the ends (cut short there, a
// spike in the take's first frames would fill half of it and be its own median). Writes each
// frame's distance from it to `dist`; `window` is scratch.
void distance_from_running_median(const std::vector<vec3>& r, int half, std::vector<double>& dist,
                                  std::vector<double>& window) {
  const int N = int(r.size());
  for (int t = 0; t < N; ++t) {
    const int a = std::max(0, std::min(t - half, N - 1 - 2 * half)),
              b = std::min(N - 1, a + 2 * half);
    double m[3];
    for (int c = 0; c < 3; ++c) {
      window.clear();
      for (int u = a; u <= b; ++u) {
        const vec3& q = r[std::size_t(u)];
        window.push_back(c == 0 ? q.x : c == 1 ? q.y : q.z);
      }
      const auto mid = window.begin() + std::ptrdiff_t(window.size() / 2);
      std::nth_element(window.begin(), mid, window.end());
      m[c] = *mid;
    }
    dist[std::size_t(t)] = length(r[std::size_t(t)] - vec3{m[0], m[1], m[2]});
  }
}

// A bone vector's frame is an outlier only if the input itself swings the bone out and back
// within a source frame (second difference over `step` above `turn` times its mean length, at
// the frame or a source frame from it): a spike does, the manifold failing to follow fast but
// smooth motion does not. At the ends, where there is no second difference, the residual test
// alone decides. Sets own[t] for the frames of `track` (the input's bone, N > 2 step) that may
// be outliers; `swing` is scratch.
void swinging_frames(const std::vector<vec3>& track, int step, double turn, std::vector<char>& own,
                     std::vector<char>& swing) {
  const int N = int(track.size());
  double mean_length = 0;
  for (int t = 0; t < N; ++t) mean_length += length(track[std::size_t(t)]) / N;
  for (int t = step; t + step < N; ++t)
    swing[std::size_t(t)] = length(track[std::size_t(t - step)] - track[std::size_t(t)] * 2 +
                                   track[std::size_t(t + step)]) > turn * mean_length;
  for (int t = step; t + step < N; ++t) {
    bool any = false;
    for (int u = std::max(step, t - step); u <= std::min(N - 1 - step, t + step); ++u)
      any = any || swing[std::size_t(u)];
    own[std::size_t(t)] = any;
  }
}

// The input's noise level (norm per frame): white noise of norm n per frame gives fourth
// differences (1, -4, 6, -4, 1) of norm about sqrt(70) n; smooth motion gives far less. At every
// step-th frame from the first, the source's own frames: those between are interpolated and read
// as less noisy. `scratch` holds the differences.
double noise_level(const std::vector<vec3>& track, int step, std::vector<double>& scratch) {
  const int N = int(track.size());
  auto at = [&](int t) { return track[std::size_t(t)]; };
  scratch.clear();
  for (int t = 2 * step; t + 2 * step < N; t += step)
    scratch.push_back(length(at(t - 2 * step) - at(t - step) * 4 + at(t) * 6 - at(t + step) * 4 +
                             at(t + 2 * step)));
  return median(scratch) / std::sqrt(70.0);
}

// The smooth part of residual `r` (weights `w`): a local quadratic in time fitted by weighted
// least squares (weights a Gaussian of `width` frames times w), which follows the residual's
// peaks where a plain average would flatten them; its value at each frame (`part`) and its
// noise gain (`gain`). Returns Stein's unbiased estimate of its squared error against the
// noise-free residual, over frames that are not outliers (up to a constant): sum |r - s|^2 +
// 2 * 3 noise^2 step * (the fit's own weight on r_t), `noise` per coordinate.
double fit_smooth_part(const std::vector<vec3>& r, const std::vector<double>& w, double width,
                       double noise, int step, std::vector<vec3>& part, std::vector<double>& gain) {
  const int N = int(r.size());
  const int span = int(std::ceil(3 * width));
  double risk = 0;
  for (int t = 0; t < N; ++t) {
    double m[5] = {0, 0, 0, 0, 0};                  // sums of k u^0 .. k u^4
    double q[5] = {0, 0, 0, 0, 0};                  // sums of k^2 u^0 .. k^2 u^4
    vec3 b[3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};  // sums of k u^i r
    for (int v = std::max(0, t - span); v <= std::min(N - 1, t + span); ++v) {
      const double u = double(v - t) / width;
      const double k = std::exp(-0.5 * u * u) * w[std::size_t(v)];
      double p = k, pk = k * k;
      for (int i = 0; i < 5; ++i, p *= u, pk *= u) {
        m[i] += p;
        q[i] += pk;
        if (i < 3) b[i] = b[i] + r[std::size_t(v)] * p;
      }
    }
    // Solve [m0 m1 m2; m1 m2 m3; m2 m3 m4] x = b for the constant term (Cramer's rule, with
    // the cofactors A, -B, C of the first row); a window too one-sided for a quadratic falls
    // back to the weighted mean.
    const double A = m[2] * m[4] - m[3] * m[3], B = m[1] * m[4] - m[3] * m[2],
                 C = m[1] * m[3] - m[2] * m[2];
    const double det = m[0] * A - m[1] * B + m[2] * C;
    const bool quadratic = std::abs(det) > 1e-9 * m[0] * m[0] * m[0];
    part[std::size_t(t)] =
        quadratic ? (b[0] * A - b[1] * B + b[2] * C) * (1 / det) : b[0] * (1 / m[0]);
    // The fit's noise gain: the sum of its squared weights l_v = k_v (A - B u + C u^2) / det
    // (value = sum l_v r_v), from the sums of k^2 u^i; its own weight l_t = w_t A / det.
    gain[std::size_t(t)] = quadratic
                               ? (A * A * q[0] - 2 * A * B * q[1] + (B * B + 2 * A * C) * q[2] -
                                  2 * B * C * q[3] + C * C * q[4]) /
                                     (det * det)
                               : q[0] / (m[0] * m[0]);
    double own_weight = w[std::size_t(t)] * (quadratic ? A / det : 1 / m[0]);
    // Near a take's ends the window is one-sided and the quadratic extrapolates: at the
    // first frame its noise gain is five times the interior's and most of that frame's
    // noise passed through. Within 1.5 widths of an end the fit moves towards the local line
    // (whose gain there is half the quadratic's), keeping of the quadratic the share of the
    // two fits' squared difference that its extra noise does not explain.
    const double line_det = m[0] * m[2] - m[1] * m[1];
    if (quadratic && line_det > 1e-9 * m[0] * m[0]) {
      const vec3 line = (b[0] * m[2] - b[1] * m[1]) * (1 / line_det);
      const double line_gain = (m[2] * m[2] * q[0] - 2 * m[1] * m[2] * q[1] + m[1] * m[1] * q[2]) /
                               (line_det * line_det);
      const vec3 apart = part[std::size_t(t)] - line;
      const double apart2 = dot(apart, apart);
      const double extra =
          3 * noise * noise * step * std::max(0.0, gain[std::size_t(t)] - line_gain);
      const double keep_quadratic = apart2 > extra ? 1 - extra / apart2 : 0.0;
      const double inside = std::clamp(std::min(t, N - 1 - t) / (1.5 * width), 0.0, 1.0);
      const double toward = inside + (1 - inside) * keep_quadratic;
      const double line_own = w[std::size_t(t)] * m[2] / line_det;
      part[std::size_t(t)] = line + apart * toward;
      gain[std::size_t(t)] = line_gain + toward * toward * (gain[std::size_t(t)] - line_gain);
      own_weight = line_own + toward * (own_weight - line_own);
    }
    const vec3 e = r[std::size_t(t)] - part[std::size_t(t)];
    risk += w[std::size_t(t)] * (dot(e, e) + 6 * noise * noise * step * own_weight);
  }
  return risk;
}

// The smooth part still carries the input's noise, through the fit's gain (times `step`: noise
// interpolated up to the model's rate is correlated over a source frame). Its variation about
// its mean is scaled by the Wiener gain 1 - noise power / power, so that a point whose residual
// is mostly noise keeps less of it; noise-free input keeps all. Applied to `kept_r`.
void damp_smooth_noise(const std::vector<vec3>& smooth_part, const std::vector<double>& spread,
                       double noise, int step, std::vector<vec3>& kept_r) {
  const int N = int(smooth_part.size());
  vec3 mean{0, 0, 0};
  for (int t = 0; t < N; ++t) mean = mean + smooth_part[std::size_t(t)] * (1.0 / N);
  double power = 0, noise_power = 0;
  for (int t = 0; t < N; ++t) {
    const vec3 d = smooth_part[std::size_t(t)] - mean;
    power += (d.x * d.x + d.y * d.y + d.z * d.z) / N;
    noise_power += 3 * noise * noise * step * spread[std::size_t(t)] / N;
  }
  const double wiener = power > 0 ? std::max(0.0, 1 - noise_power / power) : 1.0;
  for (int t = 0; t < N; ++t)
    kept_r[std::size_t(t)] =
        kept_r[std::size_t(t)] - (smooth_part[std::size_t(t)] - mean) * (1 - wiener);
}

}  // namespace

KeptInput keep_input(const std::vector<vec3>& input, const std::vector<vec3>& manifold, int joints,
                     double fps, int step, const RobustOptions& options, bool bone_vectors) {
  if (joints < 1 || input.size() != manifold.size() || input.size() % std::size_t(joints) != 0)
    throw std::invalid_argument("keep_input: position counts do not match");
  if (!(fps > 0) || step < 1 || !(options.keep_sigma > 0))
    throw std::invalid_argument("keep_input: fps, step and keep_sigma must be positive");
  const int N = int(input.size() / std::size_t(joints));
  const double sigma = options.keep_sigma * fps;  // frames
  const int half = std::max(1, int(std::lround(sigma)));
  KeptInput out;
  out.positions = manifold;
  long long outliers = 0;
  double kept = 0;
  std::vector<vec3> track(static_cast<std::size_t>(N)), r(track), kept_r(track);
  std::vector<double> dist(static_cast<std::size_t>(N)), w(static_cast<std::size_t>(N));
  std::vector<double> window, scratch;
  std::vector<vec3> smooth_part(static_cast<std::size_t>(N)), trial_part(smooth_part);
  std::vector<double> spread(static_cast<std::size_t>(N)), trial_gain(spread);
  std::vector<char> own(static_cast<std::size_t>(N)), swing(static_cast<std::size_t>(N));
  for (int j = 0; j < joints; ++j) {
    auto at = [&](const std::vector<vec3>& v, int t) { return v[std::size_t(t) * joints + j]; };
    for (int t = 0; t < N; ++t) {
      track[std::size_t(t)] = at(input, t);
      r[std::size_t(t)] = at(input, t) - at(manifold, t);
    }
    distance_from_running_median(r, half, dist, window);
    const double scale = std::max(0.005, median(dist));
    const double limit = options.outlier_threshold * scale;
    std::fill(own.begin(), own.end(), true);
    if (bone_vectors && j > 0 && options.outlier_turn > 0 && N > 2 * step)
      swinging_frames(track, step, options.outlier_turn, own, swing);
    for (int t = 0; t < N; ++t) {
      const double d = dist[std::size_t(t)];
      const bool is_out = d > limit && own[std::size_t(t)];
      w[std::size_t(t)] = !is_out ? 1.0 : (limit / d) * (limit / d);
      if (is_out) ++outliers;
    }
    const double level = noise_level(track, step, scratch);
    const double tau = options.detail_threshold * level;
    const double noise = level / 1.538;  // per coordinate
    // The width: of keep_sigma times 0.6 .. 1.7, the one of least estimated error for this point
    // (a noisy hand's residual wants a wider fit than a quiet hip's, a fast one a narrower).
    double best = HUGE_VAL, width = options.keep_sigma;
    for (double f : {0.6, 0.8, 1.0, 1.3, 1.7}) {
      const double risk = fit_smooth_part(r, w, f * sigma, noise, step, trial_part, trial_gain);
      if (risk < best) {
        best = risk;
        width = f * options.keep_sigma;
        smooth_part.swap(trial_part);
        spread.swap(trial_gain);
      }
    }
    out.widths.push_back(width);
    for (int t = 0; t < N; ++t) {
      const vec3 detail = r[std::size_t(t)] - smooth_part[std::size_t(t)];
      const double size = length(detail);
      const double shrink = size > tau ? (size - tau) / size : 0.0;
      // What is kept, apart from r: later frames' fits read r as it was.
      kept_r[std::size_t(t)] = smooth_part[std::size_t(t)] + detail * (shrink * w[std::size_t(t)]);
    }
    damp_smooth_noise(smooth_part, spread, noise, step, kept_r);
    for (int t = 0; t < N; ++t) {
      out.positions[std::size_t(t) * joints + j] = at(manifold, t) + kept_r[std::size_t(t)];
      kept += length(kept_r[std::size_t(t)]);
    }
  }
  out.outlier_share = double(outliers) / (double(N) * joints);
  out.kept_residual_cm = 100 * kept / (double(N) * joints);
  return out;
}

namespace {

// Checks the sizes of relative_to_parents and absolute_from_parents; the frame count.
int checked_frames(const std::vector<vec3>& a, const std::vector<vec3>& b,
                   const std::vector<int>& parents, const std::vector<char>& as_is,
                   const char* what) {
  const std::size_t J = parents.size();
  if (J == 0 || a.size() != b.size() || a.size() % J != 0 || (!as_is.empty() && as_is.size() != J))
    throw std::invalid_argument(std::string(what) + ": vector counts do not match");
  for (std::size_t j = 0; j < J; ++j)
    if (parents[j] >= int(j) || (j > 0 && parents[j] < 0))
      throw std::invalid_argument(std::string(what) + ": parents must come before children");
  return int(a.size() / J);
}

}  // namespace

std::vector<vec3> relative_to_parents(const std::vector<vec3>& bones,
                                      const std::vector<vec3>& reference,
                                      const std::vector<int>& parents,
                                      const std::vector<char>& as_is) {
  const int N = checked_frames(bones, reference, parents, as_is, "relative_to_parents");
  const std::size_t J = parents.size();
  std::vector<vec3> out = bones;
  for (int t = 0; t < N; ++t)
    for (std::size_t j = 1; j < J; ++j) {
      const auto p = std::size_t(parents[j]);
      if (parents[p] < 0 || (!as_is.empty() && as_is[j])) continue;  // the hips' child, or kept
      const std::size_t row = std::size_t(t) * J;
      out[row + j] = motion::rotate(
          motion::conjugate(motion::rotation_between(reference[row + p], bones[row + p])),
          bones[row + j]);
    }
  return out;
}

std::vector<vec3> absolute_from_parents(const std::vector<vec3>& relative,
                                        const std::vector<vec3>& reference,
                                        const std::vector<int>& parents,
                                        const std::vector<char>& as_is) {
  const int N = checked_frames(relative, reference, parents, as_is, "absolute_from_parents");
  const std::size_t J = parents.size();
  std::vector<vec3> out = relative;
  for (int t = 0; t < N; ++t)
    for (std::size_t j = 1; j < J; ++j) {  // parents first: out[parent] is final
      const auto p = std::size_t(parents[j]);
      if (parents[p] < 0 || (!as_is.empty() && as_is[j])) continue;
      const std::size_t row = std::size_t(t) * J;
      out[row + j] = motion::rotate(motion::rotation_between(reference[row + p], out[row + p]),
                                    relative[row + j]);
    }
  return out;
}

void hold_planted(std::vector<vec3>& positions, int joints, double fps,
                  const std::vector<std::vector<bool>>& planted, const RobustOptions& options,
                  const std::vector<int>& partner) {
  if (joints < 1 || positions.size() % std::size_t(joints) != 0 ||
      planted.size() > std::size_t(joints) ||
      (!partner.empty() && partner.size() != planted.size()))
    throw std::invalid_argument("hold_planted: position, flag or partner counts do not match");
  for (std::size_t j = 0; j < partner.size(); ++j)
    if (partner[j] >= int(planted.size()) || partner[j] == int(j) ||
        (partner[j] >= 0 && partner[std::size_t(partner[j])] != int(j)))
      throw std::invalid_argument("hold_planted: partners must pair two points both ways");
  if (!(fps > 0) || !(options.hold_sigma > 0) || !(options.still_sigma > 0))
    throw std::invalid_argument("hold_planted: fps, hold_sigma and still_sigma must be positive");
  const int N = int(positions.size() / std::size_t(joints));
  const double sigma = options.hold_sigma * fps;  // frames
  const int reach = int(std::ceil(3 * sigma));
  const double fade = std::max(1.0, 0.5 * sigma);
  const double still_sigma = options.still_sigma * fps;  // frames
  auto at = [&](int t, int j) -> vec3& { return positions[std::size_t(t) * joints + j]; };
  // Each held point's translation, held minus as it is (faded), and whether it is held at all.
  std::vector<std::vector<vec3>> shift(planted.size());
  std::vector<std::vector<char>> holds(planted.size());
  std::vector<vec3> smooth(static_cast<std::size_t>(N));
  for (int j = 0; j < int(planted.size()); ++j) {
    if (planted[std::size_t(j)].empty()) continue;
    if (planted[std::size_t(j)].size() != std::size_t(N))
      throw std::invalid_argument("hold_planted: one flag per frame");
    shift[std::size_t(j)].assign(std::size_t(N), vec3{0, 0, 0});
    holds[std::size_t(j)].assign(std::size_t(N), 0);
    // The speed test reads the position smoothed, so that noise does not break a contact up.
    for (int t = 0; t < N; ++t) {
      vec3 sum{0, 0, 0};
      double weight = 0;
      for (int u = std::max(0, t - reach); u <= std::min(N - 1, t + reach); ++u) {
        const double g = std::exp(-0.5 * (u - t) * (u - t) / (sigma * sigma));
        sum = sum + at(u, j) * g;
        weight += g;
      }
      smooth[std::size_t(t)] = sum * (1 / weight);
    }
    std::vector<bool> p = planted[std::size_t(j)];
    for (int t = 0; t < N; ++t) {
      const int u = std::max(0, std::min(t, N - 2));
      if (N < 2 ||
          length(smooth[std::size_t(u) + 1] - smooth[std::size_t(u)]) * fps >= options.plant_speed)
        p[std::size_t(t)] = false;
    }
    for (int a = 0; a < N;) {
      if (!p[std::size_t(a)]) {
        ++a;
        continue;
      }
      int b = a;
      while (b + 1 < N && p[std::size_t(b) + 1]) ++b;
      // Held: a Gaussian average of the position over the run alone, which removes what
      // noise the blend left. Two widths: hold_sigma follows a slow drift of a contact (a
      // pivot); still_sigma also averages away the slow wander that the smoothed noise of the
      // chain above leaves in a foot that stands still, and is taken where it stays within
      // still_reach of the first (fully up to still_reach, fading out by twice that), which a
      // pivoting or sliding foot does not.
      const auto average = [&](int t, double width) {
        // Over +-4 sigma only (weights beyond are under 4e-4), so that a long contact costs its
        // length times 8 sigma, not its length squared.
        const int lock_reach = int(std::ceil(4 * width));
        vec3 sum{0, 0, 0};
        double weight = 0;
        for (int u = std::max(a, t - lock_reach); u <= std::min(b, t + lock_reach); ++u) {
          const double x = (u - t) / width, g = std::exp(-0.5 * x * x);
          sum = sum + at(u, j) * g;
          weight += g;
        }
        return sum * (1 / weight);
      };
      // (Positions change only after every point's shifts are known, so each average reads
      // them as they were.)
      for (int t = a; t <= b; ++t) {
        vec3 held = average(t, sigma);
        if (options.still_reach > 0) {
          const vec3 apart = average(t, still_sigma) - held;
          held = held + apart * std::clamp(2 - length(apart) / options.still_reach, 0.0, 1.0);
        }
        // Faded in and out where the contact begins and ends, not at the ends of the take.
        const double in = a == 0 ? 1.0 : (t - a + 1.0) / fade;
        const double out = b == N - 1 ? 1.0 : (b - t + 1.0) / fade;
        const double k = std::min({1.0, in, out});
        shift[std::size_t(j)][std::size_t(t)] = (held - at(t, j)) * k;
        holds[std::size_t(j)][std::size_t(t)] = 1;
      }
      a = b + 1;
    }
  }
  // A point with a partner moves with it as one piece: both take the mean translation of those
  // of the two that are held, so a hold removes the wander of the chain above a foot without
  // turning the foot (its ankle-to-toe vector stays as it was).
  for (int t = 0; t < N; ++t)
    for (int j = 0; j < int(planted.size()); ++j) {
      const int q = partner.empty() ? -1 : partner[std::size_t(j)];
      const bool own = !holds[std::size_t(j)].empty() && holds[std::size_t(j)][std::size_t(t)];
      const bool other =
          q >= 0 && !holds[std::size_t(q)].empty() && holds[std::size_t(q)][std::size_t(t)];
      if (!own && !other) continue;
      vec3 move{0, 0, 0};
      if (own) move = move + shift[std::size_t(j)][std::size_t(t)];
      if (other) move = move + shift[std::size_t(q)][std::size_t(t)];
      at(t, j) = at(t, j) + move * (1.0 / (int(own) + int(other)));
    }
}

KeptInput keep_robust(const std::vector<vec3>& manifold, const std::vector<vec3>& input,
                      const std::vector<std::vector<bool>>& planted, const SkeletonProfile& profile,
                      double fps, int step, const RobustOptions& options) {
  const int J = int(profile.joints.size());
  if (J < 1 || manifold.size() != input.size() || manifold.size() % std::size_t(J) != 0)
    throw std::invalid_argument("keep_robust: position counts do not match the profile");
  const int N = int(manifold.size() / std::size_t(J));
  // Kept on bone vectors (each point less its parent; the hips as they are), so that the
  // outlier and noise tests of a short bone (a toe, a clavicle) measure that bone's own
  // error, not the larger, shared error of the chain above it.
  auto to_bones = [&](std::vector<vec3> v) {
    for (int t = 0; t < N; ++t)
      for (int j = J - 1; j > 0; --j)  // parents before children: children first
        v[std::size_t(t) * J + j] =
            v[std::size_t(t) * J + j] - v[std::size_t(t) * J + profile.parents[std::size_t(j)]];
    return v;
  };
  // Each bone as its parent bone carries it (relative_to_parents), so that the input's turn at
  // one joint, noise or a spike, is that bone's residual alone, not every bone's below it:
  // a hand's own residual is far less noisy, and less of its detail falls under the noise
  // threshold. Legs (every point below a hip) stay world vectors: carried down the chain,
  // each bone's kept error turns the bones below it, and a foot wanders (Xia's skate rose
  // to +3.9 cm/s over the clean take with the legs relative too).
  std::vector<char> as_is(std::size_t(J), 0);
  for (int j = 1; j < J; ++j) {
    const int p = profile.parents[std::size_t(j)];
    as_is[std::size_t(j)] =
        p == profile.left_hip || p == profile.right_hip || as_is[std::size_t(p)];
  }
  const auto manifold_bones = to_bones(manifold), input_bones = to_bones(input);
  KeptInput kept =
      keep_input(relative_to_parents(input_bones, manifold_bones, profile.parents, as_is),
                 manifold_bones, J, fps, step, options, true);
  std::vector<vec3> positions =
      absolute_from_parents(kept.positions, manifold_bones, profile.parents, as_is);
  // Each kept bone vector at the input's own length (its median over the take, which also
  // serves a pair of points with a joint between them, a CMU LHipJoint): the kept residual, a
  // smoothed difference of turning vectors, shortens or stretches bones, and IK, which cannot
  // stretch one, then bends a leg to reach its ankle and turns thigh and shin (on 12 Bandai
  // validation takes the mean IK error fell from 2.7 to 0.7 mm, the MPJPE ratio 0.43 -> 0.42).
  {
    std::vector<double> lengths_now(static_cast<std::size_t>(N));
    for (int j = 1; j < J; ++j) {
      for (int t = 0; t < N; ++t)
        lengths_now[std::size_t(t)] = length(input_bones[std::size_t(t) * J + j]);
      const double own = median(lengths_now);
      for (int t = 0; t < N; ++t) {
        vec3& bone = positions[std::size_t(t) * J + j];
        const double now = length(bone);
        if (now > 1e-9) bone = bone * (own / now);
      }
    }
  }
  for (int t = 0; t < N; ++t)
    for (int j = 1; j < J; ++j)
      positions[std::size_t(t) * J + j] =
          positions[std::size_t(t) * J + j] +
          positions[std::size_t(t) * J + profile.parents[std::size_t(j)]];
  // Each foot is held as one piece (its ankle and toe), see hold_planted.
  std::vector<int> partner(std::size_t(J), -1);
  for (int side = 0; side < 2; ++side) {
    const int ankle = profile.contacts[std::size_t(2 * side)],
              toe = profile.contacts[std::size_t(2 * side + 1)];
    partner[std::size_t(ankle)] = toe;
    partner[std::size_t(toe)] = ankle;
  }
  hold_planted(positions, J, fps, planted, options, partner);

  kept.positions = std::move(positions);
  return kept;
}

}  // namespace strider::motion
