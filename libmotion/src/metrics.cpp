#include "strider/motion/metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "strider/motion/edit.h"
#include "strider/motion/kinematics.h"

namespace strider::motion {

namespace {

// A take at the comparison rate, its features and the world positions (m) of its profile joints.
struct Seen {
  Features features;
  int frames = 0, joints = 0;  // frames of `world` (one more than feature rows)
  std::vector<vec3> world;     // frames x joints
  const vec3& at(int t, int j) const { return world[std::size_t(t) * joints + j]; }
};

Seen look(const BvhDocument& take, const SkeletonProfile& profile, const MetricsOptions& options,
          const char* which) {
  const BvhDocument doc = at_frame_rate(take, options.fps);
  if (doc.frame_count < 4)
    throw std::runtime_error(std::string("the ") + which +
                             " take is too short to measure (fewer than 4 frames)");
  const auto map = map_profile(profile, doc, std::string("the ") + which + " take");
  Seen s;
  s.features = compute_features(doc, profile, map);
  s.frames = doc.frame_count;
  s.joints = int(profile.joints.size());
  s.world = profile_positions(doc, profile, map, 1);
  return s;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::size_t(std::clamp(q * double(v.size() - 1), 0.0, double(v.size() - 1)))];
}

double height_weight(double h) { return std::clamp(2 - std::pow(2.0, h / kSkateHeight), 0.0, 1.0); }

double angle_difference(double a, double b) { return std::abs(std::remainder(a - b, 2 * kPi)); }

// Style statistics of a take's poses: per profile joint the mean and the standard deviation of
// its root-local x, y, z over the take, divided by the take's height (the mean local height of
// the topmost joint), so that people of different sizes compare.
std::vector<double> pose_statistics(const Features& f, int joints) {
  const FeatureLayout layout(joints);
  int top = 0;
  for (int j = 0; j < joints; ++j)
    if (f.row(0)[layout.position(j) + 1] > f.row(0)[layout.position(top) + 1]) top = j;
  double height = 0;
  for (int t = 0; t < f.frames; ++t) height += f.row(t)[layout.position(top) + 1] / f.frames;
  std::vector<double> s;
  for (int c = layout.position(0); c < layout.root; ++c) {
    double mean = 0, square = 0;
    for (int t = 0; t < f.frames; ++t) {
      mean += f.row(t)[c] / f.frames;
      square += f.row(t)[c] * f.row(t)[c] / f.frames;
    }
    s.push_back(mean / height);
    s.push_back(std::sqrt(std::max(0.0, square - mean * mean)) / height);
  }
  return s;
}

// Foot skate of `s` over the contact frames labelled in `labels` (the measured take's own
// features, or the reference's), and jerk.
// Over the first `frames` frames only.
MotionMeasures measures(const Seen& s, const Features& labels, const SkeletonProfile& profile,
                        const MetricsOptions& options, int frames) {
  double skate = 0, jerk = 0;
  int contacts = 0, sliding = 0, jerks = 0;
  std::array<FootJointMeasures, 4> feet{};
  std::array<int, 4> joint_sliding{};
  frames = std::min(frames, s.frames);
  const int contact_channel = labels.channels - 4, rows = std::min(labels.frames, frames - 1);
  for (int c = 0; c < 4; ++c) {
    const int joint = profile.contacts[std::size_t(c)];
    for (int t = 0; t < rows; ++t) {
      if (labels.row(t)[contact_channel + c] < 0.5) continue;
      vec3 d = s.at(t + 1, joint) - s.at(t, joint);
      d.y = 0;
      const double speed = length(d) * options.fps;
      skate += speed;
      ++contacts;
      ++feet[std::size_t(c)].contact_frames;
      if (speed > options.skate_limit) ++sliding, ++joint_sliding[std::size_t(c)];
    }
  }
  // Height-weighted skate and speed jumps over every frame of the four foot joints, each
  // joint's floor being its own lowest height over the frames measured.
  double weighted = 0, jump = 0;
  int steps = 0;
  for (int c = 0; c < 4; ++c) {
    const int joint = profile.contacts[std::size_t(c)];
    FootJointMeasures& foot = feet[std::size_t(c)];
    double floor = HUGE_VAL;
    for (int t = 0; t < frames; ++t) floor = std::min(floor, s.at(t, joint).y);
    double before = -1, joint_weighted = 0, joint_jump = 0;
    for (int t = 0; t + 1 < frames; ++t) {
      const vec3 d = s.at(t + 1, joint) - s.at(t, joint);
      const double h = 0.5 * (s.at(t, joint).y + s.at(t + 1, joint).y) - floor;
      const double w = height_weight(h), product = w * std::hypot(d.x, d.z) * options.fps;
      weighted += product;
      joint_weighted += product;
      foot.weight += w;
      ++steps;
      const double speed = length(d) * options.fps;
      if (before >= 0) {
        jump = std::max(jump, std::abs(speed - before));
        joint_jump = std::max(joint_jump, std::abs(speed - before));
      }
      before = speed;
    }
    foot.skate_weighted_cm_s = foot.weight > 0 ? 100 * joint_weighted / foot.weight : 0.0;
    foot.speed_jump_max_cm_s = 100 * joint_jump;
    foot.sliding_share =
        foot.contact_frames ? double(joint_sliding[std::size_t(c)]) / foot.contact_frames : 0.0;
  }
  const double f3 = options.fps * options.fps * options.fps;
  for (int t = 0; t + 3 < frames; ++t)
    for (int j = 0; j < s.joints; ++j) {
      const vec3 d = s.at(t + 3, j) - s.at(t + 2, j) * 3 + s.at(t + 1, j) * 3 - s.at(t, j);
      jerk += length(d) * f3;
      ++jerks;
    }
  MotionMeasures r;
  r.frames = frames;
  r.foot_skate_cm_s = contacts ? 100 * skate / contacts : 0.0;
  r.foot_skate_share = contacts ? double(sliding) / contacts : 0.0;
  r.contact_frames = contacts;
  r.jerk_m_s3 = jerks ? jerk / jerks : 0.0;
  r.foot_skate_weighted_mean_of_joints_cm_s = steps ? 100 * weighted / steps : 0.0;
  r.foot_speed_jump_max_cm_s = 100 * jump;
  r.feet = feet;
  for (std::size_t c = 0; c < feet.size(); ++c)
    if (r.foot_skate_weighted_worst_joint.empty() ||
        feet[c].skate_weighted_cm_s > r.foot_skate_weighted_worst_cm_s) {
      r.foot_skate_weighted_worst_cm_s = feet[c].skate_weighted_cm_s;
      r.foot_skate_weighted_worst_joint = kFootJointNames[c];
    }
  return r;
}

}  // namespace

// The options with the rate of comparison filled in.
static MetricsOptions at_rate(MetricsOptions options, const BvhDocument& reference) {
  if (!(options.fps > 0)) options.fps = 1 / source_frame_time(reference);
  return options;
}

nlohmann::ordered_json to_json(const MotionMeasures& m) {
  nlohmann::ordered_json feet = nlohmann::ordered_json::object();
  for (std::size_t c = 0; c < m.feet.size(); ++c)
    feet[kFootJointNames[c]] = {{"skate_weighted_cm_s", m.feet[c].skate_weighted_cm_s},
                                {"contact_frames", m.feet[c].contact_frames},
                                {"sliding_share", m.feet[c].sliding_share},
                                {"speed_jump_max_cm_s", m.feet[c].speed_jump_max_cm_s}};
  return {{"frames", m.frames},
          {"foot_skate_cm_s", m.foot_skate_cm_s},
          {"foot_skate_share", m.foot_skate_share},
          {"contact_frames", m.contact_frames},
          {"jerk_m_s3", m.jerk_m_s3},
          {"foot_skate_weighted_mean_of_joints_cm_s", m.foot_skate_weighted_mean_of_joints_cm_s},
          {"foot_speed_jump_max_cm_s", m.foot_speed_jump_max_cm_s},
          {"foot_skate_weighted_worst_cm_s", m.foot_skate_weighted_worst_cm_s},
          {"foot_skate_weighted_worst_joint", m.foot_skate_weighted_worst_joint},
          {"feet", feet}};
}

nlohmann::ordered_json to_json(const MotionComparison& c) {
  nlohmann::ordered_json by_bone = nlohmann::ordered_json::object();
  for (const auto& [bone, p99] : c.bone_direction_p99_by_bone_deg) by_bone[bone] = p99;
  return {{"frames", c.frames},
          {"fps", c.fps},
          {"mpjpe_cm", c.mpjpe_cm},
          {"bone_length_error_cm", c.bone_length_error_cm},
          {"bone_length_error_relative", c.bone_length_error_relative},
          {"root_path_error_m", c.root_path_error_m},
          {"root_path_error_max_m", c.root_path_error_max_m},
          {"heading_error_deg", c.heading_error_deg},
          {"heading_error_median_deg", c.heading_error_median_deg},
          {"pose_statistics_distance", c.pose_statistics_distance},
          {"bone_direction_p99_deg", c.bone_direction_p99_deg},
          {"bone_direction_p99_by_bone_deg", by_bone},
          {"take", to_json(c.take)},
          {"reference", to_json(c.reference)}};
}

MotionMeasures motion_measures(const BvhDocument& take, const SkeletonProfile& profile,
                               const MetricsOptions& given) {
  const MetricsOptions options = at_rate(given, take);
  const Seen s = look(take, profile, options, "measured");
  return measures(s, s.features, profile, options, s.frames);
}

MotionComparison compare_motion(const BvhDocument& take, const SkeletonProfile& take_profile,
                                const BvhDocument& reference,
                                const SkeletonProfile& reference_profile,
                                const MetricsOptions& given) {
  const MetricsOptions options = at_rate(given, reference);
  if (take_profile.joints.size() != reference_profile.joints.size())
    throw std::runtime_error("the take's profile '" + take_profile.name +
                             "' and the reference's '" + reference_profile.name +
                             "' have different joint counts");
  const Seen a = look(take, take_profile, options, "measured"),
             b = look(reference, reference_profile, options, "reference");
  const int J = a.joints, rows = std::min(a.features.frames, b.features.frames), frames = rows + 1;

  const FeatureLayout layout(J);
  double mpjpe = 0;
  for (int t = 0; t < rows; ++t)
    for (int j = 0; j < J; ++j) {
      const double* p = a.features.row(t) + layout.position(j);
      const double* q = b.features.row(t) + layout.position(j);
      mpjpe += std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                         (p[2] - q[2]) * (p[2] - q[2]));
    }
  mpjpe /= double(rows) * J;

  double bone = 0, bone_relative = 0;
  int bones = 0;
  for (int j = 0; j < J; ++j) {
    const int parent = take_profile.parents[std::size_t(j)];
    if (parent < 0) continue;
    double ref_length = 0;
    for (int t = 0; t < b.frames; ++t) ref_length += length(b.at(t, j) - b.at(t, parent));
    ref_length /= b.frames;
    for (int t = 0; t < frames; ++t) {
      const double e = std::abs(length(a.at(t, j) - a.at(t, parent)) - ref_length);
      bone += e;
      bone_relative += ref_length > 0 ? e / ref_length : 0;
      ++bones;
    }
  }

  // Bone directions, root-local, of every profile bone on every common row; also by bone, to
  // show where the tail lies.
  std::vector<double> directions;
  std::vector<std::vector<double>> by_bone(static_cast<std::size_t>(J));
  for (int t = 0; t < rows; ++t)
    for (int j = 0; j < J; ++j) {
      const int parent = take_profile.parents[std::size_t(j)];
      if (parent < 0) continue;
      auto vector_of = [&](const Features& f) {
        const double* p = f.row(t) + layout.position(j);
        const double* q = f.row(t) + layout.position(parent);
        return vec3{p[0] - q[0], p[1] - q[1], p[2] - q[2]};
      };
      const vec3 u = vector_of(a.features), v = vector_of(b.features);
      const double lu = length(u), lv = length(v);
      if (lu <= 0 || lv <= 0) continue;
      const double cosine = std::clamp((u.x * v.x + u.y * v.y + u.z * v.z) / (lu * lv), -1.0, 1.0);
      directions.push_back(std::acos(cosine) * 180 / kPi);
      by_bone[std::size_t(j)].push_back(directions.back());
    }

  double path = 0, path_max = 0;
  std::vector<double> heading;
  const vec3 a0 = a.features.reference[0], b0 = b.features.reference[0];
  for (int t = 0; t < frames; ++t) {
    const double d = length((a.features.reference[std::size_t(t)] - a0) -
                            (b.features.reference[std::size_t(t)] - b0));
    path += d;
    path_max = std::max(path_max, d);
    heading.push_back(
        angle_difference(a.features.yaw[std::size_t(t)], b.features.yaw[std::size_t(t)]) * 180 /
        kPi);
  }
  double heading_mean = 0;
  for (double h : heading) heading_mean += h;

  MotionComparison r;
  r.frames = frames;
  r.fps = options.fps;
  r.mpjpe_cm = 100 * mpjpe;
  r.bone_length_error_cm = bones ? 100 * bone / bones : 0.0;
  r.bone_length_error_relative = bones ? bone_relative / bones : 0.0;
  r.root_path_error_m = path / frames;
  r.root_path_error_max_m = path_max;
  r.heading_error_deg = heading_mean / double(heading.size());
  r.heading_error_median_deg = percentile(heading, 0.5);
  const auto sa = pose_statistics(a.features, J), sb = pose_statistics(b.features, J);
  double stats = 0;
  for (std::size_t i = 0; i < sa.size(); ++i) stats += (sa[i] - sb[i]) * (sa[i] - sb[i]);
  r.pose_statistics_distance = std::sqrt(stats);
  r.bone_direction_p99_deg = directions.empty() ? 0.0 : percentile(directions, 0.99);
  for (int j = 0; j < J; ++j)
    if (!by_bone[std::size_t(j)].empty())
      r.bone_direction_p99_by_bone_deg.emplace_back(take_profile.joints[std::size_t(j)],
                                                    percentile(by_bone[std::size_t(j)], 0.99));
  // The take's feet are judged on the reference's contact frames: a foot that slides fast
  // would not label itself as planted.
  r.take = measures(a, b.features, take_profile, options, frames);
  r.reference = measures(b, b.features, reference_profile, options, frames);
  return r;
}

}  // namespace strider::motion
