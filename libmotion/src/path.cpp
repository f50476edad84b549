#include "strider/motion/path.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "strider/common/fileio.h"

namespace strider::motion {

namespace {

constexpr double kMaxSeconds = 3600;  // the longest path trajectory_of samples
constexpr double kStep =
    0.001;  // metres between samples of the speed profile (finer for short paths)
constexpr double kMaxSamples = 2e6;  // samples of the speed profile of one run, at most
constexpr double kMaxFrames = 1e7;   // frames of a trajectory, at most

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Checks one segment's values; returns the problem or "".
std::string segment_problem(const PathSegment& s, bool allow_unset_speed) {
  switch (s.kind) {
    case PathSegment::Kind::line:
      if (!(s.length > 0)) return "line length must be > 0, not " + number(s.length);
      if (!(s.length <= kMaxPathMetres))
        return "line length " + number(s.length) + " m is more than the " + number(kMaxPathMetres) +
               " m limit";
      break;
    case PathSegment::Kind::arc:
      if (!(s.radius > 0)) return "arc radius must be > 0, not " + number(s.radius);
      if (!(s.radius <= kMaxPathMetres))
        return "arc radius " + number(s.radius) + " m is more than the " + number(kMaxPathMetres) +
               " m limit";
      if (s.angle == 0 || !std::isfinite(s.angle))
        return "arc angle must not be " + number(s.angle);
      if (!(s.path_length() <= kMaxPathMetres))
        return "arc length " + number(s.path_length()) + " m is more than the " +
               number(kMaxPathMetres) + " m limit";
      break;
    case PathSegment::Kind::stop:
      if (!(s.seconds >= 0) || !std::isfinite(s.seconds))
        return "negative stop " + number(s.seconds);
      return "";
  }
  if (s.speed == 0 && allow_unset_speed) return "";
  if (!(s.speed > 0) || !std::isfinite(s.speed))
    return (s.speed < 0 ? "negative speed " : "speed must be > 0, not ") + number(s.speed);
  if (s.speed > kMaxPathSpeed)
    return "speed " + number(s.speed) + " m/s is more than the " + number(kMaxPathSpeed) +
           " m/s limit";
  return "";
}

// A motion piece placed in the world: where it starts and how it bends.
struct Piece {
  double s0 = 0, length = 0, speed = 0;
  double curvature = 0;  // yaw change per metre (negative for a left arc)
  motion::vec3 p0{};
  double yaw0 = 0;

  motion::vec3 point(double s) const {
    s = std::clamp(s - s0, 0.0, length);
    if (curvature == 0) return p0 + s * motion::vec3{-std::sin(yaw0), 0, std::cos(yaw0)};
    const double k = curvature, y = yaw0;
    // Integral of the facing direction (-sin, 0, cos) of yaw(u) = yaw0 + k u.
    return p0 + motion::vec3{(std::cos(y + k * s) - std::cos(y)) / k, 0,
                             (std::sin(y + k * s) - std::sin(y)) / k};
  }
  double yaw(double s) const { return yaw0 + curvature * std::clamp(s - s0, 0.0, length); }
};

// Between stops: a stretch of path pieces [first, last) run from standing to standing, with its
// speed profile sampled on arc length and the time at each sample.
struct Run {
  double s0 = 0;                // path arc length at its start
  std::vector<double> s, v, t;  // samples: arc length from s0, speed, time from the start
  double duration() const { return t.empty() ? 0 : t.back(); }
  // Arc length (from s0) at time tau, assuming constant acceleration between samples.
  double at(double tau) const {
    if (tau <= 0) return 0;
    if (tau >= t.back()) return s.back();
    const auto i = std::size_t(std::upper_bound(t.begin(), t.end(), tau) - t.begin()) - 1;
    const double ds = s[i + 1] - s[i], dt = t[i + 1] - t[i];
    const double acc = (v[i + 1] - v[i]) / dt, x = tau - t[i];
    return std::min(s[i] + v[i] * x + 0.5 * acc * x * x, s[i] + ds);
  }
};

Run make_run(const std::vector<Piece>& pieces, std::size_t first, std::size_t last,
             double acceleration) {
  Run run;
  run.s0 = pieces[first].s0;
  double total = 0;
  for (std::size_t p = first; p < last; ++p) total += pieces[p].length;
  const double step = std::max(std::min(kStep, total / 64), total / kMaxSamples);
  std::vector<double> cap;
  for (std::size_t p = first; p < last; ++p) {
    const int n = std::max(1, int(std::ceil(pieces[p].length / step)));
    const double base = pieces[p].s0 - run.s0;
    if (p == first) {
      run.s.push_back(0);
      cap.push_back(0);
    } else {
      cap.back() = std::min(cap.back(), pieces[p].speed);  // a boundary keeps the slower speed
    }
    for (int i = 1; i <= n; ++i) {
      run.s.push_back(base + pieces[p].length * double(i) / n);
      cap.push_back(pieces[p].speed);
    }
  }
  cap.back() = 0;
  const std::size_t n = run.s.size();
  run.v = cap;
  for (std::size_t i = 1; i < n; ++i)
    run.v[i] = std::min(run.v[i], std::sqrt(run.v[i - 1] * run.v[i - 1] +
                                            2 * acceleration * (run.s[i] - run.s[i - 1])));
  for (std::size_t i = n - 1; i-- > 0;)
    run.v[i] = std::min(run.v[i], std::sqrt(run.v[i + 1] * run.v[i + 1] +
                                            2 * acceleration * (run.s[i + 1] - run.s[i])));
  run.t.assign(n, 0);
  for (std::size_t i = 1; i < n; ++i)
    run.t[i] = run.t[i - 1] + 2 * (run.s[i] - run.s[i - 1]) / (run.v[i - 1] + run.v[i]);
  return run;
}

double number_at(const nlohmann::json& o, const char* key, const std::string& where) {
  const auto& v = o.at(key);
  if (!v.is_number())
    throw std::runtime_error(where + std::string(key) + " must be a number, not " +
                             json_excerpt(v));
  return v.get<double>();
}

}  // namespace

double PathSegment::path_length() const {
  switch (kind) {
    case Kind::line:
      return length;
    case Kind::arc:
      return std::fabs(angle) * motion::kPi / 180 * radius;
    case Kind::stop:
      return 0;
  }
  return 0;
}

PathSpec parse_path_spec(const nlohmann::json& j, const std::string& source) {
  const std::string at = source + ": ";
  if (!j.is_object()) throw std::runtime_error(at + "a path spec must be a JSON object");
  PathSpec spec;
  for (const auto& [key, value] : j.items()) {
    if (key == "segments" || key == "description") continue;
    if (key == "acceleration") {
      spec.acceleration = number_at(j, "acceleration", at);
      if (!(spec.acceleration > 0))
        throw std::runtime_error(at + "acceleration must be > 0, not " + number(spec.acceleration));
    } else if (key == "start") {
      if (!value.is_object())
        throw std::runtime_error(at + "start must be an object {\"x\", \"z\", \"heading\"}");
      for (const auto& [k, v] : value.items()) {
        (void)v;
        if (k == "x")
          spec.start_position.x = number_at(value, "x", at + "start: ");
        else if (k == "z")
          spec.start_position.z = number_at(value, "z", at + "start: ");
        else if (k == "heading")
          spec.start_heading = number_at(value, "heading", at + "start: ");
        else
          throw std::runtime_error(at + "start: unknown key '" + k + "' (x, z, heading)");
      }
      if (!(std::abs(spec.start_position.x) <= kMaxPathMetres &&
            std::abs(spec.start_position.z) <= kMaxPathMetres))
        throw std::runtime_error(at + "start: x and z must be within +-" + number(kMaxPathMetres) +
                                 " m");
      if (!(std::abs(spec.start_heading) <= 360))
        throw std::runtime_error(at + "start: heading must be within +-360 degrees, not " +
                                 number(spec.start_heading));
    } else {
      throw std::runtime_error(at + "unknown key '" + key +
                               "' (segments, acceleration, start, description)");
    }
  }
  if (j.contains("description") && !j["description"].is_string())
    throw std::runtime_error(at + "description must be a string");
  if (!j.contains("segments")) throw std::runtime_error(at + "no segments");
  const auto& segs = j["segments"];
  if (!segs.is_array()) throw std::runtime_error(at + "segments must be an array");
  if (segs.empty()) throw std::runtime_error(at + "empty segments");
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const std::string where = at + "segment " + std::to_string(i + 1) + ": ";
    const auto& o = segs[i];
    if (!o.is_object())
      throw std::runtime_error(where + "must be an object, not " + json_excerpt(o));
    std::vector<std::string> kinds;
    for (const auto& [key, value] : o.items()) {
      (void)value;
      if (key == "line" || key == "arc" || key == "stop")
        kinds.push_back(key);
      else if (key != "speed" && key != "radius")
        throw std::runtime_error(where + "unknown key '" + key +
                                 "' (line, arc, stop, speed, radius)");
    }
    if (kinds.empty()) throw std::runtime_error(where + "no kind: needs one of line, arc, stop");
    if (kinds.size() > 1)
      throw std::runtime_error(where + "two kinds: " + kinds[0] + " and " + kinds[1]);
    PathSegment s;
    const std::string& kind = kinds[0];
    if (kind == "stop") {
      s.kind = PathSegment::Kind::stop;
      s.seconds = number_at(o, "stop", where);
      if (o.contains("speed") || o.contains("radius"))
        throw std::runtime_error(where + "a stop takes no speed or radius");
    } else {
      if (o.contains("speed")) {
        s.speed = number_at(o, "speed", where);
        if (s.speed == 0) throw std::runtime_error(where + "speed must be > 0, not 0");
      }
      if (kind == "line") {
        s.kind = PathSegment::Kind::line;
        s.length = number_at(o, "line", where);
        if (o.contains("radius")) throw std::runtime_error(where + "a line takes no radius");
      } else {
        s.kind = PathSegment::Kind::arc;
        s.angle = number_at(o, "arc", where);
        if (!o.contains("radius")) throw std::runtime_error(where + "arc needs a radius (m)");
        s.radius = number_at(o, "radius", where);
      }
    }
    const std::string problem = segment_problem(s, true);
    if (!problem.empty()) throw std::runtime_error(where + problem);
    spec.segments.push_back(s);
  }
  return spec;
}

PathSpec load_path_spec(const std::string& path) {
  return parse_path_spec(read_json_object(path, "the path spec"), path);
}

bool needs_speed(const PathSpec& spec) {
  return std::any_of(spec.segments.begin(), spec.segments.end(), [](const PathSegment& s) {
    return s.kind != PathSegment::Kind::stop && s.speed == 0;
  });
}

PathSpec with_speed(PathSpec spec, double speed) {
  if (!(speed > 0 && speed <= kMaxPathSpeed))
    throw std::invalid_argument("path: default speed " + number(speed) + " m/s is not in (0, " +
                                number(kMaxPathSpeed) + "]");
  for (auto& s : spec.segments)
    if (s.kind != PathSegment::Kind::stop && s.speed == 0) s.speed = speed;
  return spec;
}

double moving_speed(const std::vector<double>& speed, double standing) {
  double sum = 0;
  int n = 0;
  for (double v : speed)
    if (v >= standing) sum += v, ++n;
  return n > 0 ? sum / n : 0.0;
}

PathTrajectory trajectory_of(const PathSpec& spec, double fps) {
  if (!(fps > 0) || !std::isfinite(fps))
    throw std::runtime_error("path: fps must be > 0, not " + number(fps));
  if (spec.segments.empty()) throw std::runtime_error("path: empty segments");
  if (!(spec.acceleration > 0) || !std::isfinite(spec.acceleration))
    throw std::runtime_error("path: acceleration must be > 0, not " + number(spec.acceleration));
  for (std::size_t i = 0; i < spec.segments.size(); ++i) {
    if (spec.segments[i].kind != PathSegment::Kind::stop && spec.segments[i].speed == 0)
      throw std::runtime_error("path: segment " + std::to_string(i + 1) +
                               " gives no speed (with_speed fills it)");
    const std::string problem = segment_problem(spec.segments[i], false);
    if (!problem.empty())
      throw std::runtime_error("path: segment " + std::to_string(i + 1) + ": " + problem);
  }

  // A lower bound of the duration (each segment at its speed), checked before sampling anything.
  double least = 0;
  for (const auto& seg : spec.segments)
    least += seg.kind == PathSegment::Kind::stop ? seg.seconds : seg.path_length() / seg.speed;
  if (!(least <= kMaxSeconds))
    throw std::runtime_error("path: lasts at least " + number(least) + " s, more than the " +
                             number(kMaxSeconds) + " s limit");

  // Geometry: motion pieces in the world, in closed form.
  std::vector<Piece> pieces;
  motion::vec3 p{spec.start_position.x, 0, spec.start_position.z};
  double yaw = -spec.start_heading * motion::kPi / 180, s = 0;
  // Phases in time: a run of pieces [first, last) or a stop.
  struct Phase {
    bool stop = false;
    std::size_t first = 0, last = 0;
    double seconds = 0, s_at = 0;
    Run run;
  };
  std::vector<Phase> phases;
  for (const auto& seg : spec.segments) {
    if (seg.kind == PathSegment::Kind::stop) {
      phases.push_back({true, 0, 0, seg.seconds, s, {}});
      continue;
    }
    Piece piece;
    piece.s0 = s;
    piece.length = seg.path_length();
    piece.speed = seg.speed;
    piece.curvature =
        seg.kind == PathSegment::Kind::arc ? -(seg.angle > 0 ? 1.0 : -1.0) / seg.radius : 0;
    piece.p0 = p;
    piece.yaw0 = yaw;
    if (seg.kind == PathSegment::Kind::arc)
      yaw -= seg.angle * motion::kPi / 180;  // exact, not from the curvature
    p = piece.point(s + piece.length);
    s += piece.length;
    if (phases.empty() || phases.back().stop)
      phases.push_back({false, pieces.size(), pieces.size(), 0, 0, {}});
    pieces.push_back(piece);
    phases.back().last = pieces.size();
  }
  double duration = 0;
  for (auto& ph : phases) {
    if (!ph.stop) {
      ph.run = make_run(pieces, ph.first, ph.last, spec.acceleration);
      ph.seconds = ph.run.duration();
    }
    duration += ph.seconds;
  }
  if (duration > kMaxSeconds)
    throw std::runtime_error("path: lasts " + number(duration) + " s, more than the " +
                             number(kMaxSeconds) + " s limit");

  // Where the path is at time t.
  const motion::vec3 start = pieces.empty()
                                 ? motion::vec3{spec.start_position.x, 0, spec.start_position.z}
                                 : pieces.front().p0;
  const double start_yaw = -spec.start_heading * motion::kPi / 180;
  auto piece_at = [&](double arc) -> const Piece& {
    std::size_t i = 0;
    while (i + 1 < pieces.size() && pieces[i + 1].s0 <= arc) ++i;
    return pieces[i];
  };
  auto pose_at = [&](double t, motion::vec3& point, double& heading) {
    double arc = -1;
    double elapsed = 0;
    for (const auto& ph : phases) {
      if (t <= elapsed + ph.seconds || &ph == &phases.back()) {
        arc = ph.stop ? ph.s_at : ph.run.s0 + ph.run.at(t - elapsed);
        break;
      }
      elapsed += ph.seconds;
    }
    if (pieces.empty()) {
      point = start;
      heading = start_yaw;
      return;
    }
    const Piece& pc = piece_at(arc);
    point = pc.point(arc);
    heading = pc.yaw(arc);
  };

  if (duration * fps > kMaxFrames)
    throw std::runtime_error("path: " + number(duration * fps) + " frames, more than the " +
                             number(kMaxFrames) + " limit");
  if (duration * fps > double(kMaxPathFrames))
    throw std::runtime_error("path: lasts " + number(duration) + " s, " +
                             number(std::ceil(duration * fps)) + " frames at " + number(fps) +
                             " fps, more than the " + std::to_string(kMaxPathFrames) +
                             " frames a path may produce");
  PathTrajectory out;
  out.fps = fps;
  out.duration = duration;
  out.frames = std::max(1, int(std::ceil(duration * fps - 1e-9)));
  const auto n = std::size_t(out.frames);
  out.reference.resize(n + 1);
  out.yaw.resize(n + 1);
  for (std::size_t k = 0; k <= n; ++k)
    pose_at(std::min(double(k) / fps, duration), out.reference[k], out.yaw[k]);
  out.vx.resize(n);
  out.vz.resize(n);
  out.turning.resize(n);
  out.speed.resize(n);
  for (std::size_t t = 0; t < n; ++t) {
    const motion::vec3 d = out.reference[t + 1] - out.reference[t];
    const motion::vec3 v = turn(out.yaw[t + 1], d);
    out.vx[t] = v.x;
    out.vz[t] = v.z;
    out.turning[t] = std::remainder(out.yaw[t + 1] - out.yaw[t], 2 * motion::kPi);
    out.speed[t] = std::hypot(d.x, d.z) * fps;
  }
  return out;
}

std::vector<double> path_contacts(const GaitModel& gait, const PathTrajectory& trajectory,
                                  double cadence_scale) {
  return gait_contacts(gait, trajectory.speed, trajectory.fps, cadence_scale);
}

std::vector<double> path_channels(const GaitModel& gait, const PathTrajectory& trajectory,
                                  double cadence_scale) {
  const auto contacts = path_contacts(gait, trajectory, cadence_scale);
  constexpr int T = motion::FeatureLayout::kTrajectoryChannels;
  std::vector<double> out(std::size_t(trajectory.frames) * T);
  for (std::size_t t = 0; t < std::size_t(trajectory.frames); ++t) {
    double* row = out.data() + T * t;
    row[0] = trajectory.vx[t];
    row[1] = trajectory.vz[t];
    row[2] = trajectory.turning[t];
    for (std::size_t c = 0; c < 4; ++c) row[3 + c] = contacts[4 * t + c];
  }
  return out;
}

}  // namespace strider::motion
