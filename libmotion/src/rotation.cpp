#include "strider/motion/rotation.h"

#include <Eigen/Dense>

#include <algorithm>

namespace strider::motion {

quat normalize(quat q) {
  const double n = std::sqrt(dot(q, q));
  if (n == 0.0) return {};
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}

quat quat_from_axis(int axis, double angle) {
  const double s = std::sin(0.5 * angle), c = std::cos(0.5 * angle);
  quat q{c, 0, 0, 0};
  if (axis == 0)
    q.x = s;
  else if (axis == 1)
    q.y = s;
  else
    q.z = s;
  return q;
}

vec3 rotate(quat q, vec3 v) {
  // v + 2w(u x v) + 2 u x (u x v), with u the vector part.
  const vec3 u{q.x, q.y, q.z};
  const vec3 t = cross(u, v) * 2.0;
  return v + t * q.w + cross(u, t);
}

quat slerp(quat a, quat b, double t) {
  double d = dot(a, b);
  if (d < 0) {
    b = {-b.w, -b.x, -b.y, -b.z};
    d = -d;
  }
  if (d > 0.9995) {
    // Nearly parallel: normalised lerp is accurate and avoids dividing by sin(~0).
    return normalize({a.w + (b.w - a.w) * t, a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t,
                      a.z + (b.z - a.z) * t});
  }
  const double theta = std::acos(std::clamp(d, -1.0, 1.0));
  const double s = std::sin(theta);
  const double wa = std::sin((1 - t) * theta) / s, wb = std::sin(t * theta) / s;
  return {wa * a.w + wb * b.w, wa * a.x + wb * b.x, wa * a.y + wb * b.y, wa * a.z + wb * b.z};
}

double angle_of(quat q) {
  const double v = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
  return 2.0 * std::atan2(v, std::fabs(q.w));
}

mat3 operator*(const mat3& a, const mat3& b) {
  mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      r.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j] + a.m[i][2] * b.m[2][j];
  return r;
}

vec3 operator*(const mat3& a, vec3 v) {
  return {a.m[0][0] * v.x + a.m[0][1] * v.y + a.m[0][2] * v.z,
          a.m[1][0] * v.x + a.m[1][1] * v.y + a.m[1][2] * v.z,
          a.m[2][0] * v.x + a.m[2][1] * v.y + a.m[2][2] * v.z};
}

mat3 transpose(const mat3& a) {
  mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.m[i][j] = a.m[j][i];
  return r;
}

mat3 mat3_from_quat(quat q) {
  const double w = q.w, x = q.x, y = q.y, z = q.z;
  mat3 r;
  r.m = {{{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
          {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
          {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}}};
  return r;
}

quat quat_from_mat3(const mat3& r) {
  const auto& m = r.m;
  const double tr = m[0][0] + m[1][1] + m[2][2];
  quat q;
  if (tr > 0) {
    const double s = std::sqrt(tr + 1.0) * 2;
    q = {0.25 * s, (m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s};
  } else if (m[0][0] > m[1][1] && m[0][0] > m[2][2]) {
    const double s = std::sqrt(1.0 + m[0][0] - m[1][1] - m[2][2]) * 2;
    q = {(m[2][1] - m[1][2]) / s, 0.25 * s, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s};
  } else if (m[1][1] > m[2][2]) {
    const double s = std::sqrt(1.0 + m[1][1] - m[0][0] - m[2][2]) * 2;
    q = {(m[0][2] - m[2][0]) / s, (m[0][1] + m[1][0]) / s, 0.25 * s, (m[1][2] + m[2][1]) / s};
  } else {
    const double s = std::sqrt(1.0 + m[2][2] - m[0][0] - m[1][1]) * 2;
    q = {(m[1][0] - m[0][1]) / s, (m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, 0.25 * s};
  }
  return normalize(q);
}

mat3 mat3_from_axis(int axis, double angle) {
  const double s = std::sin(angle), c = std::cos(angle);
  mat3 r;
  const int a = (axis + 1) % 3, b = (axis + 2) % 3;
  r.m[a][a] = c;
  r.m[a][b] = -s;
  r.m[b][a] = s;
  r.m[b][b] = c;
  return r;
}

std::array<int, 3> axes_of(EulerOrder order) {
  switch (order) {
    case EulerOrder::XYZ:
      return {0, 1, 2};
    case EulerOrder::XZY:
      return {0, 2, 1};
    case EulerOrder::YXZ:
      return {1, 0, 2};
    case EulerOrder::YZX:
      return {1, 2, 0};
    case EulerOrder::ZXY:
      return {2, 0, 1};
    case EulerOrder::ZYX:
      return {2, 1, 0};
  }
  return {0, 1, 2};
}

EulerOrder euler_order_from_axes(int a0, int a1, int a2) {
  for (EulerOrder o : kAllEulerOrders) {
    const auto a = axes_of(o);
    if (a[0] == a0 && a[1] == a1 && a[2] == a2) return o;
  }
  return EulerOrder::XYZ;
}

const char* to_string(EulerOrder order) {
  switch (order) {
    case EulerOrder::XYZ:
      return "XYZ";
    case EulerOrder::XZY:
      return "XZY";
    case EulerOrder::YXZ:
      return "YXZ";
    case EulerOrder::YZX:
      return "YZX";
    case EulerOrder::ZXY:
      return "ZXY";
    case EulerOrder::ZYX:
      return "ZYX";
  }
  return "?";
}

quat quat_from_euler(EulerOrder order, std::array<double, 3> angles) {
  const auto a = axes_of(order);
  return quat_from_axis(a[0], angles[0]) * quat_from_axis(a[1], angles[1]) *
         quat_from_axis(a[2], angles[2]);
}

mat3 mat3_from_euler(EulerOrder order, std::array<double, 3> angles) {
  const auto a = axes_of(order);
  return mat3_from_axis(a[0], angles[0]) * mat3_from_axis(a[1], angles[1]) *
         mat3_from_axis(a[2], angles[2]);
}

std::array<double, 3> euler_from_mat3(EulerOrder order, const mat3& r) {
  const auto [i, j, k] = axes_of(order);
  const auto& m = r.m;
  // Cyclic orders (XYZ, YZX, ZXY) and the others differ only by this sign.
  const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  const double sin_b = std::clamp(s * m[i][k], -1.0, 1.0);
  const double cos_b = std::hypot(m[i][i], m[i][j]);
  const double b = std::atan2(sin_b, cos_b);
  if (cos_b > 1e-12) {
    return {std::atan2(-s * m[j][k], m[k][k]), b, std::atan2(-s * m[i][j], m[i][i])};
  }
  // Gimbal lock: only a0 +/- a2 is defined; put it all in a0.
  const mat3 first = r * transpose(mat3_from_axis(j, b));
  return {std::atan2(s * first.m[k][j], first.m[j][j]), b, 0.0};
}

std::array<double, 3> euler_from_quat(EulerOrder order, quat q) {
  return euler_from_mat3(order, mat3_from_quat(normalize(q)));
}

namespace {
double wrap_near(double angle, double target) {
  const double two_pi = 2.0 * kPi;
  return angle + two_pi * std::round((target - angle) / two_pi);
}
}  // namespace

std::array<double, 3> euler_from_quat_near(EulerOrder order, quat q,
                                           const std::array<double, 3>& previous) {
  const auto a = euler_from_quat(order, q);
  const std::array<std::array<double, 3>, 2> branches = {
      a, std::array<double, 3>{a[0] + kPi, kPi - a[1], a[2] + kPi}};
  std::array<double, 3> best{};
  double best_cost = 1e300;
  for (const auto& branch : branches) {
    std::array<double, 3> c{};
    double cost = 0;
    for (int n = 0; n < 3; ++n) {
      c[n] = wrap_near(branch[n], previous[n]);
      cost += std::fabs(c[n] - previous[n]);
    }
    if (cost < best_cost) {
      best_cost = cost;
      best = c;
    }
  }
  return best;
}

quat rotation_between(vec3 a, vec3 b) {
  const double na = length(a), nb = length(b);
  if (na < 1e-12 || nb < 1e-12) return {};
  a = a * (1 / na);
  b = b * (1 / nb);
  const double c = dot(a, b);
  if (c < -1 + 1e-12) {
    vec3 axis = std::abs(a.x) < 0.9 ? cross(a, {1, 0, 0}) : cross(a, {0, 1, 0});
    axis = axis * (1 / length(axis));
    return {0, axis.x, axis.y, axis.z};
  }
  const vec3 v = cross(a, b);
  return normalize({1 + c, v.x, v.y, v.z});
}

quat best_fit_rotation(const std::vector<vec3>& a, const std::vector<vec3>& b,
                       double identity_pull) {
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  double scale = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    h += Eigen::Vector3d(a[i].x, a[i].y, a[i].z) *
         Eigen::Vector3d(b[i].x, b[i].y, b[i].z).transpose();
    scale += length(a[i]) * length(b[i]);
  }
  if (identity_pull > 0) h += identity_pull * scale * Eigen::Matrix3d::Identity();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
  const Eigen::Matrix3d r = svd.matrixV() * d * svd.matrixU().transpose();
  mat3 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m.m[std::size_t(i)][std::size_t(j)] = r(i, j);
  return quat_from_mat3(m);
}

}  // namespace strider::motion
