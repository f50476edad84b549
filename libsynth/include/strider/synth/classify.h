#pragma once
// A style and content classifier on the frozen encoder (docs/design.md §13: style and content
// accuracy as Aberman et al. 2020 and Motion Puzzle report them).
//
// A window's descriptor is the mean and the standard deviation over its real hidden frames of
// each of the encoder's hidden units (2 x hidden numbers), standardised by the training windows'
// mean and std. Two softmax heads read it: one over the style labels, one over the content kinds
// (gait.h's content_kind: walk, run, ...). They are trained with Adam on the cross-entropy plus
// l1 * mean |W| over the model's training windows; the model's validation takes (whole takes, as
// motion-train splits them) are held out and measured. A take is classified by the mean of its
// 240-frame windows' probabilities (stride half a window).
//
// The posture-only baseline: the take's joint positions replaced on every frame by a style's
// mean posture (the mean of the position channels over that style's training windows), its root
// motion and contacts kept. A classifier that names the style of such a take keys on posture
// alone.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "strider/common/tensor_file.h"
#include "strider/motion/dataset.h"
#include "strider/nn/modules.h"

namespace strider::synth {

struct Workspace;
struct Split;

struct Classifier {
  std::vector<std::string> styles, contents;            // the labels of the two heads
  int descriptor = 0;                                   // 2 x hidden
  std::vector<double> descriptor_mean, descriptor_std;  // descriptor entries
  std::vector<double> style_weight, style_bias;         // styles x descriptor, styles
  std::vector<double> content_weight, content_bias;     // contents x descriptor, contents
  std::vector<double> posture;        // styles x channels (un-normalised features)
  nlohmann::ordered_json validation;  // accuracies on the held-out takes (meta.classifier)
};

// The training settings of the classifier (configs/classifier.json gives the same values).
struct ClassifierOptions {
  int epochs = 150;
  int batch = 256;
  double learning_rate = 0.01;
  double l1 = 0.001;
  std::uint64_t seed = 1;
};

// Trains both heads on the labelled windows of `split.train` of `clips` (normalised windows;
// windows without a style or content label are skipped) and measures them on the takes of
// `split.validation`: validation {takes, style_accuracy, content_accuracy,
// posture_baseline_style_accuracy (each non-normal style's posture pasted on every held-out
// take, the share classified as that style), windows}. Throws std::runtime_error when fewer than
// two style labels have training windows.
Classifier train_classifier(nn::Autoencoder<float>& encoder, const motion::ClipSet& clips,
                            const Split& split, const ClassifierOptions& options);

// Stores it as tensors "classifier.*" and meta.classifier; reads it back (std::nullopt when the
// file holds none). get_classifier throws TensorFileError for a damaged one.
void put_classifier(TensorFile& file, const Classifier& classifier);
std::optional<Classifier> get_classifier(const TensorFile& file, int hidden, int channels);

// The probabilities of one take (features at the model's rate, un-normalised) per style and per
// content kind, and the most probable of each.
struct TakeClass {
  std::map<std::string, double> style, content;
  std::string best_style, best_content;
};
// With `posture_style` non-empty, the posture-only baseline of the take in that style. Throws
// std::runtime_error when the model holds no classifier or does not know `posture_style`.
TakeClass classify_features(Workspace& ws, motion::Features features,
                            const std::string& posture_style = "");

// motion-eval --classify: every file classified (each seen through its detected profile), as
// {"model", "posture_style"?, "takes": [{"file", "style", "style_probabilities", "content",
// "content_probabilities"}]}. Throws std::runtime_error naming a file that fails.
nlohmann::ordered_json classify_files(const std::string& model_path,
                                      const std::vector<std::string>& files,
                                      const std::string& posture_style,
                                      const std::string& profiles_dir);

}  // namespace strider::synth
