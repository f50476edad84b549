#pragma once
// Working in the manifold's hidden space (docs/design.md §5, §6): a take's features cut into
// windows and encoded, hidden units optimised against the constraint costs through the frozen
// decoder, and decoded windows blended back into one take of features and world positions.
#include <functional>
#include <string>
#include <vector>

#include "strider/common/settings.h"
#include "strider/motion/constraints.h"
#include "strider/synth/model.h"

namespace strider::synth {

// A take's features cut for the network. The networks are convolutional, so a take is not cut
// into training-sized windows: up to `max_frames` rows it is one segment (its length rounded
// up to even), so nothing is computed twice and there is no seam at all; a longer take is cut
// into segments of max_frames overlapping by `overlap` rows (which bounds the memory of the
// convolutions' im2col buffers) and cross-faded linearly there.
struct Segments {
  std::vector<motion::Window> windows;  // un-normalised segments (make_windows of dataset.h)
  nn::Tensor<float> x;                  // normalised, segments x channels x frames
  int rows = 0;                         // feature rows of the take
  int overlap = 0;                      // rows shared by neighbouring segments
};
inline constexpr int kMaxSegmentFrames = 2048;
Segments cut_segments(const motion::Features& features, const Model& model,
                      int max_frames = kMaxSegmentFrames);

// Per window: the contact labels and trajectory channels of `windows` (the motion's own, or a
// path's) as constraint targets.
std::vector<motion::ConstraintTargets> targets_of(const std::vector<motion::Window>& windows);

struct OptimiseOptions {
  int iterations = 100;
  double learning_rate = 0.05;
  // Stop early once ten iterations improve the total cost by less than this share.
  double tolerance = 1e-4;
  motion::ConstraintWeights weights{4, 1, 1, 4};
  // Frames over which a contact's weight eases in and out at each contact change
  // (faded_contacts of constraints.h); 0 switches at full weight. Synthesis fades (its contact
  // changes come from a path, not from the motion being decoded); repair keeps the input's own
  // changes at full weight.
  int contact_fade_frames = 0;
  // Return the step of least total cost instead of the last. Adam's first steps overshoot (a
  // fresh pass's cost doubles at its first step), and a pass that starts near its optimum, as
  // repair's second one, could stop ten steps on worse than it began. Repair sets it;
  // synthesis does not (its style term is not part of the reported costs).
  bool keep_best = false;
};
// The settings table of the constraint pass (settings.h): iterations, learning_rate, tolerance
// contact_fade_frames and weights {foot, floor, bone, trajectory}, with their ranges.
const settings::Schema<OptimiseOptions>& optimise_settings();

// A descent is diverging when its loss is not finite, or when it is above 1 and has grown past
// kMaxLossGrowth times its first value.
inline constexpr double kMaxLossGrowth = 1e3;
// Throws std::runtime_error "WHAT diverged at step STEP: ..." (with what to lower) when `loss`,
// the loss at `step` of a descent whose loss at step 0 was `first`, is diverging.
void check_descent(const std::string& what, int step, double first, double loss);

struct OptimiseResult {
  motion::ConstraintCosts before, after;  // mean over the windows
  int iterations = 0;
};

// The constraint costs (mean over windows) of hidden units h (windows x hidden x frames/2).
// `profile` is the motion's skeleton family (its contact joints and bones).
motion::ConstraintCosts costs_of(Workspace& ws, const motion::SkeletonProfile& profile,
                                 const nn::Tensor<float>& h,
                                 const std::vector<motion::ConstraintTargets>& targets,
                                 const std::vector<double>& bone_lengths,
                                 const motion::ConstraintWeights& weights);

// A further term of the objective: its value at h, its gradient accumulated into dh.
using HiddenTerm = std::function<double(const nn::Tensor<float>& h, nn::Tensor<float>& dh)>;

// Minimises the constraint costs of decode(h), the contact labels of `targets` faded over
// options.contact_fade_frames, (plus `extra` when given, e.g. synthesis's style
// loss, which is not part of the reported costs) over h with Adam (fresh moments), in place;
// with options.keep_best, h ends at the step of least total cost (result.after its costs).
// Throws std::runtime_error (check_descent) when the costs diverge.
OptimiseResult optimise_constraints(Workspace& ws, const motion::SkeletonProfile& profile,
                                    nn::Tensor<float>& h,
                                    const std::vector<motion::ConstraintTargets>& targets,
                                    const std::vector<double>& bone_lengths,
                                    const OptimiseOptions& options, const HiddenTerm& extra = {});

// Contact labels of the decoded motion of h (docs/design.md §3 point 6, the thresholds of
// `options`, at `fps`): a foot joint is planted at frame t when its world speed from t to t+1, in
// the local terms of the foot cost, and its height are below the thresholds. Replaces
// targets[b].contacts.
void relabel_contacts(Workspace& ws, const motion::SkeletonProfile& profile,
                      const nn::Tensor<float>& h, double fps, const motion::FeatureOptions& options,
                      std::vector<motion::ConstraintTargets>& targets);

// Decodes h and joins the segments of `set` back into its rows, cross-fading the overlaps.
motion::Features decode_blend(Workspace& ws, const nn::Tensor<float>& h, const Segments& set);

// World positions (metres) of the profile joints for rows + 1 frames: the features' rows
// integrated from the start yaw and reference point, and the last row repeated for the frame
// the features drop.
std::vector<motion::vec3> profile_world_positions(const motion::Features& features,
                                                  const motion::SkeletonProfile& profile,
                                                  double start_yaw, motion::vec3 start_reference);

}  // namespace strider::synth
