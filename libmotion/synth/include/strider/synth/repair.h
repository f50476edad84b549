#pragma once
// motion-repair's work (DESIGN §5, §7): a take projected onto the motion manifold and pulled,
// in hidden space, towards its own foot contacts, the floor, its skeleton's bone lengths and
// its root trajectory; then back to world positions and, by IK, onto its own skeleton.
#include <string>

#include <nlohmann/json.hpp>

#include "strider/motion/bvh.h"
#include "strider/synth/hidden.h"

namespace strider::synth {

struct RepairOptions {
  OptimiseOptions optimise;  // iterations 0: the plain projection onto the manifold
  // Frames (at the model's rate): Gaussian smoothing of the input's joint positions before
  // encoding. The manifold alone removes little of per-frame rotation noise.
  double smoothing = 4;
  // m/s: the contact speed limit of the relabelling between the two halves of the steps.
  double relabel_speed = 1.5;
  int segment_frames = kMaxSegmentFrames;  // longest piece the network sees at once (hidden.h)
};

// Loads defaults overridden by the keys of a JSON file (configs/repair.json): iterations,
// learning_rate, tolerance, smoothing, relabel_speed, and weights {foot, floor, bone,
// trajectory}. Throws
// std::runtime_error naming the file for unknown keys or bad values.
RepairOptions load_repair_options(const std::string& path);
nlohmann::ordered_json to_json(const RepairOptions& options);

struct RepairResult {
  motion::BvhDocument motion;  // the input's skeleton, channel layout and frame rate
  nlohmann::ordered_json
      report;  // costs before and after, iterations, IK error, milliseconds per stage
};

// Repairs `input` (named `source` in messages), seen through `profile` (its own skeleton
// family, which may differ from the model's: all profiles share joint order and meaning), with
// `model`. Takes of any length (see cut_windows in hidden.h).
RepairResult repair(Model& model, const motion::BvhDocument& input,
                    const motion::SkeletonProfile& profile, const std::string& source,
                    const RepairOptions& options);

// Reads `input_path` ("-" for stdin), repairs it and writes `output_path` ("-" for stdout)
// atomically; the report's "ms" gains "parse" and "write".
nlohmann::ordered_json repair_file(Model& model, const std::string& input_path,
                                   const std::string& output_path, const RepairOptions& options,
                                   const std::string& skeleton, const std::string& profiles_dir);

}  // namespace strider::synth
