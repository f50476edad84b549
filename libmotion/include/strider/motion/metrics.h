#pragma once
// Motion-quality measures of a BVH take, alone or against a reference take (REFERENCE "How the
// field measures"). Both takes are resampled to a common rate and seen through their skeleton
// profiles, so the two may come from different skeleton families and frame rates.
//
//  - MPJPE: mean distance of the root-local positions (docs/design.md §3) of the profile joints,
//  cm.
//  - Foot skate: mean horizontal speed (cm/s) of the four foot joints from frame t to t+1 over
//    the frames t labelled as contacts (docs/design.md §3 point 6: slower than 1 m/s and below 18
//    cm for an ankle, 10 cm for a toe), and the share of those frames sliding faster than
//    skate_limit. Against a reference, the take's feet are measured on the reference's contact
//    frames, so a foot that slides too fast to label itself planted still counts.
//  - Height-weighted foot skate (RSMT and the style-transfer literature): over every step t to
//    t+1 of a foot joint, the horizontal speed (cm/s) weighted by clamp(2 - 2^(h / kSkateHeight),
//    0, 1), h the joint's mean height over the step above its floor, the floor being that joint's
//    lowest height over the frames measured (world y). Per foot joint (left and right ankle and
//    toe, the toe being the profile's toe point: the foot's lowest mapped point, or a virtual toe)
//    the weighted mean, normalised by the weights (how fast the joint moves while it is on its
//    floor), and the worst of the four: an ankle planted better than mocap cannot hide a toe
//    that slides. The older figure, the products' mean over every step of all four joints
//    (normalised by the steps, so time in the air dilutes it), is kept as
//    foot_skate_weighted_mean_of_joints_cm_s.
//  - Foot speed jump: the largest change, from one step to the next, of a foot joint's speed
//    (world, cm/s): a foot that snaps from planted to moving.
//  - Bone-length error: mean |length - reference length| over the profile's bones and frames
//    (cm, and relative), the reference length being the reference take's mean.
//  - Jerk: mean norm of the third time difference of the profile joints' world positions, m/s^3,
//    at the rate of comparison (the take's own rate when alone, the reference's against one).
//  - Bone direction: per common frame and profile bone (joint and its profile parent), the
//    angle between the take's and the reference's root-local bone vectors; its 99th
//    percentile (degrees).
//  - Pose statistics distance: per profile joint the mean and spread (standard deviation) of
//    its root-local position over the whole take, divided by the take's height (the mean local
//    height of its topmost joint); the Euclidean distance between the two takes' statistics. A
//    measure of style that does not depend on timing or on the path.
//  - Root path: the reference points (hips on the floor) of both takes, each from its own start,
//    mean and largest distance (m); heading: |facing yaw difference|, mean and median (degrees).
#include <array>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "strider/motion/features.h"

namespace strider::motion {

// Metres: the height over its floor at which a foot joint's skate weight falls to 0 (1 on the
// floor, 2 - sqrt(2) = 0.586 at half of it).
inline constexpr double kSkateHeight = 0.025;

struct MetricsOptions {
  // Common rate of comparison; 0: the reference's own (the take's own when alone), so that a
  // take is not judged on frames interpolated between its own (slerped joint rotations move a
  // planted foot between two frames).
  double fps = 0;
  double skate_limit = 0.10;  // m/s
};

// The foot joints measured, in the order of SkeletonProfile::contacts.
inline constexpr std::array<const char*, 4> kFootJointNames = {"left_ankle", "left_toe",
                                                               "right_ankle", "right_toe"};

// One foot joint's measures.
struct FootJointMeasures {
  double skate_weighted_cm_s = 0;  // height-weighted speed, normalised by the weights
  double weight = 0;               // sum of the weights: steps on the floor (0: never on it)
  int contact_frames = 0;          // frames labelled as its contacts
  double sliding_share = 0;        // share of those faster than skate_limit
  double speed_jump_max_cm_s = 0;  // largest step-to-step change of its speed
};

// The measures of one take alone (motion_measures), or of its feet on a reference's contact
// frames (MotionComparison::take).
struct MotionMeasures {
  int frames = 0;               // frames measured
  double foot_skate_cm_s = 0;   // mean horizontal foot speed on contact frames
  double foot_skate_share = 0;  // share of contact frames faster than skate_limit
  int contact_frames = 0;       // foot-joint frames labelled as contacts (4 joints)
  double jerk_m_s3 = 0;         // mean jerk of the profile joints
  // Height-weighted skate: the products' mean over every step of the four joints.
  double foot_skate_weighted_mean_of_joints_cm_s = 0;
  double foot_speed_jump_max_cm_s = 0;          // largest step-to-step change of a foot's speed
  std::array<FootJointMeasures, 4> feet{};      // per foot joint, kFootJointNames' order
  double foot_skate_weighted_worst_cm_s = 0;    // the largest of feet[j].skate_weighted_cm_s
  std::string foot_skate_weighted_worst_joint;  // its kFootJointNames entry
};

// {"frames", "foot_skate_cm_s", "foot_skate_share", "contact_frames", "jerk_m_s3",
// "foot_skate_weighted_mean_of_joints_cm_s", "foot_speed_jump_max_cm_s",
// "foot_skate_weighted_worst_cm_s", "foot_skate_weighted_worst_joint", "feet" (an object, joint
// name -> {"skate_weighted_cm_s", "contact_frames", "sliding_share", "speed_jump_max_cm_s"})},
// in that order (motion-eval TAKE).
nlohmann::ordered_json to_json(const MotionMeasures& m);

// `take` against `reference` over their common frames (compare_motion).
struct MotionComparison {
  int frames = 0;                         // common frames at the rate of comparison
  double fps = 0;                         // the rate of comparison
  double mpjpe_cm = 0;                    // root-local profile joints
  double bone_length_error_cm = 0;        // against the reference's mean bone lengths
  double bone_length_error_relative = 0;  // the same over each reference length
  double root_path_error_m = 0, root_path_error_max_m = 0;     // mean, largest
  double heading_error_deg = 0, heading_error_median_deg = 0;  // mean, median
  double pose_statistics_distance = 0;  // of the height-divided pose statistics
  double bone_direction_p99_deg = 0;    // over common frames and profile bones
  // The same per profile bone that has any frame, keyed by the bone's end point, in profile order.
  std::vector<std::pair<std::string, double>> bone_direction_p99_by_bone_deg;
  MotionMeasures take, reference;  // over the common frames, both on the reference's contacts
};

// {"frames", "fps", "mpjpe_cm", "bone_length_error_cm", "bone_length_error_relative",
// "root_path_error_m", "root_path_error_max_m", "heading_error_deg", "heading_error_median_deg",
// "pose_statistics_distance", "bone_direction_p99_deg", "bone_direction_p99_by_bone_deg" (an
// object, bone -> degrees), "take", "reference"}, in that order (motion-eval TAKE --reference).
nlohmann::ordered_json to_json(const MotionComparison& c);

// Measures of one take alone at its own rate (options.fps 0) or options.fps.
// Throws std::runtime_error if the take does not fit its profile or has fewer than 4 frames.
MotionMeasures motion_measures(const BvhDocument& take, const SkeletonProfile& profile,
                               const MetricsOptions& options = {});

// `take` against `reference` over their common frames (the shorter of the two at options.fps,
// 0: the reference's own rate); the take's feet are measured on the reference's contact frames.
// Throws std::runtime_error if the profiles have different joint counts, or if either take does
// not fit its profile or has fewer than 4 frames.
MotionComparison compare_motion(const BvhDocument& take, const SkeletonProfile& take_profile,
                                const BvhDocument& reference,
                                const SkeletonProfile& reference_profile,
                                const MetricsOptions& options = {});

}  // namespace strider::motion
