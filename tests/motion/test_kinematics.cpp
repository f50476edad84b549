#include <catch2/catch.hpp>

#include "strider/motion/kinematics.h"
#include "support/test_data.h"

using namespace strider;
using namespace strider::motion;

namespace {

void check_close(vec3 got, vec3 want, double tol = 1e-9) {
  CAPTURE(got.x, got.y, got.z, want.x, want.y, want.z);
  CHECK(length(got - want) < tol);
}

std::string chain_bvh(const std::string& child_channels, const std::string& child_offset,
                      const std::string& row) {
  return "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n"
         "  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
         "  JOINT Child\n  {\n    OFFSET " +
         child_offset + "\n    CHANNELS " + child_channels +
         "\n    End Site\n    {\n      OFFSET 0 5 0\n    }\n  }\n}\n"
         "MOTION\nFrames: 1\nFrame Time: 0.1\n" +
         row + "\n";
}

}  // namespace

TEST_CASE("FK of a two-joint chain, computed by hand", "[fk]") {
  // Root at (1,2,3) turned 90 deg about Z; child 10 up, turned 90 deg about X.
  const auto doc = parse_bvh(
      chain_bvh("3 Zrotation Xrotation Yrotation", "0 10 0", "1 2 3 90 0 0   0 90 0"), "chain");
  const auto w = forward_kinematics(doc);
  REQUIRE(w.nodes == 3);
  check_close(w.positions_at(0)[0], {1, 2, 3});
  check_close(w.positions_at(0)[1], {-9, 2, 3});  // Rz(90) (0,10,0) = (-10,0,0)
  check_close(w.positions_at(0)[2], {-9, 2, 8});  // Rz(90) Rx(90) (0,5,0) = Rz(90) (0,0,5)
}

TEST_CASE("FK composes every rotation order as listed", "[fk]") {
  // Child rotated 90 deg about each of its three axes; the End Site offset (0,5,0) is replaced by
  // a child offset of x = (1,0,0) through a second joint so that we can read R * x directly.
  struct Case {
    const char* channels;
    vec3 want;  // R_a(90) R_b(90) R_c(90) (1,0,0), worked out by hand
  };
  const Case cases[] = {
      {"Xrotation Yrotation Zrotation", {0, 0, 1}},  {"Xrotation Zrotation Yrotation", {0, 1, 0}},
      {"Yrotation Xrotation Zrotation", {1, 0, 0}},  {"Yrotation Zrotation Xrotation", {0, 1, 0}},
      {"Zrotation Xrotation Yrotation", {-1, 0, 0}}, {"Zrotation Yrotation Xrotation", {0, 0, -1}}};
  for (const auto& c : cases) {
    CAPTURE(c.channels);
    const std::string text = "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 3 " +
                             std::string(c.channels) +
                             "\n JOINT B\n {\n  OFFSET 1 0 0\n  CHANNELS 0\n }\n}\nMOTION\nFrames: "
                             "1\nFrame Time: 1\n90 90 90\n";
    const auto w = forward_kinematics(parse_bvh(text, "orders"));
    check_close(w.positions_at(0)[1], c.want);
  }
}

TEST_CASE("position channels replace the OFFSET components they name", "[fk]") {
  // Bandai style: six channels on a non-root joint, values equal to a different offset.
  const auto six =
      parse_bvh(chain_bvh("6 Xposition Yposition Zposition Zrotation Xrotation Yrotation", "5 5 5",
                          "0 0 0 0 0 0  1 0 0 0 0 0"),
                "six");
  check_close(forward_kinematics(six).positions_at(0)[1], {1, 0, 0});
  // Only Yposition: x and z stay those of the OFFSET.
  const auto one = parse_bvh(chain_bvh("1 Yposition", "5 5 5", "0 0 0 0 0 0  -2"), "one");
  check_close(forward_kinematics(one).positions_at(0)[1], {5, -2, 5});
  check_close(forward_kinematics(one).positions_at(0)[2], {5, 3, 5});  // End Site follows
}

TEST_CASE("rest pose sums OFFSETs", "[fk]") {
  const auto doc = parse_bvh(
      chain_bvh("3 Zrotation Xrotation Yrotation", "0 10 0", "1 2 3 90 0 0 0 90 0"), "rest");
  const auto rest = rest_positions(doc);
  check_close(rest[1], {0, 10, 0});
  check_close(rest[2], {0, 15, 0});
}

TEST_CASE("FK of real takes matches an independent matrix implementation", "[fk][data]") {
  for (const char* name : {"cmu_131_01.bvh", "dataset-2_walk_normal_013.bvh"}) {
    CAPTURE(name);
    const auto doc = read_bvh_file(test::golden(name).string());
    const auto w = forward_kinematics(doc);
    std::vector<mat3> rot(doc.joints.size());
    std::vector<vec3> pos(doc.joints.size());
    double worst = 0;
    for (int f = 0; f < doc.frame_count; f += 7) {
      const double* row = doc.frame(f);
      for (std::size_t j = 0; j < doc.joints.size(); ++j) {
        const BvhJoint& joint = doc.joints[j];
        mat3 r;
        vec3 t = joint.offset;
        for (std::size_t c = 0; c < joint.channels.size(); ++c) {
          const double v = row[joint.first_channel + c];
          if (is_position(joint.channels[c]))
            at(t, axis_of(joint.channels[c])) = v;
          else
            r = r * mat3_from_axis(axis_of(joint.channels[c]), deg_to_rad(v));
        }
        if (joint.parent < 0) {
          rot[j] = r;
          pos[j] = t;
        } else {
          rot[j] = rot[joint.parent] * r;
          pos[j] = pos[joint.parent] + rot[joint.parent] * t;
        }
        worst = std::max(worst, length(pos[j] - w.positions_at(f)[j]));
        worst = std::max(worst, length(mat3_from_quat(w.rotations_at(f)[j]) * vec3{1, 2, 3} -
                                       rot[j] * vec3{1, 2, 3}));
      }
    }
    CHECK(worst < 1e-9);
  }
}
