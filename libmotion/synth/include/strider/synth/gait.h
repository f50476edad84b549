#pragma once
// The gait model (docs/design.md §6): how the training takes step against their speed, so that a
// path drawn in a file (speeds only) gets foot contacts like those of real motion.
//
// Per training window: speed = mean horizontal root speed (m/s); cadence = gait cycles per
// second of one foot (contact onsets of an ankle per second, both feet averaged); the share of
// frames each ankle and toe is planted (duty); and the toe's lag behind the ankle as a share of
// the cycle. Windows are grouped into speed bins and each bin keeps the means.
#include <string>
#include <vector>

#include "strider/common/tensor_file.h"
#include "strider/motion/dataset.h"

namespace strider::synth {

struct GaitBin {
  double speed = 0;       // m/s, the mean speed of the bin's windows
  double cadence = 0;     // cycles per second of one foot
  double duty_ankle = 0;  // share of the cycle an ankle is planted
  double duty_toe = 0;    // share of the cycle a toe is planted
  double toe_lag = 0;     // toe onset after ankle onset, share of the cycle
  int windows = 0;
};

struct GaitModel {
  std::vector<GaitBin> bins;     // increasing speed
  double standing_speed = 0.15;  // m/s: slower than this, both feet stay planted
  // The bin values at `speed`, interpolated linearly between bins and clamped at both ends.
  // Throws std::logic_error for a model without bins.
  GaitBin at(double speed) const;
};

// Fits the model on `windows` of `clips` (un-normalised, as load_clips returns them): bins of
// `bin_width` m/s that hold at least `min_windows` windows (every bin if none does). Throws
// std::runtime_error if no window steps at more than standing speed.
GaitModel fit_gait(const motion::ClipSet& clips, const std::vector<int>& windows,
                   double bin_width = 0.25, int min_windows = 5);

// Foot contacts for a root moving at speed[t] m/s at `fps`: frames x 4 values (left ankle,
// left toe, right ankle, right toe; 0 or 1). The left foot's phase starts at 0 (just planted),
// the right foot's half a cycle later; a standing root plants both feet and holds the phase.
std::vector<double> gait_contacts(const GaitModel& gait, const std::vector<double>& speed,
                                  double fps);

// Stores the model as tensor "gait" [bins, 6] (speed, cadence, duty_ankle, duty_toe, toe_lag,
// windows) and meta.gait; reads it back. get_gait throws TensorFileError if missing or bad.
void put_gait(TensorFile& file, const GaitModel& gait);
GaitModel get_gait(const TensorFile& file);

}  // namespace strider::synth
