#pragma once
// What motion-eval does once its command line is parsed: one of its three measurements (a take
// alone or against a reference, a model on a clip set, the model's classifier on takes). The
// tool keeps only its options.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace strider::synth {

// motion-eval's command line after parsing; empty text is "not given".
struct EvalRequest {
  std::string take, reference;               // BVH takes ('-' for stdin)
  std::string skeleton, reference_skeleton;  // their profiles (NAME or FILE.json), "": detected
  std::string model, clips;                  // a checkpoint and a clip set
  bool all_takes = false;                    // every window, not only the validation takes
  std::vector<std::string> classify;         // BVH takes for the model's classifier
  std::string posture;                       // with classify: the posture-only baseline's style
  std::string profiles_dir;                  // configs/skeletons
};

// The JSON motion-eval prints: classify_files for `classify` (with `model` alone), to_json of
// evaluate_model for `model` and `clips`, else to_json of motion_measures of `take`, or of
// compare_motion against `reference`. Throws strider::UsageError for inputs that do not make one
// of these (naming what goes together), and what the measurement throws.
nlohmann::ordered_json eval_command(const EvalRequest& request);

}  // namespace strider::synth
