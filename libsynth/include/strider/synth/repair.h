#pragma once
// motion-repair's work (docs/design.md §5, §7): a take projected onto the motion manifold and
// pulled, in hidden space, towards its own foot contacts, the floor, its skeleton's bone lengths
// and its root trajectory; then back to world positions and, by IK, onto its own skeleton.
// Method robust (the default) keeps what is right in the input: of the difference between the
// input's joint positions and the manifold's it keeps what is neither an outlier nor noise
// (motion::keep_robust); method projection is the manifold's motion alone.
#include <string>

#include <nlohmann/json.hpp>

#include "strider/common/timing.h"
#include "strider/motion/bvh.h"
#include "strider/motion/robust.h"
#include "strider/synth/hidden.h"

namespace strider::synth {

enum class RepairMethod { robust, projection };

struct RepairOptions {
  RepairMethod method = RepairMethod::robust;
  OptimiseOptions optimise;  // iterations 0: the plain projection onto the manifold
  // Frames (at the model's rate): Gaussian smoothing of the input's joint positions before
  // encoding. The manifold alone removes little of per-frame rotation noise.
  double smoothing = 2.5;
  // m/s: the contact speed limit of the relabelling between the two halves of the steps.
  double relabel_speed = 1.0;
  int segment_frames = kMaxSegmentFrames;  // longest piece the network sees at once (hidden.h)
  motion::RobustOptions robust;  // method robust: what of the input is kept (motion/robust.h)
};

// The settings table of repair (settings.h; configs/repair.json is its defaults): method, the
// constraint pass's keys (optimise_settings) at the top level, smoothing, relabel_speed and the
// robust method's keep_sigma, outlier_threshold, detail_threshold, outlier_turn, plant_speed,
// hold_sigma, still_sigma and still_reach.
const settings::Schema<RepairOptions>& repair_settings();

struct RepairReport {
  std::string input, output, profile, model;  // files (output only from repair_file)
  int frames = 0;                             // of the input and the output
  double fps = 0;                             // the input's
  int segments = 0, iterations = 0;
  RepairOptions options;
  // The costs of the input's own features, of the plain projection and of the result.
  motion::ConstraintCosts input_costs, projected, repaired;
  double ik_mean_error_mm = 0, ik_max_error_mm = 0;
  // Method robust: the share of joint frames dropped as outliers and the mean length (cm) of
  // the input residual kept on top of the manifold's motion.
  double outlier_share = 0, kept_residual_cm = 0;
  StageTimes ms;  // features, encode, optimise, decode, ik (and parse, write from repair_file)
};
// The report as JSON (motion-repair --report).
nlohmann::ordered_json to_json(const RepairReport& report);

struct RepairResult {
  motion::BvhDocument motion;  // the input's skeleton, channel layout and frame rate
  RepairReport report;
};

// Repairs `input` (named `source` in messages), seen through `profile` (its own skeleton
// family, which may differ from the model's: all profiles share joint order and meaning), with
// the workspace's model. Takes of any length (see cut_segments in hidden.h).
RepairResult repair(Workspace& ws, const motion::BvhDocument& input,
                    const motion::SkeletonProfile& profile, const std::string& source,
                    const RepairOptions& options);

// Reads `input_path` ("-" for stdin, named <stdin>), repairs it and writes `output_path` ("-"
// for stdout) atomically. `skeleton` names the input's profile (empty: detected).
RepairReport repair_file(Workspace& ws, const std::string& input_path,
                         const std::string& output_path, const RepairOptions& options,
                         const std::string& skeleton, const std::string& profiles_dir);

}  // namespace strider::synth
