#include "strider/motion/augment.h"

#include <array>
#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <utility>

#include "strider/common/random.h"
#include "strider/motion/edit.h"
#include "strider/motion/kinematics.h"

namespace strider::motion {

namespace {

// The draws of one augmentation for copy `copy` of take `take`: a SplitMix64 stream seeded from
// the augmentation's own tag and (take, copy), so each copy is the same on every machine.
SplitMix64 copy_stream(std::uint64_t tag, int take, int copy) {
  return SplitMix64(tag ^ (std::uint64_t(std::uint32_t(take)) << 20) ^
                    std::uint64_t(std::uint32_t(copy)));
}

// A factor log-uniform in [1 / (1 + spread), 1 + spread].
double log_uniform_factor(SplitMix64& rng, double spread) {
  const double span = std::log1p(spread);
  return std::exp(rng.uniform(-span, span));
}

}  // namespace

std::vector<double> bone_length_factors(const SkeletonProfile& profile, double spread, int take,
                                        int copy) {
  if (!(spread >= 0 && spread <= 1))
    throw std::invalid_argument("the bone-length spread must be in [0, 1]");
  const std::size_t n = profile.joints.size();
  SplitMix64 rng = copy_stream(0x70726f706f727469ULL, take, copy);
  std::vector<double> factors(n, 1.0);
  std::vector<int> partner(n, -1);
  for (const auto& [a, b] : profile_mirror_pairs(profile)) {
    partner[std::size_t(a)] = b;
    partner[std::size_t(b)] = a;
  }
  for (std::size_t j = 1; j < n; ++j) {
    const double f = log_uniform_factor(rng, spread);  // drawn for every point: a fixed stream
    // The second of a left/right pair takes the first's factor.
    factors[j] =
        partner[j] >= 0 && std::size_t(partner[j]) < j ? factors[std::size_t(partner[j])] : f;
  }
  return factors;
}

std::array<double, 2> shoulder_factors(double spread, int take, int copy) {
  if (!(spread >= 0 && spread <= 3))
    throw std::invalid_argument("the shoulder spread must be in [0, 3]");
  SplitMix64 rng = copy_stream(0x73686f756c646572ULL, take, copy);
  // A braced list is evaluated left to right: inner first.
  return {log_uniform_factor(rng, spread), log_uniform_factor(rng, spread)};
}

BvhDocument with_bone_lengths(const BvhDocument& doc, const SkeletonProfile& profile,
                              const std::vector<int>& joint_map,
                              const std::vector<double>& factors) {
  const std::size_t n = profile.joints.size();
  if (factors.size() != n || joint_map.size() != n)
    throw std::invalid_argument("with_bone_lengths: " + std::to_string(factors.size()) +
                                " factors and " + std::to_string(joint_map.size()) +
                                " mapped joints for " + std::to_string(n) + " points");
  for (double f : factors)
    if (!std::isfinite(f) || f <= 0)
      throw std::invalid_argument("with_bone_lengths: a factor is not finite and positive");
  std::vector<double> node(doc.joints.size(), 1.0);
  for (std::size_t j = 1; j < n; ++j) {
    const int stop = joint_map[std::size_t(profile.parents[j])];
    for (int a = joint_map[j]; a >= 0 && a != stop; a = doc.joints[std::size_t(a)].parent)
      node[std::size_t(a)] = factors[j];
  }
  BvhDocument out = doc;
  scale_joint_lengths(out, node);
  // The hips' own translation (its chain from the root) follows the legs.
  const double legs = leg_length_m(out, profile, joint_map) / leg_length_m(doc, profile, joint_map);
  std::vector<double> root(doc.joints.size(), 1.0);
  for (int a = joint_map[0]; a >= 0; a = doc.joints[std::size_t(a)].parent)
    root[std::size_t(a)] = legs;
  scale_joint_lengths(out, root);
  return out;
}

namespace {

// A joint's translation channels: their row slots by axis (x, y, z; -1 where none) and their
// count. A joint with one or two cannot be moved in any direction without mixing axes.
int translation_slots(const BvhJoint& joint, std::array<int, 3>& slot) {
  int n = 0;
  slot = {-1, -1, -1};
  for (std::size_t c = 0; c < joint.channels.size(); ++c)
    if (is_position(joint.channels[c])) {
      ++n;
      slot[std::size_t(axis_of(joint.channels[c]))] = joint.first_channel + int(c);
    }
  return n;
}

// Adds v to a joint's three translation channels in one row.
void add_translation(double* row, const std::array<int, 3>& slot, vec3 v) {
  row[slot[0]] += v.x;
  row[slot[1]] += v.y;
  row[slot[2]] += v.z;
}

}  // namespace

std::vector<quat> placement_turns(const BvhDocument& doc, const SkeletonProfile& profile,
                                  const std::vector<int>& joint_map, double degrees, int take,
                                  int copy) {
  if (!(degrees >= 0 && degrees <= 30))
    throw std::invalid_argument("the placement jitter must be in [0, 30] degrees");
  const std::size_t n = profile.joints.size();
  if (joint_map.size() != n)
    throw std::invalid_argument("placement_turns: one mapped joint per point");
  std::vector<quat> turns(n);
  if (degrees == 0 || n != kSharedPoints) return turns;
  SplitMix64 rng = copy_stream(0x706c6163656d656eULL, take, copy);
  // Every rotation zero, each OFFSET is in the root's frame.
  const std::vector<vec3> rest = rest_positions(doc);
  std::vector<int> partner(n, -1);
  for (const auto& [a, b] : profile_mirror_pairs(profile)) {
    partner[std::size_t(a)] = b;
    partner[std::size_t(b)] = a;
  }
  // The points whose place differs most between rigs: the spine's joints and head, where a
  // clavicle, a shoulder and a hip socket sit, and the toe. The limbs' own joints (elbow, wrist,
  // knee, ankle) are not turned: that would bend the limb in every frame.
  static constexpr std::array<int, 12> kPlaced = {1, 2, 3, 4, 5, 6, 9, 10, 13, 16, 17, 20};
  const double limit = degrees * std::acos(-1.0) / 180;
  std::vector<vec3> axis(n);
  std::vector<double> angle(n, 0);
  for (std::size_t j = 1; j < n; ++j) {
    // Drawn for every point, placed or not: a fixed stream.
    vec3 a{rng.normal(), rng.normal(), rng.normal()};
    const double turn = rng.uniform(-limit, limit);
    const double len = length(a);
    axis[j] = len > 1e-12 ? a * (1 / len) : vec3{1, 0, 0};
    angle[j] = turn;
  }
  for (int j : kPlaced) {
    const auto u = std::size_t(j);
    if (profile.is_virtual(j) || joint_map[u] < 0) continue;
    vec3 a = axis[u];
    double turn = angle[u];
    const int q = partner[u];
    if (q >= 0 && q < j && !profile.is_virtual(q) && joint_map[std::size_t(q)] >= 0) {
      // The second of a left/right pair: the first's turn mirrored across the plane between
      // them (a reflection M turns a rotation about a into one about -M a, by the same angle).
      const vec3 across =
          rest[std::size_t(joint_map[u])] - rest[std::size_t(joint_map[std::size_t(q)])];
      const double d = length(across);
      if (d > 1e-12) {
        const vec3 m = across * (1 / d), b = axis[std::size_t(q)];
        a = m * (2 * dot(b, m)) - b;
        turn = angle[std::size_t(q)];
      }
    }
    turns[u] = {std::cos(turn / 2), a.x * std::sin(turn / 2), a.y * std::sin(turn / 2),
                a.z * std::sin(turn / 2)};
  }
  return turns;
}

BvhDocument with_placements(const BvhDocument& doc, const SkeletonProfile& profile,
                            const std::vector<int>& joint_map, const std::vector<quat>& turns) {
  if (turns.size() != profile.joints.size() || joint_map.size() != turns.size())
    throw std::invalid_argument("with_placements: one turn and one mapped joint per point");
  BvhDocument out = doc;
  for (std::size_t j = 1; j < turns.size(); ++j) {
    const quat& q = turns[j];
    if (q.w == 1 || joint_map[j] < 0 || profile.is_virtual(int(j))) continue;
    BvhJoint& joint = out.joints[std::size_t(joint_map[j])];
    std::array<int, 3> slot{};
    const int translations = translation_slots(joint, slot);
    if (translations != 0 && translations != 3) continue;
    joint.offset = rotate(q, joint.offset);
    if (translations == 3)
      for (int f = 0; f < out.frame_count; ++f) {
        double* row = out.frame(f);
        const vec3 v{row[slot[0]], row[slot[1]], row[slot[2]]};
        add_translation(row, slot, rotate(q, v) - v);
      }
  }
  return out;
}

double hips_shift_draw(double metres, int take, int copy) {
  if (!(metres >= 0 && metres <= 0.3))
    throw std::invalid_argument("the hips shift must be in [0, 0.3] m");
  SplitMix64 rng = copy_stream(0x6869707368696674ULL, take, copy);
  return rng.uniform(-metres, metres);
}

double speed_factor_draw(double spread, int take, int copy) {
  if (!(spread >= 0 && spread <= 1))
    throw std::invalid_argument("the speed spread must be in [0, 1]");
  SplitMix64 rng = copy_stream(0x7370656564666163ULL, take, copy);
  return log_uniform_factor(rng, spread);
}

BvhDocument copy_source(const BvhDocument& raw, const PrepConfig& config, int take, int copy) {
  if (copy < 1 || config.speed_jitter <= 0) return resample(raw, config.fps);
  BvhDocument played = raw;
  played.frame_time /= speed_factor_draw(config.speed_jitter, take, copy);
  return resample(played, config.fps);
}

BvhDocument with_hips_shift(const BvhDocument& doc, const SkeletonProfile& profile,
                            const std::vector<int>& joint_map, double metres) {
  if (joint_map.size() != profile.joints.size() || profile.joints.size() < 2)
    throw std::invalid_argument("with_hips_shift: one mapped joint per point");
  if (!std::isfinite(metres))
    throw std::invalid_argument("with_hips_shift: a shift that is not finite");
  const int hips = joint_map[0];
  if (metres == 0 || hips < 0 || profile.is_virtual(0)) return doc;
  // The pelvis's up: from the hips joint to the first point up the spine (spine, chest, neck,
  // head: a CMU LowerBack sits on the hips) that is apart from it in the rest pose (every
  // rotation zero: the hips joint's frame is the root's).
  const std::vector<vec3> rest = rest_positions(doc);
  vec3 up{0, 0, 0};
  for (std::size_t j = 1; j < std::min<std::size_t>(5, joint_map.size()) && length(up) < 1e-9; ++j)
    if (joint_map[j] >= 0 && profile.parents[j] == int(j) - 1)
      up = rest[std::size_t(joint_map[j])] - rest[std::size_t(hips)];
  const double scale = profile.metres_per_unit * profile.body_scale;
  if (!(length(up) > 1e-12) || !(scale > 0)) return doc;
  const vec3 shift = up * (metres / scale / length(up));
  std::array<int, 3> own{};
  if (translation_slots(doc.joints[std::size_t(hips)], own) != 3) return doc;  // cannot move it
  std::vector<std::pair<std::size_t, std::array<int, 3>>> children;            // node, its slots
  for (std::size_t k = 0; k < doc.joints.size(); ++k)
    if (doc.joints[k].parent == hips) {
      std::array<int, 3> slot{};
      const int translations = translation_slots(doc.joints[k], slot);
      if (translations != 0 && translations != 3) return doc;
      children.emplace_back(k, slot);
    }
  // The hips joint moves by `shift` in its own frame (by its rotation times `shift` in its
  // parent's), and every child's place on it moves back by as much, so that no other joint
  // moves in the world.
  BvhDocument out = doc;
  const BvhJoint& joint = doc.joints[std::size_t(hips)];
  for (int f = 0; f < out.frame_count; ++f) {
    double* row = out.frame(f);
    add_translation(row, own, rotate(local_transform(joint, row).rotation, shift));
    for (const auto& [k, slot] : children)
      if (slot[0] >= 0) add_translation(row, slot, -shift);
  }
  for (const auto& [k, slot] : children) out.joints[k].offset = out.joints[k].offset - shift;
  return out;
}

namespace {

// Adds to each rotation channel of point `point`'s joint a seeded course c + a sin(2 pi t / T +
// phi) within `degrees`, T in [shortest_period_s, kLongestSwingPeriodS) (with_limb_swing),
// drawing its three courses from `rng` whether or not the point can turn, so the stream stays
// fixed.
void swing_point(BvhDocument& out, const SkeletonProfile& profile,
                 const std::vector<int>& joint_map, int point, double degrees,
                 double shortest_period_s, SplitMix64& rng) {
  std::array<double, 4> course[3];
  for (auto& c : course)
    c = {rng.uniform(-degrees / 2, degrees / 2), rng.uniform(0, degrees / 2),
         rng.uniform(shortest_period_s, kLongestSwingPeriodS), rng.uniform(0, 2 * kPi)};
  if (degrees == 0 || profile.is_virtual(point)) return;
  const BvhJoint& joint = out.joints[std::size_t(joint_map[std::size_t(point)])];
  const auto channels = rotation_channels(joint);
  if (channels.size() != 3) return;
  for (int f = 0; f < out.frame_count; ++f) {
    const double t = f * out.frame_time;
    for (std::size_t k = 0; k < 3; ++k) {
      const auto& [c, a, period, phase] = course[k];
      out.frame(f)[joint.first_channel + channels[k]] +=
          c + a * std::sin(2 * kPi * t / period + phase);
    }
  }
}

// `what` names the caller in the joint map's error.
void check_swing(const char* what, const SkeletonProfile& profile,
                 const std::vector<int>& joint_map, std::initializer_list<double> angles,
                 double shortest_period_s) {
  for (double degrees : angles)
    if (!(degrees >= 0 && degrees <= 90))
      throw std::invalid_argument("the limb swing must be in [0, 90] degrees");
  if (!(shortest_period_s >= kShortestSwingPeriodS && shortest_period_s <= kLongestSwingPeriodS))
    throw std::invalid_argument("the swing's shortest period must be in [0.25, 4] s");
  if (joint_map.size() != profile.joints.size())
    throw std::invalid_argument(std::string(what) + ": the joint map does not fit the profile");
}

// The first point whose parent is `point` (-1: none).
int first_child(const SkeletonProfile& profile, int point) {
  for (std::size_t j = 0; j < profile.parents.size(); ++j)
    if (profile.parents[j] == point) return int(j);
  return -1;
}

}  // namespace

BvhDocument with_limb_swing(const BvhDocument& doc, const SkeletonProfile& profile,
                            const std::vector<int>& joint_map, double arm_degrees,
                            double leg_degrees, int take, int copy, double shortest_period_s) {
  check_swing("with_limb_swing", profile, joint_map, {arm_degrees, leg_degrees}, shortest_period_s);
  SplitMix64 rng = copy_stream(0x6c696d6273776e67ULL, take, copy);
  BvhDocument out = doc;
  for (const auto& [point, degrees] :
       {std::pair{profile.left_shoulder, arm_degrees},
        std::pair{profile.right_shoulder, arm_degrees}, std::pair{profile.left_hip, leg_degrees},
        std::pair{profile.right_hip, leg_degrees}})
    swing_point(out, profile, joint_map, point, degrees, shortest_period_s, rng);
  return out;
}

BvhDocument with_joint_swing(const BvhDocument& doc, const SkeletonProfile& profile,
                             const std::vector<int>& joint_map, double degrees, int take, int copy,
                             double shortest_period_s) {
  check_swing("with_joint_swing", profile, joint_map, {degrees}, shortest_period_s);
  SplitMix64 rng = copy_stream(0x6a6f696e7473776eULL, take, copy);
  BvhDocument out = doc;
  for (int shoulder : {profile.left_shoulder, profile.right_shoulder}) {
    const int clavicle = profile.parents[std::size_t(shoulder)];
    const int elbow = first_child(profile, shoulder);
    for (int point : {clavicle, elbow})
      if (point > 0) swing_point(out, profile, joint_map, point, degrees, shortest_period_s, rng);
  }
  for (int hip : {profile.left_hip, profile.right_hip}) {
    const int knee = first_child(profile, hip);
    const int ankle = knee >= 0 ? first_child(profile, knee) : -1;
    for (int point : {knee, ankle})
      if (point > 0) swing_point(out, profile, joint_map, point, degrees, shortest_period_s, rng);
  }
  return out;
}

BvhDocument with_torso_swing(const BvhDocument& doc, const SkeletonProfile& profile,
                             const std::vector<int>& joint_map, double degrees, int take, int copy,
                             double shortest_period_s) {
  check_swing("with_torso_swing", profile, joint_map, {degrees}, shortest_period_s);
  SplitMix64 rng = copy_stream(0x746f72736f73776eULL, take, copy);
  BvhDocument out = doc;
  const int left_clavicle = profile.parents[std::size_t(profile.left_shoulder)];
  const int right_clavicle = profile.parents[std::size_t(profile.right_shoulder)];
  const int chest = profile.parents[std::size_t(left_clavicle)];
  std::vector<int> torso;
  for (int point = chest; point > 0; point = profile.parents[std::size_t(point)])
    torso.insert(torso.begin(), point);
  for (int j = 0; j < int(profile.parents.size()); ++j)
    if (profile.parents[std::size_t(j)] == chest && j != left_clavicle && j != right_clavicle)
      torso.push_back(j);
  for (int point : torso)
    swing_point(out, profile, joint_map, point, degrees, shortest_period_s, rng);
  return out;
}

BvhDocument varied_take(const BvhDocument& doc, const SkeletonProfile& profile,
                        const std::vector<int>& joint_map, const PrepConfig& config, int take,
                        int copy) {
  auto factors = bone_length_factors(profile, config.proportion_jitter, take, copy);
  if (config.shoulder_jitter > 0) {
    // Each shoulder joint's bone hangs from its clavicle's, which hangs from the chest.
    const auto [inner, outer] = shoulder_factors(config.shoulder_jitter, take, copy);
    for (int shoulder : {profile.left_shoulder, profile.right_shoulder}) {
      factors[std::size_t(shoulder)] *= outer;
      factors[std::size_t(profile.parents[std::size_t(shoulder)])] *= inner;
    }
  }
  BvhDocument varied = with_bone_lengths(doc, profile, joint_map, factors);
  if (config.placement_jitter_deg > 0)
    varied = with_placements(
        varied, profile, joint_map,
        placement_turns(varied, profile, joint_map, config.placement_jitter_deg, take, copy));
  if (config.hips_shift_m > 0)
    varied = with_hips_shift(varied, profile, joint_map,
                             hips_shift_draw(config.hips_shift_m, take, copy));
  if (config.arm_swing_deg > 0 || config.leg_swing_deg > 0)
    varied = with_limb_swing(varied, profile, joint_map, config.arm_swing_deg, config.leg_swing_deg,
                             take, copy, config.swing_shortest_period_s);
  if (config.joint_swing_deg > 0)
    varied = with_joint_swing(varied, profile, joint_map, config.joint_swing_deg, take, copy,
                              config.swing_shortest_period_s);
  if (config.torso_swing_deg > 0)
    varied = with_torso_swing(varied, profile, joint_map, config.torso_swing_deg, take, copy,
                              config.swing_shortest_period_s);
  return varied;
}

}  // namespace strider::motion
