#pragma once
// The BVH document model, its bounded parser and its exact writer.
//
// The model is faithful to the file: the joint tree in file order (every parent index is
// smaller than its children's), names, OFFSETs, per-joint CHANNELS in file order (0-6 of the
// six names, on any joint), End Sites as nodes without channels, the frame count, the frame
// time and every motion value as a double. Angles stay in degrees, as in the file.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "strider/motion/rotation.h"

namespace strider::motion {

enum class Channel : std::uint8_t {
  Xposition,
  Yposition,
  Zposition,
  Xrotation,
  Yrotation,
  Zrotation
};
const char* to_string(Channel c);
inline bool is_position(Channel c) { return c <= Channel::Zposition; }
// 0 = X, 1 = Y, 2 = Z for either kind of channel.
inline int axis_of(Channel c) { return static_cast<int>(c) % 3; }

struct BvhJoint {
  std::string name;               // empty for End Sites
  int parent = -1;                // index into BvhDocument::joints, -1 for a ROOT
  vec3 offset;                    // in file units
  std::vector<Channel> channels;  // in file order
  int first_channel = 0;          // index of channels[0] within a motion row
  bool end_site = false;          // an End Site: no name, no channels, no children
};

struct BvhDocument {
  std::vector<BvhJoint> joints;  // parents before children, in file order
  int frame_count = 0;
  double frame_time = 0;       // seconds per frame, > 0
  int channel_count = 0;       // values per motion row
  std::vector<double> motion;  // frame_count x channel_count, row-major

  double* frame(int f) { return motion.data() + static_cast<std::size_t>(f) * channel_count; }
  const double* frame(int f) const {
    return motion.data() + static_cast<std::size_t>(f) * channel_count;
  }
  double frame_rate() const { return 1.0 / frame_time; }
  // Joints that are not End Sites.
  int joint_count() const;
  int end_site_count() const;
  // Index of the joint (not End Site) with this exact name, or -1.
  int find_joint(std::string_view name) const;
  // Recomputes every first_channel and channel_count from the channel lists.
  void renumber_channels();
};

// A parse failure (or any bad-data failure of a file): what() is "FILE:LINE:COL: message".
class BvhError : public std::runtime_error {
 public:
  BvhError(std::string file, int line, int column, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }

 private:
  std::string file_;
  int line_, column_;
};

// Limits of the parser: inputs beyond them are rejected with a BvhError, never allocated.
struct BvhLimits {
  int max_joints = 10000;  // joints plus End Sites
  int max_depth = 1000;    // nesting levels of JOINT blocks (the written file grows with depth^2)
  std::size_t max_name_length = 256;
};

// Parses BVH text. `source_name` is used in error messages only. Accepts CRLF or LF, tabs,
// ".5" and "1e-3" numbers, a leading '+', keywords in any letter case, a UTF-8 byte order mark,
// and joint names with spaces or ':'. Each motion row must sit on its own line with exactly
// channel_count values. Throws BvhError on anything else, including NaN/Inf values, a Frames
// count that the data does not hold and a non-positive frame time.
BvhDocument parse_bvh(std::string_view text, const std::string& source_name,
                      const BvhLimits& limits = {});
// Reads the whole file (or stdin for "-", at most kMaxInputBytes of strider/common/fileio.h)
// and parses it. Input that does not start like a BVH is rejected from its first bytes. Throws
// BvhError if unreadable, too large or malformed.
BvhDocument read_bvh_file(const std::string& path, const BvhLimits& limits = {});

// Writes the document as BVH text with tab indentation, LF line ends and every number in its
// shortest round-trip form, so parse_bvh(write_bvh(d)) reproduces d exactly.
std::string write_bvh(const BvhDocument& doc);
// The largest coordinate a written take may reach, in file units: 100 km in millimetres, the
// smallest unit in use. Applies to OFFSETs, position channels and every joint's world position.
inline constexpr double kMaxCoordinate = 1e8;
// The largest rotation channel value a written take may hold, in degrees.
inline constexpr double kMaxAngleDegrees = 1e9;
// Checks that a document is fit to be written: a finite positive frame time, every OFFSET and
// motion value finite, coordinates (local and world, by forward kinematics) within
// kMaxCoordinate and angles within kMaxAngleDegrees. Throws std::runtime_error "WHAT: ..." naming
// the joint and frame of the first offending value (diverged or absurd motion).
void check_plausible(const BvhDocument& doc, const std::string& what);
// Writes to `path` ("-" for stdout) through a temporary file renamed into place, so a failed
// run never leaves a partial file. Checks the document first (check_plausible). Throws
// std::runtime_error naming the path on failure.
void write_bvh_file(const BvhDocument& doc, const std::string& path);

}  // namespace strider::motion
