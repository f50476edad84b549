#include "strider/motion/kinematics.h"

namespace strider::motion {

namespace {

// sin and cos of half of `degrees`, accurate to a few ulp for |degrees| < 1e6. Written out
// (Cody-Waite reduction to [-pi/4, pi/4], Taylor polynomials) because this is FK's inner loop
// and std::sin/std::cos calls cost three times as much.
inline void sincos_half_degrees(double degrees, double& s, double& c) {
  const double x = degrees * (kPi / 360.0);
  const double k = std::nearbyint(x * (2.0 / kPi));
  // pi/2 split in two parts so that k * kHi is exact for |k| < 2^20.
  constexpr double kHi = 1.5707963267341256e+00, kLo = 6.0771005065061922e-11;
  const double r = (x - k * kHi) - k * kLo;
  const double r2 = r * r;
  const double sr =
      r * (1 + r2 * (-1.0 / 6 +
                     r2 * (1.0 / 120 + r2 * (-1.0 / 5040 +
                                             r2 * (1.0 / 362880 +
                                                   r2 * (-1.0 / 39916800 +
                                                         r2 * (1.0 / 6227020800.0 +
                                                               r2 * (-1.0 / 1307674368000.0))))))));
  const double cr =
      1 + r2 * (-0.5 + r2 * (1.0 / 24 +
                             r2 * (-1.0 / 720 + r2 * (1.0 / 40320 +
                                                      r2 * (-1.0 / 3628800 +
                                                            r2 * (1.0 / 479001600.0 +
                                                                  r2 * (-1.0 / 87178291200.0)))))));
  switch (static_cast<long long>(k) & 3) {
    case 0:
      s = sr;
      c = cr;
      break;
    case 1:
      s = cr;
      c = -sr;
      break;
    case 2:
      s = -sr;
      c = -cr;
      break;
    default:
      s = -cr;
      c = sr;
      break;
  }
}

// q * (c + s * e_axis), written out for each axis.
inline quat mul_axis(const quat& q, int axis, double c, double s) {
  switch (axis) {
    case 0:
      return {q.w * c - q.x * s, q.w * s + q.x * c, q.y * c + q.z * s, q.z * c - q.y * s};
    case 1:
      return {q.w * c - q.y * s, q.x * c - q.z * s, q.w * s + q.y * c, q.z * c + q.x * s};
    default:
      return {q.w * c - q.z * s, q.x * c + q.y * s, q.y * c - q.x * s, q.w * s + q.z * c};
  }
}

}  // namespace

std::vector<int> rotation_channels(const BvhJoint& joint) {
  std::vector<int> r;
  for (std::size_t c = 0; c < joint.channels.size(); ++c)
    if (!is_position(joint.channels[c])) r.push_back(static_cast<int>(c));
  return r;
}

bool set_local_rotation(const BvhJoint& joint, double* row, quat q, const double* near_row) {
  const auto rot = rotation_channels(joint);
  if (rot.size() != 3) return false;
  const auto order = euler_order_from_axes(axis_of(joint.channels[std::size_t(rot[0])]),
                                           axis_of(joint.channels[std::size_t(rot[1])]),
                                           axis_of(joint.channels[std::size_t(rot[2])]));
  std::array<double, 3> near{};
  if (near_row)
    for (int k = 0; k < 3; ++k)
      near[std::size_t(k)] = deg_to_rad(near_row[joint.first_channel + rot[std::size_t(k)]]);
  const auto e = euler_from_quat_near(order, q, near);
  for (int k = 0; k < 3; ++k)
    row[joint.first_channel + rot[std::size_t(k)]] = rad_to_deg(e[std::size_t(k)]);
  return true;
}

void set_local_translation(const BvhJoint& joint, double* row, vec3 translation) {
  for (std::size_t c = 0; c < joint.channels.size(); ++c)
    if (is_position(joint.channels[c]))
      row[joint.first_channel + int(c)] = at(translation, axis_of(joint.channels[c]));
}

Transform local_transform(const BvhJoint& joint, const double* row) {
  Transform t;
  t.translation = joint.offset;
  const double* values = row + joint.first_channel;
  for (std::size_t c = 0; c < joint.channels.size(); ++c) {
    const Channel ch = joint.channels[c];
    if (is_position(ch)) {
      at(t.translation, axis_of(ch)) = values[c];
    } else {
      double sn, cs;
      sincos_half_degrees(values[c], sn, cs);
      t.rotation = mul_axis(t.rotation, axis_of(ch), cs, sn);
    }
  }
  return t;
}

void forward_kinematics_frame(const BvhDocument& doc, int frame, quat* rotations, vec3* positions) {
  const double* row = doc.frame_count > 0 ? doc.frame(frame) : nullptr;
  const std::size_t n = doc.joints.size();
  for (std::size_t j = 0; j < n; ++j) {
    const BvhJoint& joint = doc.joints[j];
    const Transform local = row ? local_transform(joint, row) : Transform{quat{}, joint.offset};
    if (joint.parent < 0) {
      rotations[j] = local.rotation;
      positions[j] = local.translation;
    } else {
      const quat& pr = rotations[joint.parent];
      rotations[j] = pr * local.rotation;
      positions[j] = positions[joint.parent] + rotate(pr, local.translation);
    }
  }
}

WorldMotion forward_kinematics(const BvhDocument& doc) {
  WorldMotion w;
  w.frames = doc.frame_count;
  w.nodes = static_cast<int>(doc.joints.size());
  const std::size_t total = static_cast<std::size_t>(w.frames) * w.nodes;
  w.rotations.resize(total);
  w.positions.resize(total);
  for (int f = 0; f < w.frames; ++f) {
    const std::size_t base = static_cast<std::size_t>(f) * w.nodes;
    forward_kinematics_frame(doc, f, w.rotations.data() + base, w.positions.data() + base);
  }
  return w;
}

std::vector<vec3> rest_positions(const BvhDocument& doc) {
  std::vector<vec3> p(doc.joints.size());
  for (std::size_t j = 0; j < doc.joints.size(); ++j) {
    const BvhJoint& joint = doc.joints[j];
    p[j] = joint.parent < 0 ? joint.offset : p[joint.parent] + joint.offset;
  }
  return p;
}

}  // namespace strider::motion
