#include "strider/motion/ik.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "strider/motion/kinematics.h"
#include "unfused.h"

namespace strider::motion {

namespace {
// A profile joint whose rotation is solved: its node, and per profile child the child's profile
// index and the nodes from below the joint down to the child (the child last).
struct Solved {
  int node = -1;
  std::vector<int> children;
  std::vector<std::vector<int>> paths;
};

// Nodes strictly below `top` down to `bottom` (inclusive), top first; empty if `bottom` is not
// below `top`.
std::vector<int> path_between(const BvhDocument& doc, int top, int bottom) {
  std::vector<int> path;
  for (int n = bottom; n != top; n = doc.joints[std::size_t(n)].parent) {
    if (n < 0) return {};
    path.push_back(n);
  }
  std::reverse(path.begin(), path.end());
  return path;
}

// Whether any of the joint's channels is one `pred` accepts.
template <class Pred>
bool any_channel(const BvhJoint& joint, Pred pred) {
  return std::any_of(joint.channels.begin(), joint.channels.end(), pred);
}

// Position of the path's last node in the frame of the node above the path's first, and the
// rotation of that frame composed with the rotations of the path's nodes but the last, given
// the local transforms in `row`.
Transform reach(const BvhDocument& doc, const std::vector<int>& path, const double* row) {
  Transform out;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Transform t = local_transform(doc.joints[std::size_t(path[i])], row);
    out.translation = out.translation + rotate(out.rotation, t.translation);
    if (i + 1 < path.size()) out.rotation = out.rotation * t.rotation;
  }
  return out;
}

// The knee for a two-bone leg from the hip h (thigh la, shin lb) whose shin ends on the ankle
// a: in the plane of h, a and the wanted knee k, on k's side of the hip-ankle line (as near as
// the leg reaches when a is too far or too near). Near full extension a tiny length mismatch
// swings such a knee far, so it moves from where aiming at k puts it by at most twice what the
// ankle would otherwise miss. k itself when the plane is undefined.
vec3 knee_for(vec3 h, vec3 k, vec3 a, double la, double lb) {
  const vec3 d = a - h;
  const double reach = length(d), lk = length(k - h);
  if (la <= 0 || lb <= 0 || lk <= 0 || reach < 1e-12 * (la + lb)) return k;
  const vec3 u = d * (1 / reach);
  vec3 pole = (k - h) - u * dot(k - h, u);
  if (length(pole) < 1e-9 * la) return k;
  pole = pole * (1 / length(pole));
  const double l = std::clamp(reach, std::fabs(la - lb) + 1e-9 * (la + lb), (la + lb) * (1 - 1e-9));
  const double x = (la * la - lb * lb + l * l) / (2 * l);
  const vec3 exact = h + u * x + pole * std::sqrt(std::max(la * la - x * x, 0.0));
  const vec3 plain = h + (k - h) * (la / lk);  // where aiming at k puts the knee
  const double miss = std::fabs(length(a - plain) - lb), move = length(exact - plain);
  return move <= 2 * miss ? exact : plain + (exact - plain) * (2 * miss / move);
}

// What fit_positions works out once from the skeleton and the profile.
struct Setup {
  std::vector<int> map;        // map_profile's
  std::vector<int> parent_of;  // per point, the nearest real point above (-1: none)
  int mover = -1;              // the node that carries the translation (-1: none)
  std::vector<int> mover_to_hips;
  std::vector<int> solved_at;  // per node, its index in `solved` (-1: not solved)
  std::vector<Solved> solved;
  std::vector<int> shin_of;  // per hip node, the index in `solved` of its knee (-1: not a leg)
};

Setup setup_fit(const BvhDocument& skeleton, const SkeletonProfile& profile) {
  const int J = int(profile.joints.size());
  Setup setup;
  setup.map = map_profile(profile, skeleton, "the target skeleton");
  const auto& map = setup.map;
  if (profile.is_virtual(0))
    throw std::invalid_argument("fit_positions: the profile's hips must be a joint");
  const int nodes = int(skeleton.joints.size());
  // Points without a joint of their own are not solved for: their children hang from the
  // nearest real point above.
  std::vector<int>& parent_of = setup.parent_of;
  parent_of.assign(static_cast<std::size_t>(J), -1);
  for (int j = 1; j < J; ++j) {
    int p = profile.parents[std::size_t(j)];
    while (p >= 0 && profile.is_virtual(p)) p = profile.parents[std::size_t(p)];
    parent_of[std::size_t(j)] = p;
  }

  // Which node carries the translation: nearest the root, with position channels, on the path
  // from the root to the hips (the hips themselves if nothing above has any).
  std::vector<int> to_hips = path_between(skeleton, -1, map[0]);
  int& mover = setup.mover;
  for (int n : to_hips)
    if (any_channel(skeleton.joints[std::size_t(n)], is_position)) {
      mover = n;
      break;
    }
  if (mover >= 0) setup.mover_to_hips = path_between(skeleton, mover, map[0]);

  std::vector<int>& solved_at = setup.solved_at;
  solved_at.assign(static_cast<std::size_t>(nodes), -1);
  std::vector<Solved>& solved = setup.solved;
  for (int j = 0; j < J; ++j) {
    if (profile.is_virtual(j)) continue;
    Solved s;
    s.node = map[std::size_t(j)];
    for (int c = 0; c < J; ++c) {
      if (parent_of[std::size_t(c)] != j || profile.is_virtual(c)) continue;
      auto path = path_between(skeleton, s.node, map[std::size_t(c)]);
      if (path.empty())
        throw std::runtime_error("the target skeleton: profile joint '" +
                                 profile.joints[std::size_t(c)] + "' is not below '" +
                                 profile.joints[std::size_t(j)] + "'");
      s.children.push_back(c);
      s.paths.push_back(std::move(path));
    }
    if (s.children.empty()) continue;
    solved_at[std::size_t(s.node)] = int(solved.size());
    solved.push_back(std::move(s));
  }
  // A joint between two points that leads to one of them alone (CMU's lowerback and LHipJoint,
  // Xia's Neck) would otherwise keep the motion it starts from, noise and all: after the point
  // above has turned, it turns to aim its branch's point exactly.
  for (std::size_t k = 0, n = solved.size(); k < n; ++k)
    for (std::size_t c = 0; c < solved[k].children.size(); ++c) {
      const std::vector<int> path = solved[k].paths[c];  // a copy: `solved` grows below
      if (path.size() < 2) continue;
      const int between = path.front();
      const auto& paths = solved[k].paths;
      const bool alone = std::count_if(paths.begin(), paths.end(), [&](const auto& other) {
                           return other.front() == between;
                         }) == 1;
      if (!alone || solved_at[std::size_t(between)] >= 0 ||
          !any_channel(skeleton.joints[std::size_t(between)],
                       [](Channel ch) { return !is_position(ch); }))
        continue;
      Solved s;
      s.node = between;
      s.children = {solved[k].children[c]};
      s.paths = {std::vector<int>(path.begin() + 1, path.end())};
      solved_at[std::size_t(between)] = int(solved.size());
      solved.push_back(std::move(s));
    }

  // Legs: the hip point whose one child is the knee whose one child is the ankle. The hip's
  // turn aims the thigh not at the knee's target but at the knee that lets the shin, at its
  // own length, end on the ankle's target (knee_for), so that a foot the targets plant is not
  // moved by the length mismatch of the targets above it.
  // By hip node: the index in `solved` of its knee (-1: not a leg).
  std::vector<int>& shin_of = setup.shin_of;
  shin_of.assign(static_cast<std::size_t>(nodes), -1);
  for (int ankle : {profile.contacts[0], profile.contacts[2]}) {
    const int knee = parent_of[std::size_t(ankle)];
    const int hip = knee >= 0 ? parent_of[std::size_t(knee)] : -1;
    if (hip < 0 || profile.is_virtual(ankle)) continue;
    const int sh = solved_at[std::size_t(map[std::size_t(hip)])],
              sk = solved_at[std::size_t(map[std::size_t(knee)])];
    if (sh >= 0 && sk >= 0 && solved[std::size_t(sh)].children.size() == 1 &&
        solved[std::size_t(sk)].children.size() == 1 &&
        solved[std::size_t(sk)].children[0] == ankle)
      shin_of[std::size_t(map[std::size_t(hip)])] = sk;
  }
  return setup;
}

// The world pose of the nodes as frame f is solved, and the aims of one solved joint.
struct Solve {
  std::vector<quat> world_rotation;
  std::vector<vec3> world_position;
  std::vector<vec3> from, to;
  double measured = 0;  // profile joints measured so far, over all frames
  explicit Solve(std::size_t nodes) : world_rotation(nodes), world_position(nodes) {}
};

// Frame f: the row starts from the skeleton's frame, then each node, parents first, gets the
// hips' translation (the mover) or the rotation that aims it at its children's targets; the
// profile joints' errors are added to `result`.
void solve_frame(const Setup& setup, const BvhDocument& skeleton, const SkeletonProfile& profile,
                 const std::vector<vec3>& targets, int f, IkResult& result, Solve& state) {
  const int J = int(profile.joints.size());
  const int nodes = int(skeleton.joints.size());
  const auto& map = setup.map;
  const auto& solved = setup.solved;
  std::vector<quat>& world_rotation = state.world_rotation;
  std::vector<vec3>& world_position = state.world_position;
  std::vector<vec3>& from = state.from;
  std::vector<vec3>& to = state.to;
  BvhDocument& out = result.motion;
  double* row = out.frame(f);
  const double* source = skeleton.frame(std::min(f, skeleton.frame_count - 1));
  std::copy(source, source + skeleton.channel_count, row);
  const double* previous = f > 0 ? out.frame(f - 1) : source;
  const vec3* target = targets.data() + std::size_t(f) * J;
  auto goal = [&](int j) { return to_file_coordinates(profile, target[j]); };

  for (int n = 0; n < nodes; ++n) {
    const BvhJoint& joint = skeleton.joints[std::size_t(n)];
    const int parent = joint.parent;
    const quat parent_rotation = parent >= 0 ? world_rotation[std::size_t(parent)] : quat{};
    const vec3 parent_position = parent >= 0 ? world_position[std::size_t(parent)] : vec3{};
    Transform local = local_transform(joint, row);
    if (n == setup.mover) {
      // p_hips = P_parent + G_parent (t + R_local reach), solved for t.
      const vec3 below =
          rotate(local.rotation, reach(skeleton, setup.mover_to_hips, row).translation);
      local.translation = rotate(conjugate(parent_rotation), goal(0) - parent_position) - below;
      set_local_translation(joint, row, local.translation);
      local = local_transform(joint, row);
    }
    world_position[std::size_t(n)] = parent_position + rotate(parent_rotation, local.translation);
    quat world = parent_rotation * local.rotation;
    if (const int s = setup.solved_at[std::size_t(n)]; s >= 0) {
      const Solved& sv = solved[std::size_t(s)];
      from.clear();
      to.clear();
      for (std::size_t k = 0; k < sv.children.size(); ++k) {
        const vec3 v = rotate(world, reach(skeleton, sv.paths[k], row).translation);
        vec3 aim = goal(sv.children[k]);
        if (const int shin = setup.shin_of[std::size_t(n)]; shin >= 0) {
          const Solved& lower = solved[std::size_t(shin)];
          aim = knee_for(world_position[std::size_t(n)], aim, goal(lower.children[0]), length(v),
                         length(reach(skeleton, lower.paths[0], row).translation));
        }
        const vec3 d = aim - world_position[std::size_t(n)];
        const double nd = length(d);
        from.push_back(v);
        to.push_back(nd > 1e-12 ? d * (length(v) / nd) : v);
      }
      const quat turn =
          from.size() == 1 ? rotation_between(from[0], to[0]) : best_fit_rotation(from, to, 1e-3);
      world = normalize(unfused_product(turn, world));
      set_local_rotation(joint, row, unfused_product(conjugate(parent_rotation), world), previous);
      world =
          parent_rotation * local_transform(joint, row).rotation;  // as written, to the last bit
    }
    world_rotation[std::size_t(n)] = world;
  }
  for (int j = 0; j < J; ++j) {
    if (profile.is_virtual(j)) continue;
    const double e = length(world_position[std::size_t(map[std::size_t(j)])] - goal(j)) *
                     profile.metres_per_unit;
    result.mean_error_m += e;
    result.max_error_m = std::max(result.max_error_m, e);
    ++state.measured;
  }
}

}  // namespace

IkResult fit_positions(const BvhDocument& skeleton, const SkeletonProfile& profile,
                       const std::vector<vec3>& targets, int frames, double frame_time) {
  const int J = int(profile.joints.size());
  if (frames < 1 || targets.size() != std::size_t(frames) * J)
    throw std::invalid_argument("fit_positions: need frames x joints target positions");
  if (skeleton.frame_count < 1)
    throw std::invalid_argument("fit_positions: the skeleton has no frame to start from");
  const Setup setup = setup_fit(skeleton, profile);

  IkResult result;
  BvhDocument& out = result.motion;
  out = skeleton;
  out.frame_count = frames;
  out.frame_time = frame_time;
  out.motion.assign(std::size_t(frames) * skeleton.channel_count, 0.0);
  Solve state(skeleton.joints.size());
  for (int f = 0; f < frames; ++f) solve_frame(setup, skeleton, profile, targets, f, result, state);
  result.mean_error_m /= std::max(state.measured, 1.0);
  return result;
}

}  // namespace strider::motion
