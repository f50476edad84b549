#include "strider/motion/info.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "strider/motion/kinematics.h"

namespace strider::motion {

namespace {
const LengthUnit kUnits[] = {{"m", 1.0},     {"cm", 0.01},   {"mm", 0.001},
                             {"in", 0.0254}, {"ft", 0.3048}, {"cmu", 0.0254 / 0.45}};
}  // namespace

std::optional<LengthUnit> length_unit_named(const std::string& name) {
  for (const auto& u : kUnits)
    if (name == u.name) return u;
  return std::nullopt;
}

LengthUnit guess_length_unit(double height_in_units) {
  return length_unit_for(height_in_units, 1.7);
}

LengthUnit length_unit_for(double units, double expected_metres) {
  LengthUnit best = kUnits[0];
  double best_cost = std::numeric_limits<double>::infinity();
  for (const auto& u : kUnits) {
    const double cost = std::fabs(std::log(std::max(units * u.metres, 1e-12) / expected_metres));
    if (cost < best_cost) {
      best_cost = cost;
      best = u;
    }
  }
  return best;
}

BvhSummary summarize(const BvhDocument& doc, const std::string& source,
                     std::optional<double> metres_per_unit) {
  BvhSummary s;
  s.source = source;
  s.joints = doc.joint_count();
  s.end_sites = doc.end_site_count();
  s.channels = doc.channel_count;
  s.frames = doc.frame_count;
  s.frame_rate = doc.frame_rate();
  s.duration = doc.frame_count * doc.frame_time;
  s.root = doc.joints.empty() ? "" : doc.joints[0].name;

  try {
    s.humanoid = detect_humanoid(doc, source);
    s.up = s.humanoid->up;
    s.forward = to_string(s.humanoid->forward);
  } catch (const HumanoidError& e) {
    s.humanoid_error = e.what();
  }
  const vec3 up = direction(s.up);

  const double inf = std::numeric_limits<double>::infinity();
  s.box_min = {inf, inf, inf};
  s.box_max = {-inf, -inf, -inf};
  const std::size_t n = doc.joints.size();
  std::vector<quat> rot(n);
  std::vector<vec3> pos(n);
  std::vector<double> extents, floors;
  const int frames = std::max(doc.frame_count, 1);  // no frames: the rest pose
  extents.reserve(static_cast<std::size_t>(frames));
  floors.reserve(static_cast<std::size_t>(frames));
  for (int f = 0; f < frames; ++f) {
    if (doc.frame_count > 0)
      forward_kinematics_frame(doc, f, rot.data(), pos.data());
    else
      pos = rest_positions(doc);
    double lo = inf, hi = -inf;
    for (const vec3& p : pos) {
      s.box_min = {std::min(s.box_min.x, p.x), std::min(s.box_min.y, p.y),
                   std::min(s.box_min.z, p.z)};
      s.box_max = {std::max(s.box_max.x, p.x), std::max(s.box_max.y, p.y),
                   std::max(s.box_max.z, p.z)};
      const double h = dot(p, up);
      lo = std::min(lo, h);
      hi = std::max(hi, h);
    }
    extents.push_back(hi - lo);
    floors.push_back(lo);
  }
  auto median = [](std::vector<double>& v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  s.height_units = median(extents);
  s.floor_units = median(floors);
  if (metres_per_unit) {
    s.unit = "given";
    s.metres_per_unit = *metres_per_unit;
  } else if (s.humanoid) {
    s.metres_per_unit = s.humanoid->metres_per_unit;
    s.unit = length_unit_for(1.0 / s.metres_per_unit, 1.0).name;
  } else {
    const LengthUnit u = guess_length_unit(s.height_units);
    s.unit = u.name;
    s.metres_per_unit = u.metres;
  }
  if (s.humanoid) s.humanoid->metres_per_unit = s.metres_per_unit;
  s.height_m = s.height_units * s.metres_per_unit;
  return s;
}

std::vector<FileSummary> summarize_files(const std::vector<std::string>& files,
                                         std::optional<double> metres_per_unit) {
  std::vector<FileSummary> out(files.size());
  const long long n = static_cast<long long>(files.size());
#pragma omp parallel for schedule(dynamic, 1) if (n > 1)
  for (long long i = 0; i < n; ++i) {
    const std::string& file = files[std::size_t(i)];
    try {
      const BvhDocument doc = read_bvh_file(file);
      out[std::size_t(i)].summary = summarize(doc, file == "-" ? "<stdin>" : file, metres_per_unit);
    } catch (const std::exception& e) {
      out[std::size_t(i)].error = e.what();
    }
  }
  return out;
}

nlohmann::ordered_json to_json(const BvhSummary& s) {
  auto v = [](vec3 p) { return nlohmann::ordered_json::array({p.x, p.y, p.z}); };
  nlohmann::ordered_json j = {{"file", s.source},
                              {"root", s.root},
                              {"joints", s.joints},
                              {"end_sites", s.end_sites},
                              {"channels", s.channels},
                              {"frames", s.frames},
                              {"frame_rate", s.frame_rate},
                              {"duration_s", s.duration},
                              {"unit", s.unit},
                              {"metres_per_unit", s.metres_per_unit},
                              {"height_units", s.height_units},
                              {"height_m", s.height_m},
                              {"bbox_min", v(s.box_min)},
                              {"bbox_max", v(s.box_max)},
                              {"bbox_min_m", v(s.box_min * s.metres_per_unit)},
                              {"bbox_max_m", v(s.box_max * s.metres_per_unit)}};
  j["up"] = to_string(s.up);
  j["forward"] = s.forward.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(s.forward);
  j["floor_m"] = s.floor_units * s.metres_per_unit;
  if (s.humanoid) {
    j["humanoid"] = to_json(*s.humanoid);
  } else {
    j["humanoid"] = nullptr;
    j["humanoid_error"] = s.humanoid_error;
  }
  return j;
}

std::string to_text(const BvhSummary& s) {
  char buf[1024];
  const vec3 a = s.box_min * s.metres_per_unit, b = s.box_max * s.metres_per_unit;
  std::snprintf(buf, sizeof buf,
                "%s\n"
                "  joints %d (root %s), end sites %d, channels %d\n"
                "  frames %d at %.6g fps, duration %.3f s\n"
                "  height %.3f m (%.4g %s units at %.6g m/unit)\n"
                "  bounding box (m) x [%.3f, %.3f]  y [%.3f, %.3f]  z [%.3f, %.3f]\n",
                s.source.c_str(), s.joints, s.root.c_str(), s.end_sites, s.channels, s.frames,
                s.frame_rate, s.duration, s.height_m, s.height_units, s.unit.c_str(),
                s.metres_per_unit, a.x, b.x, a.y, b.y, a.z, b.z);
  std::string out = buf;
  if (s.humanoid) {
    int mapped = 0;
    for (const auto& bone : s.humanoid->bones) mapped += !bone.empty();
    std::snprintf(buf, sizeof buf,
                  "  up %s, forward %s, floor %.3f m; humanoid: %d of %d bones mapped (Hips %s)\n",
                  to_string(s.up).c_str(), s.forward.c_str(), s.floor_units * s.metres_per_unit,
                  mapped, kHumanBoneCount, (*s.humanoid)[HumanBone::Hips].c_str());
    out += buf;
  } else {
    // The error names the file already; the summary's first line does too.
    const std::string why =
        s.humanoid_error.substr(std::min(s.humanoid_error.size(), s.source.size() + 2));
    out += "  up +y (assumed), " + why + "\n";
  }
  return out;
}

}  // namespace strider::motion
