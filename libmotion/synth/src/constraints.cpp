#include "strider/synth/constraints.h"

#include <cmath>

#include "strider/motion/edit.h"
#include "strider/motion/kinematics.h"

namespace strider::synth {

namespace {
constexpr double kCm = 100, kDegrees = 180 / motion::kPi;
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
    double sum = 0;
    int n = 0;
    for (int k = 0; k < 4; ++k)
      for (int t = 0; t + 1 < F; ++t)
        if (targets.contacts[std::size_t(k) * F + t] > 0.5f && real(t) && real(t + 1)) ++n;
    const double scale = n ? weights.foot / n : 0;
    for (int k = 0; k < 4 && n; ++k) {
      const int c = layout.position(profile.contacts[std::size_t(k)]);
      for (int t = 0; t + 1 < F; ++t) {
        if (!(targets.contacts[std::size_t(k) * F + t] > 0.5f && real(t) && real(t + 1))) continue;
        const double w = at(layout.turning(), t), cw = std::cos(w), sw = std::sin(w);
        const double x0 = at(c, t), z0 = at(c + 2, t);
        const motion::vec3 e = foot_step(v, F, c, root, t) * kCm;
        const double ex = e.x, ey = e.y, ez = e.z;
        sum += ex * ex + ey * ey + ez * ez;
        const double gx = 2 * scale * kCm * ex, gz = 2 * scale * kCm * ez,
                     gy = 2 * scale * kCm * ey;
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

}  // namespace strider::synth
