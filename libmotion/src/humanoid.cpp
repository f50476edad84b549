#include "strider/motion/humanoid.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "strider/motion/edit.h"
#include "strider/motion/info.h"
#include "strider/motion/kinematics.h"

namespace strider::motion {

namespace {

constexpr const char* kBoneNames[kHumanBoneCount] = {
    "Hips",          "Spine",         "Chest",         "UpperChest",    "Neck",
    "Head",          "LeftShoulder",  "LeftUpperArm",  "LeftLowerArm",  "LeftHand",
    "RightShoulder", "RightUpperArm", "RightLowerArm", "RightHand",     "LeftUpperLeg",
    "LeftLowerLeg",  "LeftFoot",      "LeftToes",      "RightUpperLeg", "RightLowerLeg",
    "RightFoot",     "RightToes"};

// Body parts without a side: what a name can be evidence of.
enum Part {
  kHips,
  kSpine,
  kChest,
  kNeck,
  kHead,
  kShoulder,
  kUpperArm,
  kLowerArm,
  kHand,
  kUpperLeg,
  kLowerLeg,
  kFoot,
  kToes,
  kPartCount
};

struct NameInfo {
  int side = 0;                               // +1 left, -1 right, 0 none
  std::array<double, kPartCount> evidence{};  // 0 none, -1 weak, -2 strong
  bool ignored = false;  // helper, prop, twist, finger, face or end joint: never a role
};

bool has(const std::string& s, const char* word) { return s.find(word) != std::string::npos; }

std::vector<std::string> name_tokens(std::string_view name) {
  if (const auto colon = name.rfind(':'); colon != std::string_view::npos)
    name = name.substr(colon + 1);  // namespaces: mixamorig:Hips
  std::vector<std::string> out;
  std::string cur;
  auto flush = [&] {
    if (!cur.empty()) out.push_back(cur);
    cur.clear();
  };
  for (std::size_t i = 0; i < name.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(name[i]);
    if (!std::isalnum(c)) {
      flush();
      continue;
    }
    if (!cur.empty()) {
      const unsigned char p = static_cast<unsigned char>(cur.back());
      const bool next_lower =
          i + 1 < name.size() && std::islower(static_cast<unsigned char>(name[i + 1]));
      if ((std::islower(p) && std::isupper(c)) || (!!std::isdigit(p) != !!std::isdigit(c)) ||
          (std::isupper(p) && std::isupper(c) && next_lower))
        flush();
    }
    cur += static_cast<char>(std::tolower(c));
  }
  flush();
  // Rig prefixes: Bip01, Bip001, Character1, ...
  static const char* prefixes[] = {"bip",      "biped",    "character", "char", "mixamorig",
                                   "armature", "skeleton", "rig",       "def"};
  if (out.size() >= 2)
    for (const char* p : prefixes)
      if (out[0] == p) {
        const bool numbered =
            out.size() >= 3 && std::isdigit(static_cast<unsigned char>(out[1][0]));
        out.erase(out.begin(), out.begin() + (numbered ? 2 : 1));
        break;
      }
  return out;
}

NameInfo analyse_name(std::string_view name) {
  NameInfo info;
  auto tokens = name_tokens(name);
  static const char* body_words[] = {"hand",     "foot",   "thigh", "shin",     "shldr", "collar",
                                     "forearm",  "toe",    "hip",   "arm",      "leg",   "knee",
                                     "elbow",    "wrist",  "ankle", "shoulder", "up",    "low",
                                     "clavicle", "finger", "thumb", "index",    "ball",  "calf"};
  std::string core;
  std::vector<std::string> kept;
  for (auto& t : tokens) {
    if (t == "left" || t == "l" || t == "lf" || t == "lft") {
      info.side = 1;
      continue;
    }
    if (t == "right" || t == "r" || t == "rt" || t == "rgt") {
      info.side = -1;
      continue;
    }
    for (const char* w : {"left", "right"})
      if (t.size() > std::string(w).size() && t.rfind(w, 0) == 0) {
        info.side = w[0] == 'l' ? 1 : -1;
        t = t.substr(std::string(w).size());
      }
    if (t.size() > 3 && (t[0] == 'l' || t[0] == 'r'))  // lhand, rfoot, lshldr
      for (const char* w : body_words)
        if (t.compare(1, std::string(w).size(), w) == 0) {
          info.side = t[0] == 'l' ? 1 : -1;
          t = t.substr(1);
          break;
        }
    if (std::isdigit(static_cast<unsigned char>(t[0]))) continue;
    kept.push_back(t);
    core += t;
  }
  static const char* ignored_words[] = {
      "twist",   "roll", "finger", "thumb",  "index", "middle", "ring", "pinky",  "little",
      "rigmesh", "mesh", "prop",   "helper", "dummy", "eye",    "jaw",  "tongue", "teeth",
      "brow",    "nose", "cheek",  "weapon", "share", "nub",    "bone"};
  for (const char* w : ignored_words)
    if (has(core, w)) info.ignored = true;
  static const char* ignored_tokens[] = {"end",    "site", "tip",  "top", "ik",  "pole",
                                         "target", "ctrl", "null", "lip", "lid", "ear"};
  for (const auto& t : kept)
    for (const char* w : ignored_tokens)
      if (t == w) info.ignored = true;
  auto& e = info.evidence;
  auto set = [&](Part p, double v) { e[p] = std::min(e[p], v); };
  // Legs.
  const bool upper_leg =
      has(core, "thigh") || has(core, "upleg") || has(core, "upperleg") || has(core, "femur");
  if (upper_leg) set(kUpperLeg, -2);
  if (has(core, "pelvis")) set(kHips, -2);
  if (has(core, "hip")) {
    if (info.side != 0)
      set(kUpperLeg, -1.5);
    else
      set(kHips, -2);
  }
  if (has(core, "knee") || has(core, "shin") || has(core, "calf") || has(core, "lowerleg") ||
      has(core, "tibia") || has(core, "loleg"))
    set(kLowerLeg, -2);
  else if (has(core, "leg") && !upper_leg)
    set(kLowerLeg, -1.5);
  const bool toe = has(core, "toe") || has(core, "ball");
  if (toe) set(kToes, -2);
  if (has(core, "ankle") || (has(core, "foot") && !toe)) set(kFoot, -2);
  // Arms.
  if (has(core, "clavicle") || has(core, "collar") || has(core, "clav")) set(kShoulder, -2);
  const bool upper_arm = has(core, "upperarm") || has(core, "uparm") || has(core, "shldr") ||
                         has(core, "bicep") || has(core, "humerus");
  const bool fore_arm = has(core, "forearm") || has(core, "lowerarm") || has(core, "elbow") ||
                        has(core, "loarm") || has(core, "ulna");
  if (upper_arm) set(kUpperArm, -2);
  if (fore_arm) set(kLowerArm, -2);
  if (has(core, "shoulder")) {
    set(kShoulder, -1);
    set(kUpperArm, -1);
  }
  if (has(core, "arm") && !upper_arm && !fore_arm) set(kUpperArm, -1.5);
  if (has(core, "hand") || has(core, "wrist")) set(kHand, -2);
  // Torso and head.
  if (has(core, "spine") || has(core, "abdom") || has(core, "torso") || has(core, "back") ||
      has(core, "waist"))
    set(kSpine, -1);
  if (has(core, "chest") || has(core, "thorax")) set(kChest, -2);
  if (has(core, "neck")) set(kNeck, -2);
  if (has(core, "head") || has(core, "skull")) set(kHead, -2);
  return info;
}

// What the detector sees of a document: sampled world positions, bone lengths, groups of
// coincident nodes and the nodes that take part in chains.
struct Body {
  const BvhDocument& doc;
  int n = 0, samples = 0;
  std::vector<vec3> pos;  // samples x n
  std::vector<std::vector<int>> kids;
  std::vector<double> len;  // mean distance to the parent over the samples
  std::vector<int> top;     // the group (topmost coincident ancestor) of each node
  std::vector<NameInfo> names;
  std::vector<char> alive;  // takes part in chains
  std::vector<double> reach;
  double eps = 0;

  explicit Body(const BvhDocument& d) : doc(d), n(static_cast<int>(d.joints.size())) {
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
      top[std::size_t(j)] =
          (parent < 0 || len[std::size_t(j)] > eps) ? j : top[std::size_t(parent)];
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

  vec3 p(int s, int j) const { return pos[std::size_t(s) * n + std::size_t(j)]; }
  bool end_site(int j) const { return doc.joints[std::size_t(j)].end_site; }
  int parent(int j) const { return doc.joints[std::size_t(j)].parent; }
  const std::string& name(int j) const { return doc.joints[std::size_t(j)].name; }

  // Members of group g: g and every node whose group is g (they sit at g's place).
  // Lines: alive nodes at another place whose parent is a member. Coincident alive leaves
  // count as lines too, for telling a fork (a hand with a thumb) from a bone.
  std::vector<int> lines(int g, int* coincident_leaves = nullptr) const {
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

  // The main path from `entry`: group tops along the line with the longest reach, up to a fork
  // (two or more ways on) or a leaf. End Sites are included as the last element.
  std::vector<int> chain(int entry) const {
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

  int depth(int j) const {
    int d = 0;
    for (; j >= 0; j = parent(j)) ++d;
    return d;
  }
  int lca(int a, int b) const {
    int da = depth(a), db = depth(b);
    for (; da > db; --da) a = parent(a);
    for (; db > da; --db) b = parent(b);
    while (a != b) {
      a = parent(a);
      b = parent(b);
    }
    return a;
  }
  // Joints on the tree path from `from` (excluded) down to `to` (included).
  std::vector<int> path(int from, int to) const {
    std::vector<int> out;
    for (int j = to; j >= 0 && j != from; j = parent(j)) out.push_back(j);
    std::reverse(out.begin(), out.end());
    return out;
  }
  // Mean over the samples of the unit direction from a to b.
  vec3 mean_direction(int a, int b) const {
    vec3 sum;
    for (int s = 0; s < samples; ++s) {
      const vec3 d = p(s, b) - p(s, a);
      const double l = length(d);
      if (l > 0) sum = sum + d * (1.0 / l);
    }
    return sum * (1.0 / samples);
  }
};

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

struct Limb {
  std::array<int, 4> joints{-1, -1, -1, -1};  // leg: upper, lower, foot, toes; arm: shoulder,
                                              // upper, lower, hand
  int end = -1;                               // the chain's last node
  int side_from_names = 0;
};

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

struct Torso {
  int hips = -1;
  std::vector<int> spine;  // Hips (excluded) to the joint the arms part from (included)
  std::vector<int> neck;   // after that joint, up to the head chain's end
  int head = -1, neck_joint = -1;
  Limb legs[2], arms[2];
  double score = -std::numeric_limits<double>::infinity();
};

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw HumanoidError(source + ": not a humanoid: " + what);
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

vec3 horizontal(vec3 v, vec3 up) { return v - up * dot(v, up); }

SignedAxis nearest_axis(vec3 v, int exclude) {
  SignedAxis best{exclude == 0 ? 1 : 0, 1};
  double best_v = -1;
  for (int a = 0; a < 3; ++a) {
    if (a == exclude) continue;
    const double c = at(v, a);
    if (std::fabs(c) > best_v) {
      best_v = std::fabs(c);
      best = {a, c >= 0 ? 1 : -1};
    }
  }
  return best;
}

int bone_index(HumanBone b) { return static_cast<int>(b); }

struct Frame {
  vec3 up;
  std::vector<vec3> forward;  // per sample, unit or zero
};

// Up and per-sample forward from mapped joints (indices into the document; -1 where absent).
Frame body_frame(const Body& body, const std::array<int, kHumanBoneCount>& j) {
  auto at_bone = [&](HumanBone b) { return j[std::size_t(bone_index(b))]; };
  const int lf = at_bone(HumanBone::LeftFoot), rf = at_bone(HumanBone::RightFoot),
            head = at_bone(HumanBone::Head);
  Frame fr;
  vec3 sum;
  for (int s = 0; s < body.samples; ++s) {
    const vec3 d = body.p(s, head) - (body.p(s, lf) + body.p(s, rf)) * 0.5;
    const double l = length(d);
    if (l > 0) sum = sum + d * (1.0 / l);
  }
  const SignedAxis up = nearest_axis(sum, -1);
  fr.up = direction(up);
  // Toes (or the foot's End Site) ahead of the ankle; else the knee ahead of the leg's line.
  auto foot_tip = [&](HumanBone foot, HumanBone toes) {
    const int t = at_bone(toes);
    if (t >= 0) return t;
    const int f = at_bone(foot);
    int best = -1;
    double best_len = 0;
    for (int k : body.kids[std::size_t(f)])
      if (body.len[std::size_t(k)] > best_len) {
        best_len = body.len[std::size_t(k)];
        best = k;
      }
    return best_len > body.eps ? best : -1;
  };
  const int lt = foot_tip(HumanBone::LeftFoot, HumanBone::LeftToes);
  const int rt = foot_tip(HumanBone::RightFoot, HumanBone::RightToes);
  fr.forward.resize(std::size_t(body.samples));
  for (int s = 0; s < body.samples; ++s) {
    vec3 f;
    if (lt >= 0) f = f + horizontal(body.p(s, lt) - body.p(s, lf), fr.up);
    if (rt >= 0) f = f + horizontal(body.p(s, rt) - body.p(s, rf), fr.up);
    if (length(f) < body.eps) {
      for (auto [hip, knee, foot] :
           {std::array<HumanBone, 3>{HumanBone::LeftUpperLeg, HumanBone::LeftLowerLeg,
                                     HumanBone::LeftFoot},
            std::array<HumanBone, 3>{HumanBone::RightUpperLeg, HumanBone::RightLowerLeg,
                                     HumanBone::RightFoot}}) {
        const vec3 mid = (body.p(s, at_bone(hip)) + body.p(s, at_bone(foot))) * 0.5;
        f = f + horizontal(body.p(s, at_bone(knee)) - mid, fr.up);
      }
    }
    const double l = length(f);
    fr.forward[std::size_t(s)] = l > body.eps ? f * (1.0 / l) : vec3{};
  }
  return fr;
}

// +1 if `a` lies on the body's left of `b` over the samples, -1 if on its right, 0 if unclear.
int left_of(const Body& body, const Frame& fr, int a, int b) {
  double sum = 0;
  int counted = 0;
  for (int s = 0; s < body.samples; ++s) {
    const vec3 f = fr.forward[std::size_t(s)];
    if (length(f) == 0) continue;
    const vec3 left = cross(fr.up, f);
    const vec3 d = body.p(s, a) - body.p(s, b);
    const double l = length(d);
    if (l == 0) continue;
    sum += dot(d, left) / l;
    ++counted;
  }
  if (counted == 0) return 0;
  const double mean = sum / counted;
  return mean > 0.2 ? 1 : (mean < -0.2 ? -1 : 0);
}

void measure(const Body& body, const std::array<int, kHumanBoneCount>& j, HumanoidMap& map) {
  const Frame fr = body_frame(body, j);
  map.up = nearest_axis(fr.up, -1);
  vec3 f = fr.forward.front();
  if (length(f) == 0)
    for (const vec3& g : fr.forward) f = f + g;
  map.forward =
      length(f) > 0 ? nearest_axis(f, map.up.axis) : SignedAxis{map.up.axis == 2 ? 1 : 2, 1};
  // Unit: hip-to-ankle plus hips-to-head, in bone length.
  auto path_length = [&](int from, int to) {
    double l = 0;
    for (int k = to; k >= 0 && k != from; k = body.parent(k)) l += body.len[std::size_t(k)];
    return l;
  };
  auto bone = [&](HumanBone b) { return j[std::size_t(bone_index(b))]; };
  const double legs =
      0.5 * (path_length(bone(HumanBone::LeftUpperLeg), bone(HumanBone::LeftFoot)) +
             path_length(bone(HumanBone::RightUpperLeg), bone(HumanBone::RightFoot)));
  const double body_units = legs + path_length(bone(HumanBone::Hips), bone(HumanBone::Head));
  map.metres_per_unit = length_unit_for(body_units, 1.25).metres;
}

}  // namespace

const char* to_string(HumanBone bone) { return kBoneNames[static_cast<int>(bone)]; }

std::optional<HumanBone> human_bone_from_string(std::string_view name) {
  for (int b = 0; b < kHumanBoneCount; ++b)
    if (name == kBoneNames[b]) return static_cast<HumanBone>(b);
  return std::nullopt;
}

bool is_required(HumanBone bone) {
  switch (bone) {
    case HumanBone::Chest:
    case HumanBone::UpperChest:
    case HumanBone::Neck:
    case HumanBone::LeftShoulder:
    case HumanBone::RightShoulder:
    case HumanBone::LeftToes:
    case HumanBone::RightToes:
      return false;
    default:
      return true;
  }
}

std::string to_string(SignedAxis a) {
  return std::string(a.sign < 0 ? "-" : "+") + static_cast<char>('x' + a.axis);
}

SignedAxis signed_axis_from_string(std::string_view text) {
  std::string_view t = text;
  int sign = 1;
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) {
    sign = t[0] == '-' ? -1 : 1;
    t.remove_prefix(1);
  }
  if (t.size() == 1) {
    const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(t[0])));
    if (c >= 'x' && c <= 'z') return {c - 'x', sign};
  }
  throw std::invalid_argument("'" + std::string(text) + "' is not an axis (+x, -y, z, ...)");
}

vec3 direction(SignedAxis a) {
  vec3 v;
  at(v, a.axis) = a.sign;
  return v;
}

HumanoidMap detect_humanoid(const BvhDocument& doc, const std::string& source) {
  if (doc.joints.empty()) fail(source, "no Hips: the file has no joints");
  const Body body(doc);
  Torso t = find_torso(body, source);
  std::array<int, kHumanBoneCount> j;
  j.fill(-1);
  auto put = [&](HumanBone b, int node) { j[std::size_t(bone_index(b))] = node; };
  put(HumanBone::Hips, t.hips);
  const auto& sp = t.spine;
  put(HumanBone::Spine, sp.front());
  if (sp.size() == 2) put(HumanBone::Chest, sp[1]);
  if (sp.size() >= 3) {
    put(HumanBone::Chest, sp[sp.size() / 2]);
    put(HumanBone::UpperChest, sp.back());
  }
  put(HumanBone::Neck, t.neck_joint);
  put(HumanBone::Head, t.head);
  // Sides: provisional by names, then by the body's left (up x forward).
  auto place = [&](const Limb& left, const Limb& right, bool leg) {
    const HumanBone l0 = leg ? HumanBone::LeftUpperLeg : HumanBone::LeftShoulder;
    const HumanBone r0 = leg ? HumanBone::RightUpperLeg : HumanBone::RightShoulder;
    for (int k = 0; k < 4; ++k) {
      put(static_cast<HumanBone>(bone_index(l0) + k), left.joints[std::size_t(k)]);
      put(static_cast<HumanBone>(bone_index(r0) + k), right.joints[std::size_t(k)]);
    }
  };
  auto order = [](const Limb& a, const Limb& b) { return a.side_from_names >= b.side_from_names; };
  const bool legs_named = order(t.legs[0], t.legs[1]);
  const bool arms_named = order(t.arms[0], t.arms[1]);
  place(legs_named ? t.legs[0] : t.legs[1], legs_named ? t.legs[1] : t.legs[0], true);
  place(arms_named ? t.arms[0] : t.arms[1], arms_named ? t.arms[1] : t.arms[0], false);
  const Frame fr = body_frame(body, j);
  const int legs_side = left_of(body, fr, t.legs[0].joints[0], t.legs[1].joints[0]);
  const int arms_side = left_of(body, fr, t.arms[0].joints[1], t.arms[1].joints[1]);
  if (legs_side != 0)
    place(legs_side > 0 ? t.legs[0] : t.legs[1], legs_side > 0 ? t.legs[1] : t.legs[0], true);
  if (arms_side != 0)
    place(arms_side > 0 ? t.arms[0] : t.arms[1], arms_side > 0 ? t.arms[1] : t.arms[0], false);
  HumanoidMap map;
  for (int b = 0; b < kHumanBoneCount; ++b)
    if (j[std::size_t(b)] >= 0)
      map.bones[std::size_t(b)] = doc.joints[std::size_t(j[std::size_t(b)])].name;
  measure(body, j, map);
  return map;
}

std::array<int, kHumanBoneCount> resolve_bones(const HumanoidMap& map, const BvhDocument& doc,
                                               const std::string& source) {
  std::array<int, kHumanBoneCount> j;
  j.fill(-1);
  for (int b = 0; b < kHumanBoneCount; ++b) {
    const std::string& name = map.bones[std::size_t(b)];
    if (name.empty()) {
      if (is_required(static_cast<HumanBone>(b)))
        throw HumanoidError(source + ": mapping: required bone " + kBoneNames[b] +
                            " is not mapped");
      continue;
    }
    const int k = doc.find_joint(name);
    if (k < 0)
      throw HumanoidError(source + ": mapping: " + kBoneNames[b] + " names joint '" + name +
                          "', which the file does not have");
    for (int c = 0; c < b; ++c)
      if (j[std::size_t(c)] == k)
        throw HumanoidError(source + ": mapping: joint '" + name + "' is named for both " +
                            kBoneNames[c] + " and " + kBoneNames[b]);
    j[std::size_t(b)] = k;
  }
  return j;
}

void measure_frame(const BvhDocument& doc, HumanoidMap& map, const std::string& source) {
  const auto j = resolve_bones(map, doc, source);
  const Body body(doc);
  measure(body, j, map);
}

nlohmann::ordered_json to_json(const HumanoidMap& map) {
  nlohmann::ordered_json bones = nlohmann::ordered_json::object();
  for (int b = 0; b < kHumanBoneCount; ++b)
    if (!map.bones[std::size_t(b)].empty()) bones[kBoneNames[b]] = map.bones[std::size_t(b)];
  return {{"up", to_string(map.up)},
          {"metres_per_unit", map.metres_per_unit},
          {"forward", to_string(map.forward)},
          {"bones", bones}};
}

HumanoidMapJson humanoid_map_from_json(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object()) throw HumanoidError(source + ": mapping: expected a JSON object");
  HumanoidMapJson out;
  auto axis = [&](const char* key) {
    const auto& v = j.at(key);
    if (!v.is_string())
      throw HumanoidError(source + ": mapping: \"" + key + "\" must be a string such as \"+y\"");
    try {
      return signed_axis_from_string(v.get<std::string>());
    } catch (const std::invalid_argument& e) {
      throw HumanoidError(source + ": mapping: \"" + key + "\": " + e.what());
    }
  };
  for (const auto& [key, value] : j.items()) {
    if (key == "up") {
      out.map.up = axis("up");
      out.has_up = true;
    } else if (key == "forward") {
      out.map.forward = axis("forward");
      out.has_forward = true;
    } else if (key == "metres_per_unit") {
      if (!value.is_number() || !(value.get<double>() > 0) || !std::isfinite(value.get<double>()))
        throw HumanoidError(source + ": mapping: \"metres_per_unit\" must be a positive number");
      out.map.metres_per_unit = value.get<double>();
      out.has_metres_per_unit = true;
    } else if (key == "bones") {
      if (!value.is_object())
        throw HumanoidError(source + ": mapping: \"bones\" must be an object");
      for (const auto& [bone, joint] : value.items()) {
        const auto b = human_bone_from_string(bone);
        if (!b)
          throw HumanoidError(source + ": mapping: \"" + bone +
                              "\" is not a Unity Humanoid bone (Hips, LeftUpperLeg, ...)");
        if (!joint.is_string() || joint.get<std::string>().empty())
          throw HumanoidError(source + ": mapping: bone \"" + bone +
                              "\" must name a joint (a non-empty string)");
        out.map[*b] = joint.get<std::string>();
      }
    } else {
      throw HumanoidError(source + ": mapping: unknown key \"" + key +
                          "\" (expected up, metres_per_unit, forward, bones)");
    }
  }
  if (out.has_up && out.has_forward && out.map.up.axis == out.map.forward.axis)
    throw HumanoidError(source + ": mapping: \"forward\" must be perpendicular to \"up\"");
  return out;
}

HumanoidMap apply_mapping(const BvhDocument& doc, const nlohmann::json& mapping,
                          const std::string& source) {
  HumanoidMapJson m = humanoid_map_from_json(mapping, source);
  HumanoidMap measured = m.map;
  measure_frame(doc, measured, source);
  if (!m.has_up) m.map.up = measured.up;
  if (!m.has_forward) m.map.forward = measured.forward;
  if (!m.has_metres_per_unit) m.map.metres_per_unit = measured.metres_per_unit;
  if (m.map.up.axis == m.map.forward.axis)
    throw HumanoidError(source + ": mapping: \"forward\" must be perpendicular to \"up\"");
  return m.map;
}

quat up_axis_rotation(SignedAxis from, SignedAxis to) {
  if (from == to) return {};
  if (from.axis == to.axis) {
    const int other = from.axis == 0 ? 1 : 0;
    return quat_from_axis(other, kPi);
  }
  const vec3 a = cross(direction(from), direction(to));
  const double h = std::sqrt(0.5);
  return {h, a.x * h, a.y * h, a.z * h};
}

BvhDocument change_up_axis(const BvhDocument& doc, SignedAxis from, SignedAxis to) {
  BvhDocument out = doc;
  if (from == to) return out;
  const quat r = up_axis_rotation(from, to);
  const quat ri = conjugate(r);
  // The turn as a signed permutation: axis a goes to axis perm[a] with sign sgn[a].
  std::array<int, 3> perm{};
  std::array<double, 3> sgn{};
  for (int a = 0; a < 3; ++a) {
    vec3 e;
    at(e, a) = 1;
    const vec3 t = rotate(r, e);
    for (int b = 0; b < 3; ++b)
      if (std::fabs(at(t, b)) > 0.5) {
        perm[std::size_t(a)] = b;
        sgn[std::size_t(a)] = at(t, b) > 0 ? 1 : -1;
      }
  }
  auto turn = [&](vec3 v) {
    vec3 o;
    for (int a = 0; a < 3; ++a) at(o, perm[std::size_t(a)]) = sgn[std::size_t(a)] * at(v, a);
    return o;
  };
  for (auto& j : out.joints) j.offset = turn(j.offset);
  std::vector<std::vector<int>> rot(doc.joints.size());
  for (std::size_t k = 0; k < doc.joints.size(); ++k) {
    const BvhJoint& j = doc.joints[k];
    rot[k] = rotation_channels(j);
    std::array<bool, 3> pos_axes{};
    int positions = 0;
    for (Channel c : j.channels)
      if (is_position(c)) {
        pos_axes[std::size_t(axis_of(c))] = true;
        ++positions;
      }
    for (int a = 0; a < 3; ++a)
      if (pos_axes[std::size_t(a)] && !pos_axes[std::size_t(perm[std::size_t(a)])])
        throw std::invalid_argument("joint '" + j.name +
                                    "': its position channels cannot hold the turned values");
    if (!rot[k].empty() && rot[k].size() != 3)
      throw std::invalid_argument("joint '" + j.name + "' has " + std::to_string(rot[k].size()) +
                                  " rotation channels; turning it needs 3");
  }
  for (int f = 0; f < doc.frame_count; ++f) {
    const double* src = doc.frame(f);
    double* dst = out.frame(f);
    for (std::size_t k = 0; k < doc.joints.size(); ++k) {
      const BvhJoint& j = doc.joints[k];
      if (j.channels.empty()) continue;
      const Transform t = local_transform(j, src);
      set_local_translation(out.joints[k], dst, turn(t.translation));
      if (rot[k].size() == 3)
        set_local_rotation(out.joints[k], dst, r * t.rotation * ri, f > 0 ? out.frame(f - 1) : src);
    }
  }
  return out;
}

BvhDocument convert_up_and_units(const BvhDocument& doc, const std::string& source,
                                 std::optional<SignedAxis> up,
                                 std::optional<double> metres_per_unit) {
  if (metres_per_unit && !(*metres_per_unit > 0 && std::isfinite(*metres_per_unit)))
    throw std::invalid_argument("metres per unit must be positive");
  HumanoidMap map;
  try {
    map = detect_humanoid(doc, source);
  } catch (const HumanoidError& e) {
    throw HumanoidError(std::string(e.what()) +
                        " (--up and --units need the file's own up axis and unit)");
  }
  BvhDocument out = up ? change_up_axis(doc, map.up, *up) : doc;
  if (metres_per_unit) scale_lengths(out, map.metres_per_unit / *metres_per_unit);
  return out;
}

}  // namespace strider::motion
