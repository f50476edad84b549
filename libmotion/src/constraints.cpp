#include "strider/motion/constraints.h"

#include <algorithm>
#include <cmath>

#include "strider/motion/edit.h"
#include "strider/motion/kinematics.h"

namespace strider::motion {

namespace {
constexpr double kCm = 100, kDegrees = 180 / motion::kPi, kPi_2 = motion::kPi / 2;
}

template <class T>
ConstraintCosts constraint_costs(const T* v, int F, const motion::SkeletonProfile& profile,
                                 const std::vector<double>& bone_lengths,
                                 const ConstraintTargets& targets, const ConstraintWeights& weights,
                                 T* dv) {
  const motion::FeatureLayout layout = profile.layout();
  const int J = layout.joints, root = layout.root;
  auto at = [&](int c, int t) { return double(v[std::size_t(c) * F + t]); };
  auto add = [&](int c, int t, double g) {
    if (dv) dv[std::size_t(c) * F + t] += T(g);
  };
  auto real = [&](int t) { return targets.mask[std::size_t(t)] > 0; };
  ConstraintCosts costs;

  // Foot contacts.
  {
    // Each step's term is weighted by its contact weight in [0, 1]; the mean is over the weights.
    auto weight = [&](int k, int t) {
      return real(t) && real(t + 1)
                 ? std::clamp(double(targets.contacts[std::size_t(k) * F + t]), 0.0, 1.0)
                 : 0.0;
    };
    double sum = 0, n = 0;
    for (int k = 0; k < 4; ++k)
      for (int t = 0; t + 1 < F; ++t) n += weight(k, t);
    const double scale = n > 0 ? weights.foot / n : 0;
    for (int k = 0; k < 4 && n > 0; ++k) {
      const int c = layout.position(profile.contacts[std::size_t(k)]);
      for (int t = 0; t + 1 < F; ++t) {
        const double u = weight(k, t);
        if (u <= 0) continue;
        const double w = at(layout.turning(), t), cw = std::cos(w), sw = std::sin(w);
        const double x0 = at(c, t), z0 = at(c + 2, t);
        const motion::vec3 e = foot_step(v, F, c, root, t) * kCm;
        const double ex = e.x, ey = e.y, ez = e.z;
        sum += u * (ex * ex + ey * ey + ez * ez);
        const double gx = 2 * u * scale * kCm * ex, gz = 2 * u * scale * kCm * ez,
                     gy = 2 * u * scale * kCm * ey;
        add(c, t + 1, gx);
        add(c + 2, t + 1, gz);
        add(layout.root_vx(), t, gx);
        add(layout.root_vz(), t, gz);
        add(c, t, -cw * gx + sw * gz);
        add(c + 2, t, -sw * gx - cw * gz);
        add(layout.turning(), t, gx * (sw * x0 - cw * z0) + gz * (cw * x0 + sw * z0));
        add(c + 1, t + 1, gy);
        add(c + 1, t, -gy);
      }
    }
    costs.foot = scale * sum;
  }

  // Floor.
  {
    double sum = 0;
    int n = 0;
    for (int t = 0; t < F; ++t) n += real(t) ? 4 : 0;
    const double scale = n ? weights.floor / n : 0;
    for (int k = 0; k < 4 && n; ++k) {
      const int c = 3 * (profile.contacts[std::size_t(k)] + 1) + 1;
      for (int t = 0; t < F; ++t) {
        const double y = kCm * at(c, t);
        if (!real(t) || y >= 0) continue;
        sum += y * y;
        add(c, t, 2 * scale * kCm * y);
      }
    }
    costs.floor = scale * sum;
  }

  // Bone lengths.
  {
    double sum = 0, error = 0;
    int n = 0;
    for (int j = 0; j < J; ++j)
      if (profile.parents[std::size_t(j)] >= 0)
        for (int t = 0; t < F; ++t) n += real(t) ? 1 : 0;
    const double scale = n ? weights.bone / n : 0;
    for (int j = 0; j < J && n; ++j) {
      const int p = profile.parents[std::size_t(j)];
      if (p < 0) continue;
      const int a = layout.position(j), b = layout.position(p);
      const double want = kCm * bone_lengths[std::size_t(j)];
      for (int t = 0; t < F; ++t) {
        if (!real(t)) continue;
        const double d[3] = {kCm * (at(a, t) - at(b, t)), kCm * (at(a + 1, t) - at(b + 1, t)),
                             kCm * (at(a + 2, t) - at(b + 2, t))};
        const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        const double e = len - want;
        sum += e * e;
        error += std::abs(e);
        if (len > 1e-12)
          for (int k = 0; k < 3; ++k) {
            const double g = 2 * scale * e * d[k] / len * kCm;
            add(a + k, t, g);
            add(b + k, t, -g);
          }
      }
    }
    costs.bone = scale * sum;
    costs.bone_length_error_cm = n ? error / n : 0;
  }

  // Trajectory.
  {
    double sum = 0;
    int n = 0;
    for (int t = 0; t < F; ++t) n += real(t) ? 3 : 0;
    const double scale = n ? weights.trajectory / n : 0;
    for (int k = 0; k < 3 && n; ++k) {
      const double unit = k == 2 ? kDegrees : kCm;
      for (int t = 0; t < F; ++t) {
        if (!real(t)) continue;
        const double e =
            unit * (at(root + k, t) - double(targets.trajectory[std::size_t(k) * F + t]));
        sum += e * e;
        add(root + k, t, 2 * scale * unit * e);
      }
    }
    costs.trajectory = scale * sum;
  }
  return costs;
}

std::vector<float> faded_contacts(const std::vector<float>& labels, const std::vector<float>& mask,
                                  int frames, int fade_frames) {
  std::vector<float> out(labels.size(), 0.f);
  const int F = frames;
  auto real = [&](int t) { return mask[std::size_t(t)] > 0; };
  for (std::size_t k = 0; k * std::size_t(F) < labels.size(); ++k) {
    const float* in = labels.data() + k * std::size_t(F);
    float* w = out.data() + k * std::size_t(F);
    for (int t = 0; t < F;) {
      if (!(in[t] > 0.5f && real(t))) {
        ++t;
        continue;
      }
      int end = t;  // the run of planted real frames [t, end)
      while (end < F && in[end] > 0.5f && real(end)) ++end;
      // A run that reaches the window's first or last real frame may go on beyond it: that end
      // is no contact change and is not faded.
      const bool open_start = t == 0 || !real(t - 1), open_end = end == F || !real(end);
      for (int f = t; f < end; ++f) {
        int d = fade_frames;  // frames to the nearer contact change, counted from 0
        if (!open_start) d = std::min(d, f - t);
        if (!open_end) d = std::min(d, end - 1 - f);
        const double x = kPi_2 * double(d + 1) / double(fade_frames + 1);
        w[f] = d >= fade_frames ? 1.f : float(std::sin(x) * std::sin(x));
      }
      t = end;
    }
  }
  return out;
}

ConstraintCosts mean_costs(const std::vector<ConstraintCosts>& each) {
  ConstraintCosts mean;
  const double n = double(each.size());
  for (const auto& c : each) {
    mean.foot += c.foot / n;
    mean.floor += c.floor / n;
    mean.bone += c.bone / n;
    mean.trajectory += c.trajectory / n;
    mean.bone_length_error_cm += c.bone_length_error_cm / n;
  }
  return mean;
}

std::vector<double> profile_bone_lengths(const motion::BvhDocument& skeleton,
                                         const motion::SkeletonProfile& profile) {
  const auto map = map_profile(profile, skeleton, "the output skeleton");
  const auto positions =
      profile_positions(motion::trim(skeleton, 0, 1), profile, map, profile.body_scale);
  std::vector<double> lengths(profile.joints.size(), 0.0);
  for (std::size_t j = 0; j < profile.joints.size() && !positions.empty(); ++j) {
    const int p = profile.parents[j];
    if (p >= 0) lengths[j] = length(positions[j] - positions[std::size_t(p)]);
  }
  return lengths;
}

template ConstraintCosts constraint_costs<float>(const float*, int, const motion::SkeletonProfile&,
                                                 const std::vector<double>&,
                                                 const ConstraintTargets&, const ConstraintWeights&,
                                                 float*);
template ConstraintCosts constraint_costs<double>(const double*, int,
                                                  const motion::SkeletonProfile&,
                                                  const std::vector<double>&,
                                                  const ConstraintTargets&,
                                                  const ConstraintWeights&, double*);

}  // namespace strider::motion
