#pragma once
// motion-eval's model metrics: MPJPE of root-local joint positions (cm) on the validation takes
// of a clip set, for the autoencoder's reconstruction, the regressor (from the 7 trajectory
// channels alone) and the mean-pose baseline.
#include <string>

#include <nlohmann/json.hpp>

namespace strider::synth {

// `model` is an autoencoder or model checkpoint written by motion-train; its config's seed and
// validation share pick the validation takes of `clips` (all takes if `all_takes`).
nlohmann::ordered_json evaluate_model(const std::string& model, const std::string& clips,
                                      bool all_takes = false);

}  // namespace strider::synth
