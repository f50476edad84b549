#include "strider/motion/retarget.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "strider/motion/edit.h"
#include "strider/motion/kinematics.h"
#include "unfused.h"

namespace strider::motion {

namespace {

using B = HumanBone;
// Where each bone points: the next mapped bone along its chain.
std::vector<B> next_bones(B b) {
  switch (b) {
    case B::Spine:
      return {B::Chest, B::UpperChest, B::Neck, B::Head};
    case B::Chest:
      return {B::UpperChest, B::Neck, B::Head};
    case B::UpperChest:
      return {B::Neck, B::Head};
    case B::Neck:
      return {B::Head};
    case B::LeftShoulder:
      return {B::LeftUpperArm};
    case B::LeftUpperArm:
      return {B::LeftLowerArm};
    case B::LeftLowerArm:
      return {B::LeftHand};
    case B::RightShoulder:
      return {B::RightUpperArm};
    case B::RightUpperArm:
      return {B::RightLowerArm};
    case B::RightLowerArm:
      return {B::RightHand};
    case B::LeftUpperLeg:
      return {B::LeftLowerLeg};
    case B::LeftLowerLeg:
      return {B::LeftFoot};
    case B::LeftFoot:
      return {B::LeftToes};
    case B::RightUpperLeg:
      return {B::RightLowerLeg};
    case B::RightLowerLeg:
      return {B::RightFoot};
    case B::RightFoot:
      return {B::RightToes};
    default:
      return {};
  }
}

// Two-bone IK: the turns su (of the upper bone, about the hip h) and sl (of the lower bone,
// after su) that put the end a on the goal, or as near as the bones reach, with the knee kn
// kept on its side of the hip-goal line. False when nothing needs to or can be turned.
bool two_bone(vec3 h, vec3 kn, vec3 a, vec3 goal, quat& su, quat& sl) {
  const double la = length(kn - h), lb = length(a - kn);
  const vec3 d = goal - h;
  const double reach = length(d);
  if (la == 0 || lb == 0 || reach == 0 || length(goal - a) < 1e-12 * (la + lb)) return false;
  const double l = std::clamp(reach, std::fabs(la - lb) + 1e-9 * (la + lb), (la + lb) * (1 - 1e-9));
  const vec3 u = d * (1 / reach);
  vec3 pole = (kn - h) - u * dot(kn - h, u);
  if (length(pole) < 1e-9 * la) pole = (a - h) - u * dot(a - h, u);
  if (length(pole) < 1e-9 * la) return false;
  pole = pole * (1 / length(pole));
  const double x = (la * la - lb * lb + l * l) / (2 * l);
  const double y = std::sqrt(std::max(la * la - x * x, 0.0));
  const vec3 knee = h + u * x + pole * y;
  su = rotation_between(kn - h, knee - h);
  sl = rotation_between(rotate(su, a - kn), h + u * l - knee);
  return true;
}

// A rotation with columns e1 = a, e2 = b made orthogonal to a, e3 = e1 x e2; false if b is
// (nearly) parallel to a.
bool frame_of(vec3 a, vec3 b, mat3& f) {
  const vec3 e1 = a * (1 / length(a));
  vec3 e2 = b - e1 * dot(e1, b);
  if (length(e2) < 1e-6 * length(b)) return false;
  e2 = e2 * (1 / length(e2));
  const vec3 e3 = cross(e1, e2);
  for (int r = 0; r < 3; ++r) {
    f.m[std::size_t(r)][0] = at(e1, r);
    f.m[std::size_t(r)][1] = at(e2, r);
    f.m[std::size_t(r)][2] = at(e3, r);
  }
  return true;
}

// The rest alignment of one bone: the turn taking the target's rest bone direction `dt` onto
// the source's `ds`, and the body axis least parallel to the bone (up the spine or across the
// shoulders, `t_axes` and `s_axes`) onto its counterpart; the smallest turn of dt onto ds
// where the axes do not fix it.
quat rest_turn(vec3 dt, vec3 ds, const std::array<vec3, 2>& t_axes,
               const std::array<vec3, 2>& s_axes) {
  auto parallel = [&](vec3 v) { return std::fabs(dot(dt, v)) / (length(dt) * length(v) + 1e-300); };
  const int k = parallel(t_axes[0]) < parallel(t_axes[1]) ? 0 : 1;
  mat3 ft, fs;
  if (!frame_of(dt, t_axes[std::size_t(k)], ft) || !frame_of(ds, s_axes[std::size_t(k)], fs))
    return rotation_between(dt, ds);
  return quat_from_mat3(fs * transpose(ft));
}

double leg_length(const BvhDocument& doc, const std::array<int, kHumanBoneCount>& j,
                  const std::vector<vec3>& rest) {
  auto path = [&](B from, B to) {
    double l = 0;
    const int top = j[std::size_t(from)];
    for (int k = j[std::size_t(to)]; k >= 0 && k != top; k = doc.joints[std::size_t(k)].parent)
      l += length(rest[std::size_t(k)] - rest[std::size_t(doc.joints[std::size_t(k)].parent)]);
    return l;
  };
  return 0.5 * (path(B::LeftUpperLeg, B::LeftFoot) + path(B::RightUpperLeg, B::RightFoot));
}

// Source file coordinates -> target file coordinates (rotation m, lengths times k), and the
// lengths below which a rest bone counts as none (eps_t, eps_s: file units).
struct Coordinates {
  quat m, mi;
  double k = 1, eps_t = 0, eps_s = 0;
};

Coordinates coordinates_of(const BvhDocument& source, const std::array<int, kHumanBoneCount>& sj,
                           const std::vector<vec3>& rs, const BvhDocument& target,
                           const std::array<int, kHumanBoneCount>& tj, const std::vector<vec3>& rt,
                           RetargetResult& result) {
  Coordinates c;
  c.m = unfused_product(conjugate(up_axis_rotation(result.target.up, {1, 1})),
                        up_axis_rotation(result.source.up, {1, 1}));
  c.mi = conjugate(c.m);
  const double ls = leg_length(source, sj, rs) * result.source.metres_per_unit;
  const double lt = leg_length(target, tj, rt) * result.target.metres_per_unit;
  result.leg_ratio = ls > 0 ? lt / ls : 1;
  c.k = result.leg_ratio * result.source.metres_per_unit / result.target.metres_per_unit;
  c.eps_t = 1e-9 * (lt / result.target.metres_per_unit + 1e-300);
  c.eps_s = 1e-9 * (ls / result.source.metres_per_unit + 1e-300);
  return c;
}

// Each rest pose's own body axes (up the spine, across the shoulders), so that the rest
// alignment also fixes the turn about the bone (Bandai's rest lies along +x).
std::array<vec3, 2> body_axes(const std::array<int, kHumanBoneCount>& j,
                              const std::vector<vec3>& rest, quat turn) {
  auto at_bone = [&](B b) { return rest[std::size_t(j[std::size_t(b)])]; };
  std::array<vec3, 2> a = {at_bone(B::Head) - at_bone(B::Hips),
                           at_bone(B::LeftUpperArm) - at_bone(B::RightUpperArm)};
  if (length(cross(a[0], a[1])) < 1e-6 * length(a[0]) * length(a[1]))
    a[1] = at_bone(B::LeftUpperLeg) - at_bone(B::RightUpperLeg);
  return std::array<vec3, 2>{rotate(turn, a[0]), rotate(turn, a[1])};
}

// What retarget() works out once, before the frames.
struct Plan {
  std::array<int, kHumanBoneCount> sj{}, tj{};  // the mapped nodes of each side
  Coordinates to_target;
  // Per target joint: the bone it is, the next bone it points at (or -1), and the rest
  // alignment (target rest direction onto the source rest direction, target coordinates).
  std::vector<int> bone_of, next_of;
  std::vector<quat> align;
  int t_hips = -1, s_hips = -1;
  std::vector<std::pair<int, int>> hip_points;  // (target node, source node) the Hips fit
  int carrier = -1;                             // the joint that carries the hips' position
  std::vector<int> match;  // per target joint, the source joint it turns as (-1: none)
  std::vector<std::array<int, 4>> legs;  // target upper leg, lower leg and foot, source foot
};

// Plan::bone_of, next_of and align.
void align_bones(const Plan& plan, const std::vector<vec3>& rs, const BvhDocument& target,
                 const std::vector<vec3>& rt, std::vector<int>& bone_of, std::vector<int>& next_of,
                 std::vector<quat>& align) {
  const auto& sj = plan.sj;
  const auto& tj = plan.tj;
  const quat m = plan.to_target.m;
  const auto t_axes = body_axes(tj, rt, quat{}), s_axes = body_axes(sj, rs, m);
  const int n = static_cast<int>(target.joints.size());
  bone_of.assign(std::size_t(n), -1);
  next_of.assign(std::size_t(n), -1);
  align.assign(static_cast<std::size_t>(n), quat{});
  for (int b = 0; b < kHumanBoneCount; ++b) {
    const int t = tj[std::size_t(b)];
    if (t < 0 || sj[std::size_t(b)] < 0) continue;
    bone_of[std::size_t(t)] = b;
    for (B c : next_bones(static_cast<B>(b))) {
      const int tc = tj[std::size_t(c)], sc = sj[std::size_t(c)];
      if (tc < 0 || sc < 0) continue;
      const vec3 dt = rt[std::size_t(tc)] - rt[std::size_t(t)];
      const vec3 ds = rs[std::size_t(sc)] - rs[std::size_t(sj[std::size_t(b)])];
      if (length(dt) <= plan.to_target.eps_t || length(ds) <= plan.to_target.eps_s) continue;
      next_of[std::size_t(t)] = static_cast<int>(c);
      align[std::size_t(t)] = rest_turn(dt, rotate(m, ds), t_axes, s_axes);
      break;
    }
  }
  // Bones without a next bone keep their parent bone's alignment.
  for (int t = 0; t < n; ++t)
    if (bone_of[std::size_t(t)] >= 0 && next_of[std::size_t(t)] < 0)
      for (int p = target.joints[std::size_t(t)].parent; p >= 0;
           p = target.joints[std::size_t(p)].parent)
        if (bone_of[std::size_t(p)] >= 0) {
          align[std::size_t(t)] = align[std::size_t(p)];
          break;
        }
}

// The Hips: fitted to both hip sockets and the first spine bone away from the hips.
std::vector<std::pair<int, int>> hip_points_of(const Plan& plan, const std::vector<vec3>& rs,
                                               const std::vector<vec3>& rt) {
  const auto& sj = plan.sj;
  const auto& tj = plan.tj;
  std::vector<std::pair<int, int>> hip_points;  // (target node, source node)
  for (B b : {B::LeftUpperLeg, B::RightUpperLeg})
    hip_points.push_back({tj[std::size_t(b)], sj[std::size_t(b)]});
  for (B b : {B::Spine, B::Chest, B::UpperChest, B::Neck, B::Head}) {
    const int t = tj[std::size_t(b)], s = sj[std::size_t(b)];
    if (t >= 0 && s >= 0 &&
        length(rt[std::size_t(t)] - rt[std::size_t(plan.t_hips)]) > plan.to_target.eps_t &&
        length(rs[std::size_t(s)] - rs[std::size_t(plan.s_hips)]) > plan.to_target.eps_s) {
      hip_points.push_back({t, s});
      break;
    }
  }
  return hip_points;
}

// The joint that carries the hips' position: the Hips, or the nearest ancestor with position
// channels.
int hips_carrier(const BvhDocument& target, int t_hips, const std::string& target_name) {
  auto has_positions = [&](int j) {
    for (Channel c : target.joints[std::size_t(j)].channels)
      if (is_position(c)) return true;
    return false;
  };
  int carrier = t_hips;
  while (carrier >= 0 && !has_positions(carrier))
    carrier = target.joints[std::size_t(carrier)].parent;
  if (carrier < 0)
    throw HumanoidError(target_name + ": no joint from the root to the Hips has position channels");
  return carrier;
}

// Unmapped joints between mapped bones (CMU's LHipJoint and Neck): where the source has an
// unmapped joint of the same name they turn as it does, else they stay at rest.
std::vector<int> in_between_matches(const Plan& plan, const BvhDocument& source,
                                    const BvhDocument& target) {
  const int n = static_cast<int>(target.joints.size());
  const auto& bone_of = plan.bone_of;
  std::vector<char> mapped_below(std::size_t(n), 0);
  for (int j = n - 1; j >= 0; --j) {
    const int p = target.joints[std::size_t(j)].parent;
    if (p >= 0 && (bone_of[std::size_t(j)] >= 0 || mapped_below[std::size_t(j)]))
      mapped_below[std::size_t(p)] = 1;
  }
  std::vector<int> match(std::size_t(n), -1);
  std::vector<char> source_mapped(source.joints.size(), 0);
  for (int s : plan.sj)
    if (s >= 0) source_mapped[std::size_t(s)] = 1;
  for (int j = 0; j < n; ++j) {
    const BvhJoint& joint = target.joints[std::size_t(j)];
    if (joint.end_site || bone_of[std::size_t(j)] >= 0 || !mapped_below[std::size_t(j)]) continue;
    bool above_mapped = false;
    for (int p = joint.parent; p >= 0; p = target.joints[std::size_t(p)].parent)
      above_mapped = above_mapped || bone_of[std::size_t(p)] >= 0;
    const int s = source.find_joint(joint.name);
    if (above_mapped && s >= 0 && !source_mapped[std::size_t(s)]) match[std::size_t(j)] = s;
  }
  return match;
}

Plan plan_retarget(const BvhDocument& source, const std::string& source_name,
                   const BvhDocument& target, const std::string& target_name,
                   RetargetResult& result) {
  Plan plan;
  plan.sj = resolve_bones(result.source, source, source_name);
  plan.tj = resolve_bones(result.target, target, target_name);
  const auto& sj = plan.sj;
  const auto& tj = plan.tj;
  const auto rs = rest_positions(source), rt = rest_positions(target);
  plan.to_target = coordinates_of(source, sj, rs, target, tj, rt, result);
  align_bones(plan, rs, target, rt, plan.bone_of, plan.next_of, plan.align);
  plan.t_hips = tj[std::size_t(B::Hips)];
  plan.s_hips = sj[std::size_t(B::Hips)];
  plan.hip_points = hip_points_of(plan, rs, rt);
  plan.carrier = hips_carrier(target, plan.t_hips, target_name);
  plan.match = in_between_matches(plan, source, target);
  // The legs for IK: target upper leg, lower leg and foot, and the source foot.
  for (auto [u, l, ft] : {std::array<B, 3>{B::LeftUpperLeg, B::LeftLowerLeg, B::LeftFoot},
                          std::array<B, 3>{B::RightUpperLeg, B::RightLowerLeg, B::RightFoot}})
    plan.legs.push_back(
        {tj[std::size_t(u)], tj[std::size_t(l)], tj[std::size_t(ft)], sj[std::size_t(ft)]});
  return plan;
}

// The per-frame work's buffers: the source's world pose, the turns of the in-between joints,
// the leg IK's world rotations, and the target's world pose as it is written.
struct Pose {
  std::vector<quat> between, override_world, srot, wr;
  std::vector<char> override_set;
  std::vector<vec3> spos, wp;
  Pose(std::size_t target_nodes, std::size_t source_nodes)
      : between(target_nodes),
        override_world(target_nodes),
        srot(source_nodes),
        wr(target_nodes),
        override_set(target_nodes, 0),
        spos(source_nodes),
        wp(target_nodes) {}
};

// The vector from joint `from` to its descendant `to` in `from`'s frame, with the joints in
// between turned by `between`.
vec3 chain_vector(const BvhDocument& target, const std::vector<quat>& between, int from, int to) {
  std::vector<int> path;
  for (int q = to; q >= 0 && q != from; q = target.joints[std::size_t(q)].parent) path.push_back(q);
  vec3 p;
  quat r;
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    p = p + rotate(r, target.joints[std::size_t(*it)].offset);
    r = r * between[std::size_t(*it)];
  }
  return p;
}

// Frame f of the result: every target joint posed, parents first, then the leg IK's turns and
// the joints posed again with them.
void pose_frame(const Plan& plan, const BvhDocument& source, const BvhDocument& target, int f,
                BvhDocument& out, Pose& pose) {
  const int n = static_cast<int>(target.joints.size());
  const quat m = plan.to_target.m, mi = plan.to_target.mi;
  const double k = plan.to_target.k;
  const int t_hips = plan.t_hips;
  auto& between = pose.between;
  auto& override_world = pose.override_world;
  auto& override_set = pose.override_set;
  auto& wr = pose.wr;
  auto& wp = pose.wp;
  forward_kinematics_frame(source, f, pose.srot.data(), pose.spos.data());
  for (int j = 0; j < n; ++j)
    between[std::size_t(j)] =
        plan.match[std::size_t(j)] < 0
            ? quat{}
            : local_transform(source.joints[std::size_t(plan.match[std::size_t(j)])],
                              source.frame(f))
                  .rotation;
  double* row = out.frame(f);
  const double* near = f > 0 ? out.frame(f - 1) : nullptr;
  auto src_point = [&](int s) { return unfused_turn(m, pose.spos[std::size_t(s)], k); };
  const vec3 hips_at = src_point(plan.s_hips);
  std::fill(override_set.begin(), override_set.end(), 0);
  for (int pass = 0; pass < 2; ++pass) {
    for (int j = 0; j < n; ++j) {
      const BvhJoint& joint = out.joints[std::size_t(j)];
      if (joint.end_site) continue;
      const int parent = joint.parent;
      const quat pr = parent >= 0 ? wr[std::size_t(parent)] : quat{};
      const vec3 pp = parent >= 0 ? wp[std::size_t(parent)] : vec3{};
      set_local_translation(joint, row, joint.offset);  // rest, unless set below
      const int b = plan.bone_of[std::size_t(j)];
      quat world = pr;  // rest: no rotation of its own
      if (b >= 0) {
        if (j == t_hips) {
          std::vector<vec3> from, to;
          // The two sockets decide; the spine joins in only where they lie on one line
          // through the hips, which leaves the turn about that line open.
          for (std::size_t i = 0; i < plan.hip_points.size(); ++i) {
            const auto [t, s] = plan.hip_points[i];
            from.push_back(chain_vector(target, between, t_hips, t));
            to.push_back(src_point(s) - hips_at);
          }
          if (from.size() == 3) {
            const double c = dot(from[0], from[1]) / (length(from[0]) * length(from[1]) + 1e-300);
            if (c > -0.996) {  // sockets more than 5 degrees off one line
              from.pop_back();
              to.pop_back();
            }
          }
          world = best_fit_rotation(from, to);
        } else {
          const int s = plan.sj[std::size_t(b)];
          world =
              unfused_product(unfused_product(unfused_product(m, pose.srot[std::size_t(s)]), mi),
                              plan.align[std::size_t(j)]);
          const int c = plan.next_of[std::size_t(j)];
          if (c >= 0) {
            const vec3 rest_dir = chain_vector(target, between, j, plan.tj[std::size_t(c)]);
            const vec3 now = src_point(plan.sj[std::size_t(c)]) - src_point(s);
            world = unfused_product(rotation_between(rotate(world, rest_dir), now), world);
          }
        }
        if (override_set[std::size_t(j)]) world = override_world[std::size_t(j)];
        set_local_rotation(joint, row, unfused_product(conjugate(pr), world), near);
      } else if (plan.match[std::size_t(j)] >= 0) {
        set_local_rotation(joint, row, between[std::size_t(j)], near);
      }
      if (j == plan.carrier) {
        // The hips land where the source's are; joints between the carrier and the Hips are at
        // rest, so the carrier sits at the hips less their rest offsets, turned by its rotation.
        const quat carrier_world = j == t_hips ? world : pr;
        vec3 below;
        for (int q = t_hips; q != j; q = target.joints[std::size_t(q)].parent)
          below = below + target.joints[std::size_t(q)].offset;
        const vec3 at = hips_at - rotate(carrier_world, below);
        set_local_translation(joint, row, rotate(conjugate(pr), at - pp));
      }
      const Transform local = local_transform(joint, row);
      wr[std::size_t(j)] = pr * local.rotation;
      wp[std::size_t(j)] = pp + rotate(pr, local.translation);
    }
    if (pass == 1) break;
    // Leg IK: each ankle on the source's ankle, scaled like the hips, so that a foot the source
    // plants stays planted (two bones, the knee kept in the plane it bends in).
    for (const auto& leg : plan.legs) {
      const vec3 h = wp[std::size_t(leg[0])], kn = wp[std::size_t(leg[1])],
                 a = wp[std::size_t(leg[2])];
      const vec3 goal = src_point(leg[3]);
      quat su, sl;
      if (!two_bone(h, kn, a, goal, su, sl)) continue;
      override_world[std::size_t(leg[0])] = unfused_product(su, wr[std::size_t(leg[0])]);
      override_world[std::size_t(leg[1])] =
          unfused_product(unfused_product(sl, su), wr[std::size_t(leg[1])]);
      override_set[std::size_t(leg[0])] = override_set[std::size_t(leg[1])] = 1;
    }
  }
}

}  // namespace

RetargetResult retarget(const BvhDocument& source, const std::string& source_name,
                        const BvhDocument& target, const std::string& target_name,
                        const std::optional<nlohmann::json>& source_map,
                        const std::optional<nlohmann::json>& target_map) {
  if (source.frame_count == 0)
    throw std::invalid_argument(source_name + ": the source has no frames to retarget");
  RetargetResult result;
  result.source = source_map ? apply_mapping(source, *source_map, source_name)
                             : detect_humanoid(source, source_name);
  result.target = target_map ? apply_mapping(target, *target_map, target_name)
                             : detect_humanoid(target, target_name);
  const Plan plan = plan_retarget(source, source_name, target, target_name, result);

  BvhDocument out = target;
  out.frame_count = source.frame_count;
  out.frame_time = source.frame_time;
  out.motion.assign(std::size_t(out.frame_count) * std::size_t(out.channel_count), 0.0);
  Pose pose(target.joints.size(), source.joints.size());
  for (int f = 0; f < source.frame_count; ++f) pose_frame(plan, source, target, f, out, pose);
  result.motion = std::move(out);
  return result;
}

}  // namespace strider::motion
