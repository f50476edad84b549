#pragma once
// Small rotation value types and free functions: vec3, quat, mat3, Euler angles.
//
// Conventions, in one place (every other file follows them):
// - Right-handed coordinates; BVH files here are Y up.
// - Matrices act on column vectors: v' = M * v. Rotation about an axis by a positive angle
//   turns counter-clockwise when looking down the axis towards the origin.
// - quat is (w, x, y, z), unit length for rotations; q * r applies r first, then q.
// - Euler angles are in RADIANS in this header (BVH stores degrees; the bvh layer converts).
//   An EulerOrder names the axes in the order the BVH CHANNELS line lists them, e.g. ZYX for
//   "Zrotation Yrotation Xrotation", and means intrinsic rotations composed in that order:
//   R = R_Z(a0) * R_Y(a1) * R_X(a2), where angles[k] belongs to the k-th listed axis.
// - Euler solutions of a rotation are not unique; euler_from_quat picks angles in
//   (-pi, pi] x [-pi/2, pi/2] x (-pi, pi], and euler_from_quat_near picks the equivalent
//   angle triple closest to a previous one (for continuous curves).
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace strider::motion {

struct vec3 {
  double x = 0, y = 0, z = 0;
};

inline vec3 operator+(vec3 a, vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline vec3 operator-(vec3 a, vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline vec3 operator-(vec3 a) { return {-a.x, -a.y, -a.z}; }
inline vec3 operator*(vec3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
inline vec3 operator*(double s, vec3 a) { return a * s; }
inline double dot(vec3 a, vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline vec3 cross(vec3 a, vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double length(vec3 a) { return std::sqrt(dot(a, a)); }
inline vec3 lerp(vec3 a, vec3 b, double t) { return a + (b - a) * t; }
// Component by index: 0 = x, 1 = y, 2 = z.
inline double& at(vec3& v, int axis) { return axis == 0 ? v.x : (axis == 1 ? v.y : v.z); }
inline double at(const vec3& v, int axis) { return axis == 0 ? v.x : (axis == 1 ? v.y : v.z); }

struct quat {
  double w = 1, x = 0, y = 0, z = 0;
};

inline quat operator*(quat a, quat b) {
  return {
      a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
      a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
inline quat conjugate(quat q) { return {q.w, -q.x, -q.y, -q.z}; }
inline double dot(quat a, quat b) { return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z; }
quat normalize(quat q);
// Rotation of `angle` radians about the unit axis 0 = X, 1 = Y, 2 = Z.
quat quat_from_axis(int axis, double angle);
// q applied to v (q must be unit).
vec3 rotate(quat q, vec3 v);
// Spherical interpolation along the shorter arc; t = 0 gives a, t = 1 gives b (up to sign).
quat slerp(quat a, quat b, double t);
// Angle of the rotation q, in [0, pi].
double angle_of(quat q);

// Row-major 3x3 matrix: m[row][col].
struct mat3 {
  std::array<std::array<double, 3>, 3> m{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
};
mat3 operator*(const mat3& a, const mat3& b);
vec3 operator*(const mat3& a, vec3 v);
mat3 transpose(const mat3& a);
mat3 mat3_from_quat(quat q);
// q from a proper rotation matrix (Shepperd's method; numerically stable for any angle).
quat quat_from_mat3(const mat3& r);
mat3 mat3_from_axis(int axis, double angle);

// The six Tait-Bryan orders, named by the axes as listed (see the header comment).
enum class EulerOrder : std::uint8_t { XYZ, XZY, YXZ, YZX, ZXY, ZYX };
inline constexpr std::array<EulerOrder, 6> kAllEulerOrders = {EulerOrder::XYZ, EulerOrder::XZY,
                                                              EulerOrder::YXZ, EulerOrder::YZX,
                                                              EulerOrder::ZXY, EulerOrder::ZYX};
// Axis indices (0 = X, 1 = Y, 2 = Z) of the order, first listed first.
std::array<int, 3> axes_of(EulerOrder order);
// The order whose axes are a0, a1, a2 (must be a permutation of 0, 1, 2).
EulerOrder euler_order_from_axes(int a0, int a1, int a2);
const char* to_string(EulerOrder order);

quat quat_from_euler(EulerOrder order, std::array<double, 3> angles);
mat3 mat3_from_euler(EulerOrder order, std::array<double, 3> angles);
std::array<double, 3> euler_from_mat3(EulerOrder order, const mat3& r);
std::array<double, 3> euler_from_quat(EulerOrder order, quat q);
// The Euler triple for q closest (in summed absolute difference) to `previous`, choosing among
// both solution branches and all 2*pi shifts of each angle.
std::array<double, 3> euler_from_quat_near(EulerOrder order, quat q,
                                           const std::array<double, 3>& previous);

inline constexpr double kPi = 3.14159265358979323846;

// The smallest rotation taking direction a onto direction b (neither needs unit length; the
// identity when either is shorter than 1e-12, a half turn about an axis orthogonal to a when
// they are opposite).
quat rotation_between(vec3 a, vec3 b);

// The proper rotation R minimising sum |R a_i - b_i|^2 (Kabsch). With `identity_pull` > 0 the
// fit is pulled that share of sum |a_i| |b_i| towards the identity: when the a_i are (nearly)
// collinear, as when some children sit at the joint itself, the turn about their common line is
// left where it was instead of being picked by rounding noise.
quat best_fit_rotation(const std::vector<vec3>& a, const std::vector<vec3>& b,
                       double identity_pull = 0);

// v turned by `yaw` radians about +Y (right-handed: +Z goes towards +X for a positive yaw).
// The features' heading convention: turn(yaw_t, p) is p seen from a frame facing +Z.
inline vec3 turn(double yaw, vec3 v) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * v.x + s * v.z, v.y, -s * v.x + c * v.z};
}
inline double deg_to_rad(double d) { return d * (kPi / 180.0); }
inline double rad_to_deg(double r) { return r * (180.0 / kPi); }

}  // namespace strider::motion
