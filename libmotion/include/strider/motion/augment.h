#pragma once
// The varied copies of a take that preparation adds (PrepConfig's augmentation settings): bone
// lengths, shoulder width, the places of the points that rigs put differently, the hips joint
// along the pelvis, playback speed, and slow seeded swings of the limbs, their joints and the
// torso. Every draw comes from a SplitMix64 stream of its own seeded from (take, copy), so a
// take's copy is the same on every machine and whatever the thread count.
#include <array>
#include <vector>

#include "strider/motion/bvh.h"
#include "strider/motion/prep.h"
#include "strider/motion/profile.h"

namespace strider::motion {

// Seeded bone-length factors for the bone-length augmentation: one per profile point, for the
// bone from its parent to it (factors[0], the hips', is 1), log-uniform in
// [1 / (1 + spread), 1 + spread], the same for a left bone and its right counterpart. Drawn from
// a SplitMix64 stream seeded from (take, copy), so a take's copy is the same on every machine.
// Throws std::invalid_argument for a spread outside [0, 1].
std::vector<double> bone_length_factors(const SkeletonProfile& profile, double spread, int take,
                                        int copy);

// Seeded factors for the shoulder augmentation (PrepConfig::shoulder_jitter): {chest to
// clavicle, clavicle to shoulder}, each log-uniform in [1 / (1 + spread), 1 + spread], one pair
// for both sides, from a SplitMix64 stream of its own seeded from (take, copy). Throws
// std::invalid_argument for a spread outside [0, 3].
std::array<double, 2> shoulder_factors(double spread, int take, int copy);

// The take with the profile's bones scaled: factors[j] scales every node on the chain from
// point j's parent (exclusive) down to point j (their OFFSETs and position channels,
// scale_joint_lengths), and the nodes from the root down to the hips point scale by the change
// of leg length (leg_length_m), so that the hips stay at the height the new legs give and the
// feet stay on the floor. Nodes off the profile's chains (fingers, End Sites below the points)
// keep their lengths. `joint_map` is map_profile's. Throws std::invalid_argument for a factor
// count other than the profile's points or a factor that is not finite and positive.
BvhDocument with_bone_lengths(const BvhDocument& doc, const SkeletonProfile& profile,
                              const std::vector<int>& joint_map,
                              const std::vector<double>& factors);

// Seeded turns for the placement augmentation: one per profile point (identity for most), a
// rotation by an angle uniform in [-degrees, degrees] about a random axis for the points whose
// place differs most between rigs (spine, chest, neck, head, clavicles, shoulders, hip sockets,
// toes), mirrored for the second of a left/right pair across the plane between the two (in the
// rest pose, every rotation zero). Identity for a virtual point or a profile not of the shared
// 21 points. Seeded from (take, copy) like bone_length_factors. Throws std::invalid_argument for
// degrees outside [0, 30] or a joint map of another size.
std::vector<quat> placement_turns(const BvhDocument& doc, const SkeletonProfile& profile,
                                  const std::vector<int>& joint_map, double degrees, int take,
                                  int copy);

// The take with each point's mapped joint moved on its parent: its OFFSET and, if it has all
// three, its translation channels turned by turns[j] (in the parent's frame; the joint's own
// rotations, and so the bones below it, stay as they are). A joint with one or two translation
// channels is left as it is. Throws std::invalid_argument for counts other than the profile's.
BvhDocument with_placements(const BvhDocument& doc, const SkeletonProfile& profile,
                            const std::vector<int>& joint_map, const std::vector<quat>& turns);

// The seeded hips shift of a take's varied copy: uniform in [-metres, metres], from (take, copy).
// Throws std::invalid_argument for metres outside [0, 0.3].
double hips_shift_draw(double metres, int take, int copy);

// The seeded playback speed of a take's varied copy: log-uniform in [1 / (1 + spread),
// 1 + spread] (> 1: faster), from a SplitMix64 stream of its own seeded from (take, copy).
// Throws std::invalid_argument for a spread outside [0, 1].
double speed_factor_draw(double spread, int take, int copy);

// The take that copy `copy` of take number `take` is made from, at config.fps: `raw` (the file
// as read) resampled, for a varied copy (copy >= 1) with config.speed_jitter on after its frame
// time is divided by speed_factor_draw, so that it plays faster or slower over fewer or more
// frames. Throws as resample() does.
BvhDocument copy_source(const BvhDocument& raw, const PrepConfig& config, int take, int copy);

// The take with its hips joint moved `metres` (canonical body: file units times
// metres_per_unit and body_scale) along the pelvis, from the hips joint towards the spine point
// in the rest pose, and every child's OFFSET and translation channels moved back by as much: no
// other joint moves in the world, only the hips point's place on the body. Unchanged if the hips
// joint or one of its children has one or two translation channels, or the hips joint none.
// Throws std::invalid_argument for a joint map of another size or a shift that is not finite.
BvhDocument with_hips_shift(const BvhDocument& doc, const SkeletonProfile& profile,
                            const std::vector<int>& joint_map, double metres);

// The shortest period a swing may take (s): a quarter second is a fast punch's out and back;
// and the longest, every swing's upper bound.
inline constexpr double kShortestSwingPeriodS = 0.25, kLongestSwingPeriodS = 4;

// The take with the joints of the upper arm points (profile.left_shoulder, right_shoulder) swung
// by up to arm_degrees and those of the upper leg points (left_hip, right_hip) by up to
// leg_degrees: to each of their rotation channels, in every frame at time t, is added
// c + a sin(2 pi t / T + phi) degrees, with c uniform in [-degrees / 2, degrees / 2], a in
// [0, degrees / 2], T in [shortest_period_s, kLongestSwingPeriodS) s and phi in [0, 2 pi), drawn
// per joint and channel from a SplitMix64 stream seeded from (take, copy) (the same draws
// whatever the angles, scaled by them). The turn stays within the angle and changes smoothly (at
// most pi x degrees / shortest_period_s per second), so a swing is a pose the take never had,
// never a jerk. A virtual point or a joint without three rotation channels is left as it is.
// Throws std::invalid_argument for an angle outside [0, 90], a shortest period outside
// [kShortestSwingPeriodS, kLongestSwingPeriodS] s or a joint map of another size.
BvhDocument with_limb_swing(const BvhDocument& doc, const SkeletonProfile& profile,
                            const std::vector<int>& joint_map, double arm_degrees,
                            double leg_degrees, int take, int copy, double shortest_period_s = 1);

// The same swing, by up to `degrees`, on the joints of the clavicle and elbow points (the parent
// and first child of profile.left_shoulder and right_shoulder) and of the knee and ankle points
// (the child and grandchild of left_hip and right_hip), from a stream of its own. Throws as
// with_limb_swing.
BvhDocument with_joint_swing(const BvhDocument& doc, const SkeletonProfile& profile,
                             const std::vector<int>& joint_map, double degrees, int take, int copy,
                             double shortest_period_s = 1);

// The same swing, by up to `degrees`, on the joints of the torso points: every point between
// the hips and the clavicles' parent (the spine and the chest, the chest included) and the
// chest's children other than the clavicles (the neck), from a stream of its own. Throws as
// with_limb_swing.
BvhDocument with_torso_swing(const BvhDocument& doc, const SkeletonProfile& profile,
                             const std::vector<int>& joint_map, double degrees, int take, int copy,
                             double shortest_period_s = 1);

// Copy `copy` (>= 1) of take number `take` as the augmentation makes it, from its copy_source:
// with_bone_lengths (config.proportion_jitter, the shoulders' bones also by shoulder_factors where
// config.shoulder_jitter is on), then with_placements (config.placement_jitter_deg) and
// with_hips_shift (config.hips_shift_m), with_limb_swing (config.arm_swing_deg,
// config.leg_swing_deg), with_joint_swing (config.joint_swing_deg) and with_torso_swing
// (config.torso_swing_deg) where those are on; the same draws on every machine.
BvhDocument varied_take(const BvhDocument& doc, const SkeletonProfile& profile,
                        const std::vector<int>& joint_map, const PrepConfig& config, int take,
                        int copy);

}  // namespace strider::motion
