#pragma once
// The humanoid detector's parts (humanoid.h, docs/design.md §12), shared by its three files:
// humanoid_names.cpp (what a joint's name is evidence of), humanoid_chains.cpp (the body's
// chains and the roles along them: the torso, legs and arms) and humanoid.cpp (up, facing and
// unit, the mapping and its JSON).
#include <array>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "strider/motion/humanoid.h"

namespace strider::motion::humanoid_detail {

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

// What the name of a joint is evidence of: its side, the body parts it may be and whether it
// never gets a role (the tokens, markers and synonyms of humanoid.h's header comment).
NameInfo analyse_name(std::string_view name);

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

  explicit Body(const BvhDocument& d);

  vec3 p(int s, int j) const { return pos[std::size_t(s) * n + std::size_t(j)]; }
  bool end_site(int j) const { return doc.joints[std::size_t(j)].end_site; }
  int parent(int j) const { return doc.joints[std::size_t(j)].parent; }
  const std::string& name(int j) const { return doc.joints[std::size_t(j)].name; }

  // Members of group g: g and every node whose group is g (they sit at g's place).
  // Lines: alive nodes at another place whose parent is a member. Coincident alive leaves
  // count as lines too, for telling a fork (a hand with a thumb) from a bone.
  std::vector<int> lines(int g, int* coincident_leaves = nullptr) const;

  // The main path from `entry`: group tops along the line with the longest reach, up to a fork
  // (two or more ways on) or a leaf. End Sites are included as the last element.
  std::vector<int> chain(int entry) const;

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

struct Limb {
  std::array<int, 4> joints{-1, -1, -1, -1};  // leg: upper, lower, foot, toes; arm: shoulder,
                                              // upper, lower, hand
  int end = -1;                               // the chain's last node
  int side_from_names = 0;
};

struct Torso {
  int hips = -1;
  std::vector<int> spine;  // Hips (excluded) to the joint the arms part from (included)
  std::vector<int> neck;   // after that joint, up to the head chain's end
  int head = -1, neck_joint = -1;
  Limb legs[2], arms[2];
  double score = -std::numeric_limits<double>::infinity();
};

// Throws HumanoidError "SOURCE: not a humanoid: WHAT".
[[noreturn]] void fail(const std::string& source, const std::string& what);

// The hips, spine, neck and head, and the legs and arms with their roles, of the best-scoring
// body in the tree: two legs of like length and a spine from one joint, the spine parting into
// two arms of like length and a neck, the legs and head pointing opposite ways. Throws
// HumanoidError (fail) with the reason of the candidate that came nearest.
Torso find_torso(const Body& body, const std::string& source);

}  // namespace strider::motion::humanoid_detail
