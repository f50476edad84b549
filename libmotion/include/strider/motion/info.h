#pragma once
// A summary of a BVH document: counts, timing, size in metres, bounding box.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "strider/motion/bvh.h"

namespace strider::motion {

struct LengthUnit {
  const char* name;
  double metres;  // metres per file unit
};

// Picks the unit that makes `height_in_units` closest (on a log scale) to a person's height of
// 1.7 m, among m, cm, mm, inch, foot and the CMU conversion's unit (1/0.45 inch).
LengthUnit guess_length_unit(double height_in_units);

struct BvhSummary {
  std::string source;
  int joints = 0, end_sites = 0, channels = 0, frames = 0;
  double frame_rate = 0, duration = 0;  // frames per second, seconds (frames x frame time)
  double height_units = 0;              // median over frames of the vertical extent of all nodes
  std::string unit;                     // "m", "cm", ... or "given" for --scale
  double metres_per_unit = 1;
  double height_m = 0;
  vec3 box_min, box_max;  // over all nodes and frames, file units
  std::string root;
};

// Summarises `doc`; a given `metres_per_unit` replaces the unit guess.
BvhSummary summarize(const BvhDocument& doc, const std::string& source,
                     std::optional<double> metres_per_unit = std::nullopt);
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
