// The body's chains and the roles along them (humanoid_detect.h find_torso): the hips where two
// legs and a spine part, the chest where two arms and a neck part, and each limb's joints.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "humanoid_detect.h"
#include "strider/motion/kinematics.h"

namespace strider::motion::humanoid_detail {

Body::Body(const BvhDocument& d) : doc(d), n(static_cast<int>(d.joints.size())) {
  const int frames = doc.frame_count;
  samples = frames > 0 ? std::min(frames, 32) : 1;
  pos.resize(static_cast<std::size_t>(samples) * n);
  if (frames == 0) {
    const auto rest = rest_positions(doc);
    std::copy(rest.begin(), rest.end(), pos.begin());
  } else {
    std::vector<quat> rot(static_cast<std::size_t>(n));
    for (int s = 0; s < samples; ++s) {
      const int f = samples == 1
                        ? 0
                        : static_cast<int>(std::lround(double(s) * (frames - 1) / (samples - 1)));
      forward_kinematics_frame(doc, f, rot.data(), pos.data() + std::size_t(s) * n);
    }
  }
  kids.resize(std::size_t(n));
  len.assign(std::size_t(n), 0.0);
  names.resize(std::size_t(n));
  double total = 0;
  int counted = 0;
  for (int j = 0; j < n; ++j) {
    const auto& joint = doc.joints[std::size_t(j)];
    if (!joint.end_site) names[std::size_t(j)] = analyse_name(joint.name);
    if (joint.parent < 0) continue;
    kids[std::size_t(joint.parent)].push_back(j);
    double l = 0;
    for (int s = 0; s < samples; ++s) l += length(p(s, j) - p(s, joint.parent));
    len[std::size_t(j)] = l / samples;
    if (len[std::size_t(j)] > 0) {
      total += len[std::size_t(j)];
      ++counted;
    }
  }
  eps = counted ? 1e-3 * total / counted : 0;
  top.resize(std::size_t(n));
  for (int j = 0; j < n; ++j) {
    const int parent = doc.joints[std::size_t(j)].parent;
    top[std::size_t(j)] = (parent < 0 || len[std::size_t(j)] > eps) ? j : top[std::size_t(parent)];
  }
  // Alive: a joint with a joint of some role-capable name at or below it, or an End Site of
  // a role-capable joint. Children come after parents, so one backward pass suffices.
  alive.assign(std::size_t(n), 0);
  for (int j = n - 1; j >= 0; --j) {
    const auto& joint = doc.joints[std::size_t(j)];
    if (joint.end_site) {
      alive[std::size_t(j)] = !names[std::size_t(joint.parent)].ignored;
      continue;
    }
    bool a = !names[std::size_t(j)].ignored;
    for (int k : kids[std::size_t(j)])
      if (!doc.joints[std::size_t(k)].end_site && alive[std::size_t(k)]) a = true;
    alive[std::size_t(j)] = a;
  }
  reach.assign(std::size_t(n), 0.0);
  for (int j = n - 1; j >= 0; --j)
    for (int k : kids[std::size_t(j)])
      if (alive[std::size_t(k)])
        reach[std::size_t(j)] =
            std::max(reach[std::size_t(j)], len[std::size_t(k)] + reach[std::size_t(k)]);
}

std::vector<int> Body::lines(int g, int* coincident_leaves) const {
  std::vector<int> out;
  int leaves = 0;
  std::function<void(int)> walk = [&](int m) {
    for (int k : kids[std::size_t(m)]) {
      if (!alive[std::size_t(k)]) continue;
      if (top[std::size_t(k)] == k)
        out.push_back(k);
      else {
        if (kids[std::size_t(k)].empty()) ++leaves;
        walk(k);
      }
    }
  };
  walk(g);
  if (coincident_leaves) *coincident_leaves = leaves;
  return out;
}

std::vector<int> Body::chain(int entry) const {
  std::vector<int> out{entry};
  int g = entry;
  for (int guard = 0; guard < n; ++guard) {
    int leaves = 0;
    const auto next = lines(g, &leaves);
    if (next.empty() || next.size() + std::size_t(leaves) >= 2) break;
    g = next[0];
    out.push_back(g);
  }
  return out;
}

namespace {

// One element of a limb chain as the role assignment sees it.
struct Element {
  int node = -1;
  double fraction = 0;                 // bone length from the chain's base, over the chain's total
  double turn_mean = 0, turn_max = 0;  // degrees between the incoming and outgoing bone
  bool has_next = false;
  bool assignable = true;
};

struct RoleSpec {
  Part part;
  double mu, sigma;
  bool required;
  double skip_cost;
};

// Positions and turn angles along `nodes` (the last may be an End Site), from `base`.
std::vector<Element> elements_of(const Body& body, int base, const std::vector<int>& nodes) {
  std::vector<Element> out(nodes.size());
  std::vector<double> cum(nodes.size(), 0.0);
  int prev = base;
  double acc = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    double l = 0;
    for (int s = 0; s < body.samples; ++s) l += length(body.p(s, nodes[i]) - body.p(s, prev));
    acc += l / body.samples;
    cum[i] = acc;
    prev = nodes[i];
  }
  const double total = acc > 0 ? acc : 1;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    Element& e = out[i];
    e.node = nodes[i];
    e.fraction = cum[i] / total;
    e.assignable = !body.end_site(nodes[i]) && !body.names[std::size_t(nodes[i])].ignored;
    // Turn: previous distinct point and next distinct point.
    int before = -1, after = -1;
    for (std::size_t k = i; k-- > 0;)
      if (cum[i] - cum[k] > body.eps) {
        before = nodes[k];
        break;
      }
    if (before < 0 && cum[i] > body.eps) before = base;
    for (std::size_t k = i + 1; k < nodes.size(); ++k)
      if (cum[k] - cum[i] > body.eps) {
        after = nodes[k];
        break;
      }
    e.has_next = after >= 0;
    if (before < 0 || after < 0) continue;
    double sum = 0, mx = 0;
    for (int s = 0; s < body.samples; ++s) {
      const vec3 a = body.p(s, nodes[i]) - body.p(s, before);
      const vec3 b = body.p(s, after) - body.p(s, nodes[i]);
      const double c = dot(a, b) / std::max(length(a) * length(b), 1e-300);
      const double deg = rad_to_deg(std::acos(std::clamp(c, -1.0, 1.0)));
      sum += deg;
      mx = std::max(mx, deg);
    }
    e.turn_mean = sum / body.samples;
    e.turn_max = mx;
  }
  return out;
}

// The cheapest assignment of the roles, in order, to increasing elements (from `first`).
// Returns element indices per role (-1 for a skipped optional role), or empty if impossible.
std::vector<int> assign_roles(const Body& body, const std::vector<Element>& el,
                              const std::vector<RoleSpec>& roles, std::size_t first) {
  bool chain_bends = false;
  for (const auto& e : el) chain_bends = chain_bends || e.turn_max > 5;
  auto cost = [&](const RoleSpec& r, const Element& e) {
    const NameInfo& name = body.names[std::size_t(e.node)];
    const double z = (e.fraction - r.mu) / r.sigma;
    double c = 0.5 * z * z + name.evidence[r.part];
    if (name.evidence[r.part] == 0)
      for (const auto& other : roles)
        if (name.evidence[other.part] < -1.2) {
          c += 1.0;
          break;
        }
    if ((r.part == kLowerLeg || r.part == kLowerArm) && chain_bends && e.turn_max < 1) c += 1.5;
    if (r.part == kFoot && e.has_next && e.turn_mean < 20) c += 1.0;
    return c;
  };
  std::vector<int> best, cur(roles.size(), -1);
  double best_cost = std::numeric_limits<double>::infinity();
  std::function<void(std::size_t, std::size_t, double)> go = [&](std::size_t r, std::size_t from,
                                                                 double acc) {
    if (r == roles.size()) {
      if (acc >= best_cost) return;
      best_cost = acc;
      best = cur;
      return;
    }
    if (!roles[r].required) {
      cur[r] = -1;
      go(r + 1, from, acc + roles[r].skip_cost);
    }
    for (std::size_t i = from; i < el.size(); ++i) {
      if (!el[i].assignable) continue;
      cur[r] = static_cast<int>(i);
      go(r + 1, i + 1, acc + cost(roles[r], el[i]));
    }
    cur[r] = -1;
  };
  go(0, first, 0);
  return best;
}

int side_of_names(const Body& body, const std::array<int, 4>& joints) {
  int side = 0;
  for (int j : joints)
    if (j >= 0 && body.names[std::size_t(j)].side != 0) side += body.names[std::size_t(j)].side;
  return side > 0 ? 1 : (side < 0 ? -1 : 0);
}

std::optional<Limb> leg_of(const Body& body, int entry) {
  const auto nodes = body.chain(entry);
  const auto el = elements_of(body, entry, nodes);
  static const std::vector<RoleSpec> roles = {{kLowerLeg, 0.42, 0.08, true, 0},
                                              {kFoot, 0.85, 0.07, true, 0},
                                              {kToes, 0.96, 0.06, false, 1.5}};
  const auto pick = assign_roles(body, el, roles, 1);
  if (pick.empty()) return std::nullopt;
  Limb leg;
  leg.joints[0] = entry;
  for (int r = 0; r < 3; ++r)
    leg.joints[std::size_t(r) + 1] =
        pick[std::size_t(r)] < 0 ? -1 : el[std::size_t(pick[std::size_t(r)])].node;
  leg.end = nodes.back();
  leg.side_from_names = side_of_names(body, leg.joints);
  return leg;
}

std::optional<Limb> arm_of(const Body& body, int base, int entry) {
  auto nodes = body.path(base, body.parent(entry));
  const std::size_t coincident = nodes.size();
  const auto rest = body.chain(entry);
  nodes.insert(nodes.end(), rest.begin(), rest.end());
  auto el = elements_of(body, base, nodes);
  static const std::vector<RoleSpec> roles = {{kShoulder, 0.12, 0.15, false, 0.5},
                                              {kUpperArm, 0.30, 0.08, true, 0},
                                              {kLowerArm, 0.68, 0.08, true, 0},
                                              {kHand, 1.0, 0.08, true, 0}};
  // Joints at the chest's place (CMU's LeftCollar) can only be a clavicle: an assignment that
  // gives one of them an arm role is no arm.
  const auto pick = assign_roles(body, el, roles, 0);
  if (pick.empty()) return std::nullopt;
  for (std::size_t r = 1; r < 4; ++r)
    if (pick[r] >= 0 && std::size_t(pick[r]) < coincident) return std::nullopt;
  Limb arm;
  for (int r = 0; r < 4; ++r)
    arm.joints[std::size_t(r)] =
        pick[std::size_t(r)] < 0 ? -1 : el[std::size_t(pick[std::size_t(r)])].node;
  arm.end = nodes.back();
  arm.side_from_names = side_of_names(body, arm.joints);
  return arm;
}

// The chest: walking up the spine line from `entry`, the first group where three or more
// lines part. Returns -1 if the line ends first.
int find_chest(const Body& body, int entry) {
  int g = entry;
  for (int guard = 0; guard < body.n; ++guard) {
    const auto next = body.lines(g);
    if (next.size() >= 3) return g;
    if (next.empty()) return -1;
    int best = next[0];
    for (int k : next)
      if (body.len[std::size_t(k)] + body.reach[std::size_t(k)] >
          body.len[std::size_t(best)] + body.reach[std::size_t(best)])
        best = k;
    g = best;
  }
  return -1;
}

}  // namespace

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw HumanoidError(source + ": not a humanoid: " + what);
}

Torso find_torso(const Body& body, const std::string& source) {
  Torso best;
  std::string reason;
  int reason_rank = -1;
  auto note = [&](int rank, const std::string& why) {
    if (rank > reason_rank) {
      reason_rank = rank;
      reason = why;
    }
  };
  for (int g = 0; g < body.n; ++g) {
    if (body.top[std::size_t(g)] != g || body.end_site(g) || !body.alive[std::size_t(g)]) continue;
    const auto lines = body.lines(g);
    if (lines.size() < 3) continue;
    note(0, "no Hips: no joint has two legs and a spine hanging from it");
    for (std::size_t a = 0; a < lines.size(); ++a)
      for (std::size_t b = a + 1; b < lines.size(); ++b)
        for (std::size_t s = 0; s < lines.size(); ++s) {
          if (s == a || s == b) continue;
          const int la = lines[a], lb = lines[b], ls = lines[s];
          const double ra = body.len[std::size_t(la)] + body.reach[std::size_t(la)];
          const double rb = body.len[std::size_t(lb)] + body.reach[std::size_t(lb)];
          if (std::min(ra, rb) < 0.7 * std::max(ra, rb)) {
            note(1, "no LeftUpperLeg: the chains below '" + body.name(g) +
                        "' differ in length by more than 30 %");
            continue;
          }
          const int chest = find_chest(body, ls);
          if (chest < 0) {
            note(2, "no LeftUpperArm: the spine above '" + body.name(g) +
                        "' never parts into two arms and a neck");
            continue;
          }
          // Arms and neck at the chest: the neck goes on most along the spine.
          const auto up_lines = body.lines(chest);
          const vec3 spine_dir = body.mean_direction(g, chest);
          std::size_t neck_i = 0;
          double neck_dot = -2;
          for (std::size_t i = 0; i < up_lines.size(); ++i) {
            const auto c = body.chain(up_lines[i]);
            const double d = dot(body.mean_direction(chest, c.back()), spine_dir);
            if (d > neck_dot) {
              neck_dot = d;
              neck_i = i;
            }
          }
          int arm_a = -1, arm_b = -1;
          double arm_ratio = 0;
          for (std::size_t i = 0; i < up_lines.size(); ++i)
            for (std::size_t k = i + 1; k < up_lines.size(); ++k) {
              if (i == neck_i || k == neck_i) continue;
              const int x = up_lines[i], y = up_lines[k];
              const double rx = body.len[std::size_t(x)] + body.reach[std::size_t(x)];
              const double ry = body.len[std::size_t(y)] + body.reach[std::size_t(y)];
              const double ratio = std::min(rx, ry) / std::max(std::max(rx, ry), 1e-300);
              if (ratio > arm_ratio) {
                arm_ratio = ratio;
                arm_a = x;
                arm_b = y;
              }
            }
          if (arm_a < 0 || arm_ratio < 0.6) {
            note(2, "no LeftUpperArm: the joint '" + body.name(chest) +
                        "' where the spine parts has no two arms of like length");
            continue;
          }
          const int neck_line = up_lines[neck_i];
          const auto head_chain = body.chain(neck_line);
          const int head_end = head_chain.back();
          // Geometry: legs and head point opposite ways from the hips.
          const auto leg_a = body.chain(la), leg_b = body.chain(lb);
          double opposite = 0;
          for (int smp = 0; smp < body.samples; ++smp) {
            const vec3 hip = body.p(smp, g);
            const vec3 feet = (body.p(smp, leg_a.back()) + body.p(smp, leg_b.back())) * 0.5;
            const vec3 d = feet - hip, u = body.p(smp, head_end) - hip;
            opposite += dot(d, u) / std::max(length(d) * length(u), 1e-300);
          }
          opposite /= body.samples;
          if (opposite > -0.5) {
            note(3, "no Hips: the legs below '" + body.name(g) +
                        "' and the head do not point opposite ways (not an upright body)");
            continue;
          }
          // Roles along the limbs.
          const int hips = body.lca(body.lca(body.parent(la), body.parent(lb)), body.parent(ls));
          const int chest_joint =
              body.lca(body.lca(body.parent(arm_a), body.parent(arm_b)), body.parent(neck_line));
          auto leg1 = leg_of(body, la), leg2 = leg_of(body, lb);
          if (!leg1 || !leg2) {
            note(4, "no LeftLowerLeg: the legs below '" + body.name(g) +
                        "' have no knee and ankle joints");
            continue;
          }
          auto arm1 = arm_of(body, chest_joint, arm_a), arm2 = arm_of(body, chest_joint, arm_b);
          if (!arm1 || !arm2) {
            note(4, "no LeftLowerArm: the arms at '" + body.name(chest_joint) +
                        "' have no shoulder, elbow and wrist joints");
            continue;
          }
          Torso t;
          t.hips = hips;
          for (int j : body.path(hips, chest_joint))
            if (!body.names[std::size_t(j)].ignored) t.spine.push_back(j);
          if (t.spine.empty()) {
            note(4, "no Spine: the arms part at the hips");
            continue;
          }
          auto neck_nodes = body.path(chest_joint, body.parent(neck_line));
          neck_nodes.insert(neck_nodes.end(), head_chain.begin(), head_chain.end());
          for (int j : neck_nodes)
            if (!body.end_site(j) && !body.names[std::size_t(j)].ignored) t.neck.push_back(j);
          if (t.neck.empty()) {
            note(4, "no Head: nothing above '" + body.name(chest_joint) + "'");
            continue;
          }
          t.head = t.neck.back();
          for (int j : t.neck)
            if (body.names[std::size_t(j)].evidence[kHead] < 0) t.head = j;
          if (t.neck.front() != t.head) t.neck_joint = t.neck.front();
          t.legs[0] = *leg1;
          t.legs[1] = *leg2;
          t.arms[0] = *arm1;
          t.arms[1] = *arm2;
          // Opposite legs and head, like legs, like arms; among equals the larger body.
          const double body_size = body.reach[0] > 0 ? body.reach[0] : 1;
          t.score = -opposite + std::min(ra, rb) / std::max(ra, rb) + arm_ratio +
                    1e-3 * (ra + rb + body.reach[std::size_t(ls)]) / body_size;
          if (t.score > best.score) best = t;
        }
  }
  if (best.hips < 0) {
    if (reason.empty()) reason = "no Hips: no joint has two legs and a spine hanging from it";
    fail(source, reason);
  }
  return best;
}

}  // namespace strider::motion::humanoid_detail
