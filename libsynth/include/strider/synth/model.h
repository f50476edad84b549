#pragma once
// A trained model file (motion-train's regressor stage, or an autoencoder checkpoint), split as
// inference uses it: the immutable Model (weights, normalisation, skeleton profile and rest
// skeleton, style bank, gait model) and a per-use Workspace (the networks' activations, scratch
// and polyphase cache). One Model can serve several threads, each with its own Workspace.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "strider/common/tensor_file.h"
#include "strider/motion/dataset.h"
#include "strider/motion/gait.h"
#include "strider/nn/checkpoint.h"
#include "strider/nn/modules.h"
#include "strider/synth/classify.h"

namespace strider::synth {

// The model file format this build writes (meta.model_format); it reads this and older ones.
// 1: no meta.model_format (the first models); 2: meta.model_format, config as train_settings.
inline constexpr int kModelFormat = 2;

// The few training settings (train_config.h) that uses of a model read back from it.
struct ModelConfig {
  double validation_share = 0.1;  // share of the takes its training held out (split_by_take)
  std::uint64_t seed = 1;         // the seed of that split
  int threads = 2;                // the threads it was trained on: evaluation's default
};

struct Model {
  std::string source;  // the file
  nlohmann::ordered_json meta;
  ModelConfig config;  // from the training settings it was made with (meta.config)
  // The trained networks, with dropout off. They hold the weights; they are run through a
  // Workspace, never directly.
  nn::Autoencoder<float> autoencoder;
  std::optional<nn::Regressor<float>> regressor;  // absent in an autoencoder checkpoint
  motion::Normalisation stats;
  motion::SkeletonProfile profile;
  std::string skeleton;  // BVH text of the training skeleton (one frame); empty in older models
  double fps = 60;       // frames per second of the features
  // m: the leg length bodies are scaled to in the features (SkeletonProfile::body_scale); 0 in
  // models trained before bodies were scaled (bodies as they are).
  double canonical_leg_length_m = 0;
  int window = 240, channels = 0;
  std::map<std::string, std::vector<float>> styles;  // hidden x hidden mean Gram per style label
  // The same per style label and content kind (walk, run, ...); empty in older models.
  std::map<std::string, std::map<std::string, std::vector<float>>> style_kinds;
  std::optional<motion::GaitModel> gait;
  std::optional<Classifier> classifier;  // style and content heads (classify.h), if trained
  int hidden() const { return autoencoder.config().hidden; }

  explicit Model(const nn::AutoencoderConfig& networks) : autoencoder(networks) {}
};

// The per-use state of running a Model's networks: its own copy of them, whose activations,
// gradient scratch and polyphase weights change with every call. A tensor returned by one of
// its networks (encode, decode, forward) lives until that network's next call.
struct Workspace {
  const Model& model;
  nn::Autoencoder<float> autoencoder;
  std::optional<nn::Regressor<float>> regressor;
  explicit Workspace(const Model& m)
      : model(m), autoencoder(m.autoencoder), regressor(m.regressor) {}
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;
};

// Checks a model file's header before anything is built from it: channels, window and fps in
// range (the clip-set limits of dataset.h), config.hidden and config.width within
// nn::kMaxLayerSize, every tensor the header implies present with the shape it implies (names
// and shapes: autoencoder, regressor if present, statistics, styles) and every value finite.
// Throws TensorFileError "PATH: ..." for the first problem found.
void check_model_header(const TensorFile& file, const std::string& path);

// Loads `path` (checked by check_model_header first). A model written before profiles were stored
// gets its profile by name from `profiles_dir` (configs/skeletons). Throws TensorFileError naming
// the file for a damaged or foreign file or one from a newer build (model_format above
// kModelFormat), std::runtime_error for a missing part.
std::unique_ptr<Model> load_model(const std::string& path, const std::string& profiles_dir);

// The normalisation a checkpoint's networks were trained with (its training clips' stats.mean
// and stats.std), which every later stage and every use reads its windows through. Throws
// std::runtime_error naming `path` if the checkpoint's channels are not `channels`.
motion::Normalisation checkpoint_stats(const nn::Checkpoint& ck, int channels,
                                       const std::string& path);

// The profile to see `doc` through (motion::profile_for_doc): `name_or_file` if given (a
// profile name in `profiles_dir`, a profile file or a humanoid mapping file), else the model's
// own profile if the take has its joints, else a profile of `profiles_dir` that fits, else the
// take's humanoid mapping; scaled to the model's canonical leg length. Throws
// std::runtime_error naming `source` with why each way failed.
motion::SkeletonProfile profile_for_take(const Model& model, const motion::BvhDocument& doc,
                                         const std::string& source, const std::string& name_or_file,
                                         const std::string& profiles_dir);

}  // namespace strider::synth
