#pragma once
// motion-eval's model metrics: MPJPE of root-local joint positions (cm) on the validation takes
// of a clip set, for the autoencoder's reconstruction, the regressor (from the 7 trajectory
// channels alone) and the mean-pose baseline; with a classifier, its record on the held-out
// takes ("classifier": takes, style_accuracy, content_accuracy, posture_baseline_style_accuracy).
#include <string>

#include <nlohmann/json.hpp>

namespace strider::synth {

// `model` is an autoencoder or model checkpoint written by motion-train (read by load_model,
// older profiles from `profiles_dir`); its config's seed and validation share pick the
// validation takes of `clips` (all takes if `all_takes`). Throws naming the file for a clip set
// whose channels differ from the model's.
nlohmann::ordered_json evaluate_model(const std::string& model, const std::string& clips,
                                      const std::string& profiles_dir, bool all_takes = false);

}  // namespace strider::synth
