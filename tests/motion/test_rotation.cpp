#include <catch2/catch.hpp>

#include <random>

#include "strider/motion/rotation.h"

using namespace strider;
using namespace strider::motion;

namespace {
double quat_distance(quat a, quat b) {  // 0 when a and b are the same rotation
  return 1.0 - std::fabs(dot(normalize(a), normalize(b)));
}
double mat_distance(const mat3& a, const mat3& b) {
  double d = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) d = std::max(d, std::fabs(a.m[i][j] - b.m[i][j]));
  return d;
}
}  // namespace

TEST_CASE("axis rotations turn counter-clockwise, column vectors", "[rotation]") {
  const vec3 x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  const double h = kPi / 2;
  auto close = [](vec3 a, vec3 b) { return length(a - b) < 1e-12; };
  CHECK(close(rotate(quat_from_axis(2, h), x), y));  // Z: x -> y
  CHECK(close(rotate(quat_from_axis(0, h), y), z));  // X: y -> z
  CHECK(close(rotate(quat_from_axis(1, h), z), x));  // Y: z -> x
  CHECK(close(mat3_from_axis(2, h) * x, y));
  CHECK(close(mat3_from_axis(0, h) * y, z));
  CHECK(close(mat3_from_axis(1, h) * z, x));
}

TEST_CASE("Euler order composes intrinsically in listed order", "[rotation]") {
  // ZYX with (90, 90, 0) degrees: R = Rz(90) Ry(90). Rz(90)*Ry(90)*x = Rz(90)*(0,0,-1) = (0,0,-1).
  const quat q = quat_from_euler(EulerOrder::ZYX, {kPi / 2, kPi / 2, 0});
  const vec3 v = rotate(q, {1, 0, 0});
  CHECK(v.x == Approx(0).margin(1e-12));
  CHECK(v.y == Approx(0).margin(1e-12));
  CHECK(v.z == Approx(-1).margin(1e-12));
  // And XYZ with (0, 90, 90): R = Ry(90) Rz(90); Rz(90)*x = y; Ry(90)*y = y.
  const vec3 w = rotate(quat_from_euler(EulerOrder::XYZ, {0, kPi / 2, kPi / 2}), {1, 0, 0});
  CHECK(w.y == Approx(1).margin(1e-12));
}

TEST_CASE("Euler <-> quaternion <-> matrix round trips in all six orders", "[rotation]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> a(-kPi, kPi), b(-kPi / 2 + 1e-3, kPi / 2 - 1e-3);
  for (EulerOrder order : kAllEulerOrders) {
    CAPTURE(to_string(order));
    for (int i = 0; i < 500; ++i) {
      const std::array<double, 3> e{a(rng), b(rng), a(rng)};
      const quat q = quat_from_euler(order, e);
      const mat3 m = mat3_from_euler(order, e);
      REQUIRE(mat_distance(mat3_from_quat(q), m) < 1e-12);
      REQUIRE(quat_distance(quat_from_mat3(m), q) < 1e-14);
      const auto back = euler_from_quat(order, q);
      for (int k = 0; k < 3; ++k) REQUIRE(back[k] == Approx(e[k]).margin(1e-9));
      REQUIRE(mat_distance(mat3_from_euler(order, euler_from_mat3(order, m)), m) < 1e-12);
    }
  }
}

TEST_CASE("gimbal lock still yields the same rotation", "[rotation]") {
  for (EulerOrder order : kAllEulerOrders) {
    CAPTURE(to_string(order));
    for (double middle : {kPi / 2, -kPi / 2}) {
      const std::array<double, 3> e{0.3, middle, -0.7};
      const mat3 m = mat3_from_euler(order, e);
      REQUIRE(mat_distance(mat3_from_euler(order, euler_from_mat3(order, m)), m) < 1e-9);
    }
  }
}

TEST_CASE("euler_from_quat_near picks the equivalent triple closest to the previous one",
          "[rotation]") {
  for (EulerOrder order : kAllEulerOrders) {
    // Angles beyond +-180 as animation curves have them; the nearest solution must give them back.
    const std::array<double, 3> e{deg_to_rad(350), deg_to_rad(20), deg_to_rad(-200)};
    const quat q = quat_from_euler(order, e);
    const auto near =
        euler_from_quat_near(order, q, {deg_to_rad(349), deg_to_rad(21), deg_to_rad(-199)});
    for (int k = 0; k < 3; ++k) CHECK(near[k] == Approx(e[k]).margin(1e-9));
    // The second branch (a0 + pi, pi - a1, a2 + pi) is the same rotation.
    const std::array<double, 3> other{e[0] + kPi, kPi - e[1], e[2] + kPi};
    CHECK(quat_distance(quat_from_euler(order, other), q) < 1e-14);
    const auto near_other = euler_from_quat_near(order, q, other);
    for (int k = 0; k < 3; ++k) CHECK(near_other[k] == Approx(other[k]).margin(1e-9));
  }
}

TEST_CASE("slerp interpolates along the short arc at constant speed", "[rotation]") {
  const quat a = quat_from_axis(1, 0.2), b = quat_from_axis(1, 1.4);
  CHECK(angle_of(conjugate(a) * slerp(a, b, 0.25)) == Approx(0.3).epsilon(1e-12));
  CHECK(quat_distance(slerp(a, b, 0), a) < 1e-15);
  CHECK(quat_distance(slerp(a, b, 1), b) < 1e-15);
  // b and -b are the same rotation: slerp must not go the long way round.
  const quat nb{-b.w, -b.x, -b.y, -b.z};
  CHECK(quat_distance(slerp(a, nb, 0.5), quat_from_axis(1, 0.8)) < 1e-14);
}
