#pragma once
// The gait model (docs/design.md §6): how the training takes step against their speed, so that a
// path drawn in a file (speeds only) gets foot contacts like those of real motion.
//
// Per training window: speed = mean horizontal root speed (m/s); cadence = gait cycles per
// second of one foot (contact onsets of an ankle per second, both feet averaged); the share of
// frames each ankle and toe is planted (duty); and the toe's lag behind the ankle as a share of
// the cycle. Windows are grouped into speed bins and each bin keeps the means. Per style label and
// content kind (content_kind of the window's label) the model also keeps the typical speed and
// cadence, so that a named style walks at its own pace (docs/design.md §6).
#include <map>
#include <string>
#include <vector>

#include "strider/common/tensor_file.h"
#include "strider/motion/dataset.h"

namespace strider::motion {

struct GaitBin {
  double speed = 0;       // m/s, the mean speed of the bin's windows
  double cadence = 0;     // cycles per second of one foot
  double duty_ankle = 0;  // share of the cycle an ankle is planted
  double duty_toe = 0;    // share of the cycle a toe is planted
  double toe_lag = 0;     // toe onset after ankle onset, share of the cycle
  int windows = 0;
};

// The typical gait of one style and content kind: means over its stepping windows.
struct StyleGait {
  double speed = 0;    // m/s
  double cadence = 0;  // cycles per second of one foot
  int windows = 0;
};

// The content kind of a content label: the label up to its first '-' ("walk-turn-left" ->
// "walk", "run" -> "run"); "" for "".
std::string content_kind(const std::string& content);

struct GaitModel {
  std::vector<GaitBin> bins;     // increasing speed
  double standing_speed = 0.15;  // m/s: slower than this, both feet stay planted
  // style label -> content kind -> typical gait; empty in models written before it existed.
  std::map<std::string, std::map<std::string, StyleGait>> styles;
  // The bin values at `speed`, interpolated linearly between bins and clamped at both ends.
  // Throws std::logic_error for a model without bins.
  GaitBin at(double speed) const;
};

// Fits the model on `windows` of `clips` (un-normalised, as load_clips returns them): bins of
// `bin_width` m/s that hold at least `min_windows` windows (every bin if none does), and the
// typical gait per labelled style and content kind (windows without a style label count only
// for the bins). Throws
// std::runtime_error if no window steps at more than standing speed.
GaitModel fit_gait(const motion::ClipSet& clips, const std::vector<int>& windows,
                   double bin_width = 0.25, int min_windows = 5);

// Foot contacts for a root moving at speed[t] m/s at `fps`: frames x 4 values (left ankle,
// left toe, right ankle, right toe; 0 or 1). The left foot's phase starts at 0 (just planted),
// the right foot's half a cycle later; a standing root plants both feet and holds the phase.
// The cadence of the bins is multiplied by `cadence_scale` (> 0; a style's own cadence against
// the bins' at its speed, see style_cadence_scale).
std::vector<double> gait_contacts(const GaitModel& gait, const std::vector<double>& speed,
                                  double fps, double cadence_scale = 1.0);

// The cadence of `style`'s `kind` over the bins' cadence at its typical speed: 1 when the model
// holds no such entry.
double style_cadence_scale(const GaitModel& gait, const std::string& style,
                           const std::string& kind);

// Stores the model as tensor "gait" [bins, 6] (speed, cadence, duty_ankle, duty_toe, toe_lag,
// windows) and meta.gait (with meta.gait.styles {style: {kind: {speed_m_s, cadence_hz,
// windows}}}); reads it back. get_gait throws TensorFileError if missing or bad.
void put_gait(TensorFile& file, const GaitModel& gait);
GaitModel get_gait(const TensorFile& file);

}  // namespace strider::motion
