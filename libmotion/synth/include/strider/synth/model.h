#pragma once
// A trained model file (motion-train's regressor stage, or an autoencoder checkpoint) loaded
// for inference: the networks without dropout, the normalisation, the skeleton profile and
// rest skeleton, the style bank and the gait model.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "strider/common/tensor_file.h"
#include "strider/motion/dataset.h"
#include "strider/nn/modules.h"
#include "strider/synth/gait.h"

namespace strider::synth {

struct Model {
  std::string source;  // the file
  nlohmann::ordered_json meta;
  nn::Autoencoder<float> autoencoder;
  std::optional<nn::Regressor<float>> regressor;  // absent in an autoencoder checkpoint
  motion::Normalisation stats;
  motion::SkeletonProfile profile;
  std::string skeleton;  // BVH text of the training skeleton (one frame); empty in older models
  double fps = 60;
  int window = 240, channels = 0;
  std::map<std::string, std::vector<float>> styles;  // hidden x hidden mean Gram per style label
  std::optional<GaitModel> gait;
  int hidden() const { return autoencoder.config().hidden; }

  explicit Model(const nn::AutoencoderConfig& config) : autoencoder(config) {}
};

// The autoencoder configuration a training config (as stored in a checkpoint's meta.config)
// describes, for `channels` channels, with dropout off: inference never drops.
nn::AutoencoderConfig inference_autoencoder_config(const nlohmann::ordered_json& train_config,
                                                   int channels);

// Checks a model file's header before anything is built from it: channels, window and fps in
// range (the clip-set limits of dataset.h), config.hidden and config.width within
// nn::kMaxLayerSize, every tensor the header implies present with the shape it implies (names
// and shapes: autoencoder, regressor if present, statistics, styles) and every value finite.
// Throws TensorFileError "PATH: ..." for the first problem found.
void check_model_header(const TensorFile& file, const std::string& path);

// Loads `path` (checked by check_model_header first). A model written before profiles were stored
// gets its profile by name from `profiles_dir` (configs/skeletons). Throws TensorFileError naming
// the file for a damaged or foreign file, std::runtime_error for a missing part.
std::unique_ptr<Model> load_model(const std::string& path, const std::string& profiles_dir);

// The profile to see `doc` through: `name_or_file` if given (a name in `profiles_dir` or a
// .json file), else the model's own profile if the take fits it, else the first profile in
// `profiles_dir` that fits (throws std::runtime_error listing what each lacks).
motion::SkeletonProfile profile_for_take(const Model& model, const motion::BvhDocument& doc,
                                         const std::string& source, const std::string& name_or_file,
                                         const std::string& profiles_dir);

}  // namespace strider::synth
