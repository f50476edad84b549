#include "strider/motion/features.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <utility>

#include <nlohmann/json.hpp>

#include "strider/common/fileio.h"
#include "strider/motion/edit.h"
#include "strider/motion/kinematics.h"

namespace strider::motion {

namespace {

int index_of(const std::vector<std::string>& names, const std::string& name) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return int(i);
  return -1;
}


// The rotation by `yaw` about +Y applied to v.

double wrap_angle(double a) { return std::remainder(a, 2 * kPi); }

}  // namespace

SkeletonProfile profile_from_json(const nlohmann::json& j, const std::string& source) {
  auto fail = [&](const std::string& what) { return std::runtime_error(source + ": " + what); };
  SkeletonProfile p;
  try {
    p.name = j.at("name").get<std::string>();
    p.metres_per_unit = j.at("metres_per_unit").get<double>();
    if (j.contains("up")) {
      try {
        p.up = signed_axis_from_string(j.at("up").get<std::string>());
      } catch (const std::invalid_argument& e) {
        throw fail(std::string("up: ") + e.what());
      }
    }
    bool anchored = false;
    for (const auto& entry : j.at("joints")) anchored = anchored || entry.size() > 2;
    for (const auto& entry : j.at("joints")) {
      const auto name = entry.at(0).get<std::string>();
      if (entry.size() != 2 && entry.size() != 4)
        throw fail("joint '" + name +
                   "': an entry is [name, parent] or [name, parent, anchor, "
                   "[x, y, z]]");
      if (anchored) {
        const bool own = entry.size() == 2;
        p.anchors.push_back(own ? name : entry.at(2).get<std::string>());
        const auto o = own ? std::vector<double>{0, 0, 0} : entry.at(3).get<std::vector<double>>();
        if (o.size() != 3 || !std::isfinite(o[0]) || !std::isfinite(o[1]) || !std::isfinite(o[2]))
          throw fail("joint '" + name + "': the offset must be three finite numbers");
        p.offsets.push_back({o[0], o[1], o[2]});
      }
      if (index_of(p.joints, name) >= 0) throw fail("joint '" + name + "' listed twice");
      int parent = -1;
      if (!entry.at(1).is_null()) {
        parent = index_of(p.joints, entry.at(1).get<std::string>());
        if (parent < 0)
          throw fail("parent '" + entry.at(1).get<std::string>() + "' of '" + name +
                     "' must be listed before it");
      } else if (!p.joints.empty()) {
        throw fail("only the first joint may have no parent ('" + name + "')");
      }
      p.joints.push_back(name);
      p.parents.push_back(parent);
    }
    auto joint = [&](const std::string& name) {
      const int i = index_of(p.joints, name);
      if (i < 0) throw fail("'" + name + "' is not one of the profile's joints");
      return i;
    };
    const auto contacts = j.at("contacts").get<std::vector<std::string>>();
    if (contacts.size() != 4)
      throw fail("'contacts' must name left ankle, left toe, right ankle, right toe");
    for (int i = 0; i < 4; ++i) p.contacts[std::size_t(i)] = joint(contacts[std::size_t(i)]);
    const auto& facing = j.at("facing");
    p.left_hip = joint(facing.at("left_hip").get<std::string>());
    p.right_hip = joint(facing.at("right_hip").get<std::string>());
    p.left_shoulder = joint(facing.at("left_shoulder").get<std::string>());
    p.right_shoulder = joint(facing.at("right_shoulder").get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw fail(std::string("bad skeleton profile: ") + e.what());
  }
  if (p.joints.empty()) throw fail("the profile lists no joints");
  if (!(p.metres_per_unit > 0)) throw fail("metres_per_unit must be positive");
  return p;
}

SkeletonProfile load_profile(const std::string& path) {
  return profile_from_json(read_json_object(path, "the skeleton profile"), path);
}

nlohmann::ordered_json profile_to_json(const SkeletonProfile& p) {
  nlohmann::ordered_json joints = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < p.joints.size(); ++i) {
    nlohmann::ordered_json entry = {
        p.joints[i], p.parents[i] < 0
                         ? nlohmann::ordered_json()
                         : nlohmann::ordered_json(p.joints[std::size_t(p.parents[i])])};
    if (p.is_virtual(int(i)))
      entry.insert(
          entry.end(),
          {nlohmann::ordered_json(p.anchors[i]),
           nlohmann::ordered_json::array({p.offsets[i].x, p.offsets[i].y, p.offsets[i].z})});
    joints.push_back(entry);
  }
  nlohmann::ordered_json contacts = nlohmann::ordered_json::array();
  for (int c : p.contacts) contacts.push_back(p.joints[std::size_t(c)]);
  nlohmann::ordered_json out = {{"name", p.name}, {"metres_per_unit", p.metres_per_unit}};
  if (!(p.up == SignedAxis{1, 1})) out["up"] = to_string(p.up);
  out.update(
      nlohmann::ordered_json{{"joints", joints},
                             {"contacts", contacts},
                             {"facing",
                              {{"left_hip", p.joints[std::size_t(p.left_hip)]},
                               {"right_hip", p.joints[std::size_t(p.right_hip)]},
                               {"left_shoulder", p.joints[std::size_t(p.left_shoulder)]},
                               {"right_shoulder", p.joints[std::size_t(p.right_shoulder)]}}}});
  return out;
}

std::vector<int> map_profile(const SkeletonProfile& profile, const BvhDocument& doc,
                             const std::string& source) {
  std::vector<int> map;
  std::string missing;
  for (int j = 0; j < int(profile.joints.size()); ++j) {
    const std::string& name = profile.anchor(j);
    const int i = doc.find_joint(name);
    if (i < 0 || doc.joints[std::size_t(i)].end_site)
      missing += (missing.empty() ? "" : ", ") + name;
    map.push_back(i);
  }
  if (!missing.empty())
    throw std::runtime_error(source + ": does not fit skeleton profile '" + profile.name +
                             "': no joint " + missing);
  return map;
}

std::vector<vec3> profile_positions(const BvhDocument& doc, const SkeletonProfile& profile,
                                    const std::vector<int>& joint_map, double scale) {
  const int J = int(profile.joints.size()), T = doc.frame_count;
  const auto world = forward_kinematics(doc);
  const quat up = up_axis_rotation(profile.up, {1, 1});
  const double metres = profile.metres_per_unit * scale;
  std::vector<vec3> p(std::size_t(T) * J);
  for (int t = 0; t < T; ++t)
    for (int j = 0; j < J; ++j) {
      const int n = joint_map[std::size_t(j)];
      vec3 x = world.positions_at(t)[n];
      if (profile.is_virtual(j))
        x = x + rotate(world.rotations_at(t)[n], profile.offsets[std::size_t(j)]);
      p[std::size_t(t) * J + j] = rotate(up, x) * metres;
    }
  return p;
}

vec3 to_file_coordinates(const SkeletonProfile& profile, vec3 feature_point) {
  return rotate(conjugate(up_axis_rotation(profile.up, {1, 1})), feature_point) *
         (1 / (profile.metres_per_unit * profile.body_scale));
}

double leg_length_m(const BvhDocument& doc, const SkeletonProfile& profile,
                    const std::vector<int>& joint_map) {
  if (doc.frame_count == 0) throw std::runtime_error("leg length: the take has no frames");
  const auto p = profile_positions(trim(doc, 0, 1), profile, joint_map, 1);
  double sum = 0;
  for (int side : {0, 2}) {
    const int ankle = profile.contacts[std::size_t(side)];
    const int knee = profile.parents[std::size_t(ankle)];
    const int hip = knee >= 0 ? profile.parents[std::size_t(knee)] : -1;
    if (hip < 0) throw std::runtime_error("leg length: the profile's ankles have no hip above");
    sum += length(p[std::size_t(hip)] - p[std::size_t(knee)]) +
           length(p[std::size_t(knee)] - p[std::size_t(ankle)]);
  }
  if (!(sum > 0) || !std::isfinite(sum))
    throw std::runtime_error("leg length: the legs have no length in the first frame");
  return sum / 2;
}

// Gaussian smoothing along time, edges clamped to the first and last value. The kernel reaches
// 4 sigma (sigma at most kMaxSigmaFrames); where that is past both ends of the take, the taps
// beyond an end all read the end's value and are summed into one weight, so the work is bounded
// by the take's length squared.
std::vector<double> smooth_in_time(const std::vector<double>& x, double sigma) {
  if (sigma <= 0 || x.size() < 2) return x;
  const int radius = int(std::ceil(4 * sigma));
  std::vector<double> kernel(std::size_t(2 * radius + 1));
  double sum = 0;
  for (int i = -radius; i <= radius; ++i)
    sum += kernel[std::size_t(i + radius)] = std::exp(-0.5 * i * i / (sigma * sigma));
  for (auto& k : kernel) k /= sum;
  const int n = int(x.size());
  std::vector<double> y(x.size());
  if (radius >= n) {
    // tail[m] = sum of the kernel's taps m..radius (the kernel is symmetric).
    std::vector<double> tail(std::size_t(radius + 2), 0.0);
    for (int m = radius; m >= 0; --m)
      tail[std::size_t(m)] = tail[std::size_t(m + 1)] + kernel[std::size_t(m + radius)];
    for (int t = 0; t < n; ++t) {
      // Taps t+1.. before the start read x[0]; taps n-t.. after the end read x[n-1].
      double acc = tail[std::size_t(t + 1)] * x.front() + tail[std::size_t(n - t)] * x.back();
      for (int j = 0; j < n; ++j) acc += kernel[std::size_t(j - t + radius)] * x[std::size_t(j)];
      y[std::size_t(t)] = acc;
    }
    return y;
  }
  for (int t = 0; t < n; ++t) {
    double acc = 0;
    for (int i = -radius; i <= radius; ++i)
      acc += kernel[std::size_t(i + radius)] * x[std::size_t(std::clamp(t + i, 0, n - 1))];
    y[std::size_t(t)] = acc;
  }
  return y;
}

Features compute_features(const BvhDocument& doc, const SkeletonProfile& profile,
                          const std::vector<int>& joint_map, const FeatureOptions& options) {
  const int J = int(profile.joints.size()), T = doc.frame_count;
  if (T < 2) throw std::invalid_argument("features need at least two frames");
  check_feature_options(options);
  const double fps = 1.0 / doc.frame_time;
  std::vector<vec3> p = profile_positions(doc, profile, joint_map, profile.body_scale);
  if (options.position_sigma > 0) {
    std::vector<double> track(static_cast<std::size_t>(T));
    for (int j = 0; j < J; ++j)
      for (int axis = 0; axis < 3; ++axis) {
        for (int t = 0; t < T; ++t) track[std::size_t(t)] = at(p[std::size_t(t) * J + j], axis);
        track = smooth_in_time(track, options.position_sigma);
        for (int t = 0; t < T; ++t) at(p[std::size_t(t) * J + j], axis) = track[std::size_t(t)];
      }
  }
  auto at = [&](int t, int j) { return p[std::size_t(t) * J + j]; };

  // Reference point: the hips on the floor (y = 0 of the file), smoothed.
  const auto frames = static_cast<std::size_t>(T);
  std::vector<double> rx(frames), rz(frames), fx(frames), fz(frames);
  for (int t = 0; t < T; ++t) {
    rx[std::size_t(t)] = at(t, 0).x;
    rz[std::size_t(t)] = at(t, 0).z;
    vec3 across = (at(t, profile.left_shoulder) - at(t, profile.right_shoulder)) +
                  (at(t, profile.left_hip) - at(t, profile.right_hip));
    across.y = 0;
    const double n = length(across);
    across = n > 0 ? across * (1 / n) : vec3{1, 0, 0};
    const vec3 forward = cross(across, {0, 1, 0});
    fx[std::size_t(t)] = forward.x;
    fz[std::size_t(t)] = forward.z;
  }
  rx = smooth_in_time(rx, options.reference_sigma);
  rz = smooth_in_time(rz, options.reference_sigma);
  fx = smooth_in_time(fx, options.facing_sigma);
  fz = smooth_in_time(fz, options.facing_sigma);

  Features f;
  f.frames = T - 1;
  f.channels = profile.channels();
  f.values.assign(std::size_t(f.frames) * f.channels, 0.0);
  f.yaw.resize(std::size_t(T));
  f.reference.resize(std::size_t(T));
  for (int t = 0; t < T; ++t) {
    f.yaw[std::size_t(t)] =
        -std::atan2(fx[std::size_t(t)], fz[std::size_t(t)]);  // turns forward onto +Z
    f.reference[std::size_t(t)] = {rx[std::size_t(t)], 0, rz[std::size_t(t)]};
  }
  const FeatureLayout layout = profile.layout();
  auto put = [](double* dst, vec3 v) { dst[0] = v.x, dst[1] = v.y, dst[2] = v.z; };
  for (int t = 0; t < f.frames; ++t) {
    double* row = f.row(t);
    const double yaw = f.yaw[std::size_t(t)];
    const vec3 r = f.reference[std::size_t(t)];
    put(row + layout.point(0), turn(yaw, r - r));
    for (int j = 0; j < J; ++j) put(row + layout.position(j), turn(yaw, at(t, j) - r));
    const double next_yaw = f.yaw[std::size_t(t) + 1];
    const vec3 v = turn(next_yaw, f.reference[std::size_t(t) + 1] - r);
    row[layout.root_vx()] = v.x;
    row[layout.root_vz()] = v.z;
    row[layout.turning()] = wrap_angle(next_yaw - yaw);
    for (int c = 0; c < 4; ++c) {
      const int j = profile.contacts[std::size_t(c)];
      const double speed = length(at(t + 1, j) - at(t, j)) * fps;
      row[layout.contact(c)] = is_planted(c, speed, at(t, j).y, options) ? 1.0 : 0.0;
    }
  }
  return f;
}

std::vector<vec3> world_positions(const Features& f, int joints, double start_yaw,
                                  vec3 start_reference) {
  std::vector<vec3> out(std::size_t(f.frames) * (joints + 1));
  const FeatureLayout layout(joints);
  double yaw = start_yaw;
  vec3 r = start_reference;
  for (int t = 0; t < f.frames; ++t) {
    const double* row = f.row(t);
    for (int p = 0; p <= joints; ++p) {
      const double* q = row + layout.point(p);
      out[std::size_t(t) * (joints + 1) + p] = turn(-yaw, {q[0], q[1], q[2]}) + r;
    }
    yaw += row[layout.turning()];
    r = r + turn(-yaw, {row[layout.root_vx()], 0, row[layout.root_vz()]});
  }
  return out;
}

std::vector<std::pair<int, int>> profile_mirror_pairs(const SkeletonProfile& profile) {
  std::vector<std::pair<int, int>> pairs;
  if (profile.joints.size() == kSharedPoints) {
    // The shared order: left arm 5-8 and right arm 9-12, left leg 13-16 and right leg 17-20.
    for (int k = 0; k < 4; ++k) pairs.emplace_back(5 + k, 9 + k);
    for (int k = 0; k < 4; ++k) pairs.emplace_back(13 + k, 17 + k);
    return pairs;
  }
  for (std::size_t i = 0; i < profile.joints.size(); ++i)
    for (const auto& candidate : counterpart_names(profile.joints[i])) {
      const int k = index_of(profile.joints, candidate);
      if (k > int(i)) {
        pairs.emplace_back(int(i), k);
        break;
      }
    }
  return pairs;
}

void mirror_features(Features& f, const std::vector<std::pair<int, int>>& pairs) {
  const FeatureLayout layout = FeatureLayout::of_channels(f.channels);
  for (int t = 0; t < f.frames; ++t) {
    double* row = f.row(t);
    for (const auto& [a, b] : pairs)
      for (int k = 0; k < 3; ++k)
        std::swap(row[layout.position(a) + k], row[layout.position(b) + k]);
    for (int p = 0; p <= layout.joints; ++p) row[layout.point(p)] = -row[layout.point(p)];
    row[layout.root_vx()] = -row[layout.root_vx()];
    row[layout.turning()] = -row[layout.turning()];
    std::swap(row[layout.contact(0)], row[layout.contact(2)]);
    std::swap(row[layout.contact(1)], row[layout.contact(3)]);
  }
}

}  // namespace strider::motion

namespace strider::motion {

void check_feature_options(const FeatureOptions& options) {
  const std::pair<const char*, double> sigmas[] = {
      {"the reference smoothing sigma", options.reference_sigma},
      {"the facing smoothing sigma", options.facing_sigma},
      {"the position smoothing sigma", options.position_sigma}};
  for (const auto& [what, sigma] : sigmas)
    if (!std::isfinite(sigma) || sigma < 0 || sigma > kMaxSigmaFrames) {
      char text[160];
      std::snprintf(text, sizeof text, "%s %g frames is outside [0, %g] frames", what, sigma,
                    kMaxSigmaFrames);
      throw std::invalid_argument(text);
    }
  for (double v : {options.contact_speed, options.contact_height_ankle, options.contact_height_toe})
    if (!std::isfinite(v)) throw std::invalid_argument("contact thresholds must be finite");
}

}  // namespace strider::motion
