#pragma once
// A summary of a BVH document: counts, timing, the humanoid mapping (up axis, facing, unit,
// bone roles) and the size in metres along the real up axis, bounding box.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "strider/motion/bvh.h"
#include "strider/motion/humanoid.h"

namespace strider::motion {

struct LengthUnit {
  const char* name;
  double metres;  // metres per file unit
};

// Picks the unit that makes `height_in_units` closest (on a log scale) to a person's height of
// 1.7 m, among m, cm, mm, inch, foot and the CMU conversion's unit (1/0.45 inch).
LengthUnit guess_length_unit(double height_in_units);
// The same choice for any length: the unit that puts `units` nearest `expected_metres` on a
// log scale (guess_length_unit(h) is length_unit_for(h, 1.7)).
LengthUnit length_unit_for(double units, double expected_metres);
// The unit of that list with this name ("m", "cm", "mm", "in", "ft", "cmu"), or nothing.
std::optional<LengthUnit> length_unit_named(const std::string& name);

struct BvhSummary {
  std::string source;
  int joints = 0, end_sites = 0, channels = 0, frames = 0;
  double frame_rate = 0, duration = 0;  // frames per second, seconds (frames x frame time)
  double height_units = 0;              // median over frames of the extent of all nodes along up
  std::string unit;                     // "m", "cm", ... or "given" for --scale
  double metres_per_unit = 1;
  double height_m = 0;
  vec3 box_min, box_max;  // over all nodes and frames, file units
  std::string root;
  SignedAxis up{1, 1};     // the humanoid mapping's up axis; +y when the file is no humanoid
  std::string forward;     // the mapping's facing ("+z"), empty when the file is no humanoid
  double floor_units = 0;  // median over frames of the lowest node's coordinate along up
  std::optional<HumanoidMap> humanoid;  // the detected mapping (metres_per_unit as above)
  std::string humanoid_error;           // why there is none
};

// Summarises `doc`. The up axis and unit come from the humanoid mapping (detect_humanoid);
// for a file that is no humanoid up is +y and the unit is guessed from the height
// (guess_length_unit). A given `metres_per_unit` replaces the unit either way.
BvhSummary summarize(const BvhDocument& doc, const std::string& source,
                     std::optional<double> metres_per_unit = std::nullopt);
// The summary as JSON: file, root, joints, end_sites, channels, frames, frame_rate, duration_s,
// unit, metres_per_unit, height_units, height_m, bbox_min, bbox_max, bbox_min_m, bbox_max_m,
// up, forward (null for no humanoid), floor_m, and "humanoid": the mapping's to_json, or null
// with "humanoid_error".
// One file's outcome in summarize_files: its summary, or the error message of a file that could
// not be read or parsed.
struct FileSummary {
  std::optional<BvhSummary> summary;
  std::string error;
};
// Reads ("-" is stdin, named "<stdin>") and summarises each file, in parallel over the files on
// the OpenMP threads (OMP_NUM_THREADS; one document in memory per thread at a time); results in
// the order of `files`. Never throws for a bad file: its error is in the result.
std::vector<FileSummary> summarize_files(const std::vector<std::string>& files,
                                         std::optional<double> metres_per_unit = std::nullopt);
nlohmann::ordered_json to_json(const BvhSummary& s);
// A few human-readable lines.
std::string to_text(const BvhSummary& s);

}  // namespace strider::motion
