// The check every written take passes: finite values and coordinates a real take can reach.
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "strider/motion/bvh.h"
#include "strider/motion/kinematics.h"

namespace strider::motion {

namespace {

std::string number_text(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string joint_text(const BvhDocument& doc, std::size_t j) {
  if (!doc.joints[j].end_site) return "joint '" + doc.joints[j].name + "'";
  const int parent = doc.joints[j].parent;
  return "the End Site of '" + (parent >= 0 ? doc.joints[std::size_t(parent)].name : "") + "'";
}

}  // namespace

void check_plausible(const BvhDocument& doc, const std::string& what) {
  auto fail = [&](const std::string& message) {
    throw std::runtime_error(what + ": refusing to write " + message +
                             " (the motion diverged or an option is out of range)");
  };
  if (!std::isfinite(doc.frame_time) || doc.frame_time <= 0)
    fail("a frame time of " + number_text(doc.frame_time) + " s");
  auto components = [](const vec3& v) { return std::array<double, 3>{v.x, v.y, v.z}; };
  for (std::size_t j = 0; j < doc.joints.size(); ++j)
    for (double v : components(doc.joints[j].offset)) {
      if (!std::isfinite(v) || std::abs(v) > kMaxCoordinate)
        fail("an OFFSET of " + number_text(v) + " on " + joint_text(doc, j) + " (the limit is " +
             number_text(kMaxCoordinate) + " file units)");
    }
  for (int f = 0; f < doc.frame_count; ++f) {
    const double* row = doc.frame(f);
    for (std::size_t j = 0; j < doc.joints.size(); ++j) {
      const BvhJoint& joint = doc.joints[j];
      for (std::size_t c = 0; c < joint.channels.size(); ++c) {
        const double v = row[joint.first_channel + int(c)];
        const double limit = is_position(joint.channels[c]) ? kMaxCoordinate : kMaxAngleDegrees;
        if (!std::isfinite(v) || std::abs(v) > limit)
          fail(std::string("a ") + to_string(joint.channels[c]) + " of " + number_text(v) + " on " +
               joint_text(doc, j) + " in frame " + std::to_string(f + 1) + " (the limit is " +
               number_text(limit) + ")");
      }
    }
  }
  std::vector<quat> rotations(doc.joints.size());
  std::vector<vec3> positions(doc.joints.size());
  for (int f = 0; f < doc.frame_count; ++f) {
    forward_kinematics_frame(doc, f, rotations.data(), positions.data());
    for (std::size_t j = 0; j < doc.joints.size(); ++j)
      for (double v : components(positions[j]))
        if (!std::isfinite(v) || std::abs(v) > kMaxCoordinate)
          fail("a world position of " + number_text(v) + " for " + joint_text(doc, j) +
               " in frame " + std::to_string(f + 1) + " (the limit is " +
               number_text(kMaxCoordinate) + " file units)");
  }
}

}  // namespace strider::motion
