#pragma once
// motion-eval's model metrics: MPJPE of root-local joint positions (cm) on the validation takes
// of a clip set, for the autoencoder's reconstruction, the regressor (from the 7 trajectory
// channels alone) and the mean-pose baseline; with a classifier, its record on the held-out
// takes ("classifier": takes, style_accuracy, content_accuracy, posture_baseline_style_accuracy).
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace strider::synth {

// What evaluate_model measures: MPJPE in cm of root-local joint positions over the real frames
// of the windows evaluated.
struct ModelEvaluation {
  std::string model, clips;         // the files, as given
  std::size_t windows = 0;          // windows evaluated
  bool all_takes = false;           // every window, not only the model's validation takes
  std::vector<std::string> files;   // the takes of those windows, sorted
  double autoencoder_mpjpe_cm = 0;  // the reconstruction decode(encode(x))
  // The same per profile point, named as the model's own skeleton names them (else its index).
  std::vector<std::pair<std::string, double>> autoencoder_mpjpe_by_point_cm;
  std::optional<double> regressor_mpjpe_cm;      // decode(regress(trajectory)); none without one
  double mean_pose_mpjpe_cm = 0;                 // the baseline: every frame the mean pose
  std::optional<double> regressor_to_mean_pose;  // the regressor's error over the baseline's
  // The classifier's record on the held-out takes as training measured it (the model file's
  // meta.classifier: takes, style_accuracy, content_accuracy, posture_baseline_style_accuracy).
  std::optional<nlohmann::ordered_json> classifier;
};

// motion-eval's JSON: {"model", "clips", "windows", "takes" ("all" or "validation"), "files",
// "autoencoder_mpjpe_cm", "autoencoder_mpjpe_by_point_cm" (point -> cm), "regressor_mpjpe_cm",
// "mean_pose_mpjpe_cm", "regressor_to_mean_pose", "classifier"}, in that order, the optional
// ones only when present.
nlohmann::ordered_json to_json(const ModelEvaluation& e);

// `model` is an autoencoder or model checkpoint written by motion-train (read by load_model,
// older profiles from `profiles_dir`); its config's seed and validation share pick the
// validation takes of `clips` (all takes if `all_takes`). Throws naming the file for a clip set
// whose channels differ from the model's, and for one without validation windows.
ModelEvaluation evaluate_model(const std::string& model, const std::string& clips,
                               const std::string& profiles_dir, bool all_takes = false);

}  // namespace strider::synth
