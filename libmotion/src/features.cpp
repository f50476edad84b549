#include "strider/motion/features.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "strider/motion/kinematics.h"

namespace strider::motion {

namespace {

double wrap_angle(double a) { return std::remainder(a, 2 * kPi); }

}  // namespace

// Gaussian smoothing along time, edges clamped to the first and last value. The kernel reaches
// 4 sigma (sigma at most kMaxSigmaFrames); where that is past both ends of the take, the taps
// beyond an end all read the end's value and are summed into one weight, so the work is bounded
// by the take's length squared.
std::vector<double> smooth_in_time(const std::vector<double>& x, double sigma) {
  if (sigma <= 0 || x.size() < 2) return x;
  const int radius = int(std::ceil(4 * sigma));
  std::vector<double> kernel(std::size_t(2 * radius + 1));
  double sum = 0;
  for (int i = -radius; i <= radius; ++i)
    sum += kernel[std::size_t(i + radius)] = std::exp(-0.5 * i * i / (sigma * sigma));
  for (auto& k : kernel) k /= sum;
  const int n = int(x.size());
  std::vector<double> y(x.size());
  if (radius >= n) {
    // tail[m] = sum of the kernel's taps m..radius (the kernel is symmetric).
    std::vector<double> tail(std::size_t(radius + 2), 0.0);
    for (int m = radius; m >= 0; --m)
      tail[std::size_t(m)] = tail[std::size_t(m + 1)] + kernel[std::size_t(m + radius)];
    for (int t = 0; t < n; ++t) {
      // Taps t+1.. before the start read x[0]; taps n-t.. after the end read x[n-1].
      double acc = tail[std::size_t(t + 1)] * x.front() + tail[std::size_t(n - t)] * x.back();
      for (int j = 0; j < n; ++j) acc += kernel[std::size_t(j - t + radius)] * x[std::size_t(j)];
      y[std::size_t(t)] = acc;
    }
    return y;
  }
  for (int t = 0; t < n; ++t) {
    double acc = 0;
    for (int i = -radius; i <= radius; ++i)
      acc += kernel[std::size_t(i + radius)] * x[std::size_t(std::clamp(t + i, 0, n - 1))];
    y[std::size_t(t)] = acc;
  }
  return y;
}

Features compute_features(const BvhDocument& doc, const SkeletonProfile& profile,
                          const std::vector<int>& joint_map, const FeatureOptions& options) {
  const int J = int(profile.joints.size()), T = doc.frame_count;
  if (T < 2) throw std::invalid_argument("features need at least two frames");
  check_feature_options(options);
  const double fps = 1.0 / doc.frame_time;
  std::vector<vec3> p = profile_positions(doc, profile, joint_map, profile.body_scale);
  if (options.position_sigma > 0) {
    std::vector<double> track(static_cast<std::size_t>(T));
    for (int j = 0; j < J; ++j)
      for (int axis = 0; axis < 3; ++axis) {
        for (int t = 0; t < T; ++t) track[std::size_t(t)] = at(p[std::size_t(t) * J + j], axis);
        track = smooth_in_time(track, options.position_sigma);
        for (int t = 0; t < T; ++t) at(p[std::size_t(t) * J + j], axis) = track[std::size_t(t)];
      }
  }
  auto at = [&](int t, int j) { return p[std::size_t(t) * J + j]; };

  // Reference point: the hips on the floor (y = 0 of the file), smoothed.
  const auto frames = static_cast<std::size_t>(T);
  std::vector<double> rx(frames), rz(frames), fx(frames), fz(frames);
  for (int t = 0; t < T; ++t) {
    rx[std::size_t(t)] = at(t, 0).x;
    rz[std::size_t(t)] = at(t, 0).z;
    vec3 across = (at(t, profile.left_shoulder) - at(t, profile.right_shoulder)) +
                  (at(t, profile.left_hip) - at(t, profile.right_hip));
    across.y = 0;
    const double n = length(across);
    across = n > 0 ? across * (1 / n) : vec3{1, 0, 0};
    const vec3 forward = cross(across, {0, 1, 0});
    fx[std::size_t(t)] = forward.x;
    fz[std::size_t(t)] = forward.z;
  }
  rx = smooth_in_time(rx, options.reference_sigma);
  rz = smooth_in_time(rz, options.reference_sigma);
  fx = smooth_in_time(fx, options.facing_sigma);
  fz = smooth_in_time(fz, options.facing_sigma);

  Features f;
  f.frames = T - 1;
  f.channels = profile.channels();
  f.values.assign(std::size_t(f.frames) * f.channels, 0.0);
  f.yaw.resize(std::size_t(T));
  f.reference.resize(std::size_t(T));
  for (int t = 0; t < T; ++t) {
    f.yaw[std::size_t(t)] =
        -std::atan2(fx[std::size_t(t)], fz[std::size_t(t)]);  // turns forward onto +Z
    f.reference[std::size_t(t)] = {rx[std::size_t(t)], 0, rz[std::size_t(t)]};
  }
  const FeatureLayout layout = profile.layout();
  auto put = [](double* dst, vec3 v) { dst[0] = v.x, dst[1] = v.y, dst[2] = v.z; };
  for (int t = 0; t < f.frames; ++t) {
    double* row = f.row(t);
    const double yaw = f.yaw[std::size_t(t)];
    const vec3 r = f.reference[std::size_t(t)];
    put(row + layout.point(0), turn(yaw, r - r));
    for (int j = 0; j < J; ++j) put(row + layout.position(j), turn(yaw, at(t, j) - r));
    const double next_yaw = f.yaw[std::size_t(t) + 1];
    const vec3 v = turn(next_yaw, f.reference[std::size_t(t) + 1] - r);
    row[layout.root_vx()] = v.x;
    row[layout.root_vz()] = v.z;
    row[layout.turning()] = wrap_angle(next_yaw - yaw);
    for (int c = 0; c < 4; ++c) {
      const int j = profile.contacts[std::size_t(c)];
      const double speed = length(at(t + 1, j) - at(t, j)) * fps;
      row[layout.contact(c)] = is_planted(c, speed, at(t, j).y, options) ? 1.0 : 0.0;
    }
  }
  return f;
}

std::vector<vec3> world_positions(const Features& f, int joints, double start_yaw,
                                  vec3 start_reference) {
  std::vector<vec3> out(std::size_t(f.frames) * (joints + 1));
  const FeatureLayout layout(joints);
  double yaw = start_yaw;
  vec3 r = start_reference;
  for (int t = 0; t < f.frames; ++t) {
    const double* row = f.row(t);
    for (int p = 0; p <= joints; ++p) {
      const double* q = row + layout.point(p);
      out[std::size_t(t) * (joints + 1) + p] = turn(-yaw, {q[0], q[1], q[2]}) + r;
    }
    yaw += row[layout.turning()];
    r = r + turn(-yaw, {row[layout.root_vx()], 0, row[layout.root_vz()]});
  }
  return out;
}

void mirror_features(Features& f, const std::vector<std::pair<int, int>>& pairs) {
  const FeatureLayout layout = FeatureLayout::of_channels(f.channels);
  for (int t = 0; t < f.frames; ++t) {
    double* row = f.row(t);
    for (const auto& [a, b] : pairs)
      for (int k = 0; k < 3; ++k)
        std::swap(row[layout.position(a) + k], row[layout.position(b) + k]);
    for (int p = 0; p <= layout.joints; ++p) row[layout.point(p)] = -row[layout.point(p)];
    row[layout.root_vx()] = -row[layout.root_vx()];
    row[layout.turning()] = -row[layout.turning()];
    std::swap(row[layout.contact(0)], row[layout.contact(2)]);
    std::swap(row[layout.contact(1)], row[layout.contact(3)]);
  }
}

}  // namespace strider::motion

namespace strider::motion {

void check_feature_options(const FeatureOptions& options) {
  const std::pair<const char*, double> sigmas[] = {
      {"the reference smoothing sigma", options.reference_sigma},
      {"the facing smoothing sigma", options.facing_sigma},
      {"the position smoothing sigma", options.position_sigma}};
  for (const auto& [what, sigma] : sigmas)
    if (!std::isfinite(sigma) || sigma < 0 || sigma > kMaxSigmaFrames) {
      char text[160];
      std::snprintf(text, sizeof text, "%s %g frames is outside [0, %g] frames", what, sigma,
                    kMaxSigmaFrames);
      throw std::invalid_argument(text);
    }
  for (double v : {options.contact_speed, options.contact_height_ankle, options.contact_height_toe})
    if (!std::isfinite(v)) throw std::invalid_argument("contact thresholds must be finite");
}

}  // namespace strider::motion
