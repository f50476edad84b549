#pragma once
// Paths drawn in a file (docs/design.md §6, samples/paths/README.md): line, arc and stop segments
// with speeds, turned into the root-motion feature channels (local x/z velocity, turning rate) that
// motion-synth follows, with foot contacts from the checkpoint's gait model.
//
// Conventions are those of the features (docs/design.md §3): Y up, metres; a yaw turns the facing
// direction onto +Z, so the facing direction is (-sin yaw, 0, cos yaw); the character's left is
// +X when it faces +Z; a LEFT turn (counter-clockwise seen from above) has NEGATIVE turning.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "strider/motion/gait.h"
#include "strider/motion/rotation.h"

namespace strider::motion {

struct PathSegment {
  enum class Kind { line, arc, stop };
  Kind kind = Kind::line;
  double length = 0;   // line: metres (> 0)
  double angle = 0;    // arc: degrees turned, + = left (counter-clockwise seen from above), != 0
  double radius = 0;   // arc: metres (> 0)
  double seconds = 0;  // stop: seconds standing (>= 0)
  double speed = 0;    // line and arc: m/s (> 0); 0 when the spec gives none (with_speed fills it)
  // Metres along the path (0 for a stop).
  double path_length() const;
};

struct PathSpec {
  std::vector<PathSegment> segments;
  double acceleration = 1.0;      // m/s^2, the most the speed changes (> 0)
  motion::vec3 start_position{};  // metres, on the floor (y = 0)
  double start_heading = 0;  // degrees counter-clockwise seen from above, 0 = facing +Z (= -yaw)
};

// Limits of a path spec: lengths, radii, arcs and start coordinates within kMaxPathMetres,
// speeds up to kMaxPathSpeed, and at most kMaxPathFrames frames sampled (5 minutes at 60 fps),
// which bounds the memory and time of synthesising along it (besides the 3,600 s duration cap).
inline constexpr double kMaxPathMetres = 100000;
inline constexpr double kMaxPathSpeed = 50;
inline constexpr int kMaxPathFrames = 18000;

// Reads a path spec from a parsed JSON object (format in samples/paths/README.md); `source`
// names it in errors. Throws std::runtime_error with one line "SOURCE: segment N: WHAT" (N from
// 1) or "SOURCE: WHAT" for: missing or empty segments, a segment that is not an object, with no
// kind or two kinds or an unknown key, a missing or non-number value, speed/radius/length <= 0,
// a negative stop, an arc of 0 degrees, acceleration <= 0, an unknown top-level key, a value
// beyond the limits above, a start heading beyond +-360 degrees. A line or arc without a speed
// is allowed: it walks at the style's typical speed (with_speed).
//
PathSpec parse_path_spec(const nlohmann::json& j, const std::string& source);
// The same from a file (read_json_object); errors name the path.
PathSpec load_path_spec(const std::string& path);

// Whether a line or arc of `spec` gives no speed.
bool needs_speed(const PathSpec& spec);
// `spec` with `speed` (m/s, > 0) on every line and arc that gives none. Throws
// std::invalid_argument for a speed that is not in (0, kMaxPathSpeed].
PathSpec with_speed(PathSpec spec, double speed);

// The path sampled at fps: frames + 1 root points and yaws, and per frame t (0..frames-1) the
// feature channels vx, vz (m/frame, turn(yaw[t+1], reference[t+1] - reference[t])) and turning
// (rad/frame, yaw[t+1] - yaw[t]), as compute_features gives them, and the root's horizontal
// speed over the frame (m/s), for gait_contacts.
struct PathTrajectory {
  int frames = 0;
  double fps = 60;
  std::vector<double> vx, vz, turning, speed;  // frames entries each
  std::vector<motion::vec3> reference;         // frames + 1 world points (y = 0)
  std::vector<double> yaw;                     // frames + 1 yaws (radians, continuous, not wrapped)
  double duration = 0;  // seconds of the path (frames = ceil(duration * fps), >= 1)
};

// Samples a path: the root runs along the segments by arc length with the heading on the path
// tangent (exact geometry: arcs are circular, in closed form). The speed follows each segment's
// speed and changes by at most `acceleration` m/s^2: it starts from standing, slows down in time
// to reach 0 at each stop segment and at the end, and slows down before a slower segment (it
// speeds up only once in the faster one). A stop holds position and heading for its seconds.
// Throws std::runtime_error for fps <= 0, a spec that fails the checks of parse_path_spec, a
// segment without a speed (fill it with with_speed first), or a path longer than an hour.
PathTrajectory trajectory_of(const PathSpec& spec, double fps = 60);

// Foot contacts for the trajectory from the gait model: frames x 4 (left ankle, left toe, right
// ankle, right toe), gait_contacts(gait, trajectory.speed, trajectory.fps, cadence_scale).
std::vector<double> path_contacts(const GaitModel& gait, const PathTrajectory& trajectory,
                                  double cadence_scale = 1.0);

// The 7 trajectory feature channels per frame, frames x 7 row-major, in feature order: vx, vz,
// turning, then the 4 contacts of path_contacts.
std::vector<double> path_channels(const GaitModel& gait, const PathTrajectory& trajectory,
                                  double cadence_scale = 1.0);

// The mean speed (m/s) of the frames of `speed` at or above `standing` m/s; 0 if none is.
double moving_speed(const std::vector<double>& speed, double standing);

}  // namespace strider::motion
