#pragma once
// Rest-pose edits for tests: the same world motion under another rest pose.
#include <cmath>
#include <vector>

#include "strider/motion/kinematics.h"

namespace strider::test {

using namespace strider::motion;

// Turns the rest pose below joint j by `a` (in j's frame) without changing the motion: the
// offsets of j's children turn by a, j's rotation becomes Q a^-1 and each child's a Q.
inline void turn_rest_below(BvhDocument& doc, int j, quat a) {
  const quat ai = conjugate(a);
  std::vector<int> kids;
  for (std::size_t k = 0; k < doc.joints.size(); ++k)
    if (doc.joints[k].parent == j) kids.push_back(int(k));
  const BvhDocument before = doc;
  for (int k : kids)
    doc.joints[std::size_t(k)].offset = rotate(a, doc.joints[std::size_t(k)].offset);
  for (int f = 0; f < doc.frame_count; ++f) {
    const Transform tj = local_transform(before.joints[std::size_t(j)], before.frame(f));
    set_local_rotation(doc.joints[std::size_t(j)], doc.frame(f), tj.rotation * ai,
                       f > 0 ? doc.frame(f - 1) : before.frame(f));
    for (int k : kids) {
      const BvhJoint& kj = before.joints[std::size_t(k)];
      if (kj.end_site) continue;
      const Transform tk = local_transform(kj, before.frame(f));
      set_local_translation(doc.joints[std::size_t(k)], doc.frame(f), rotate(a, tk.translation));
      set_local_rotation(doc.joints[std::size_t(k)], doc.frame(f), a * tk.rotation,
                         f > 0 ? doc.frame(f - 1) : before.frame(f));
    }
  }
}

inline quat axis_angle(vec3 axis, double angle) {
  const double l = length(axis);
  const vec3 u = axis * (1.0 / l);
  const double s = std::sin(angle / 2);
  return {std::cos(angle / 2), u.x * s, u.y * s, u.z * s};
}

}  // namespace strider::test
