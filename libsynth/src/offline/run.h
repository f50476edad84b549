#pragma once
// The training loop's own state, shared by its two files: train.cpp (the epochs, checkpoints and
// resumption) and finish.cpp (what a finished model gets besides its networks, the classifier
// stage and the refit). Private to libsynth/src/offline.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "strider/common/parallel.h"
#include "strider/motion/dataset.h"
#include "strider/nn/adam.h"
#include "strider/nn/checkpoint.h"
#include "strider/nn/modules.h"
#include "strider/synth/model.h"
#include "strider/synth/train.h"

namespace strider::synth {

using namespace strider::nn;

struct Batch {
  Tensor<float> x, traj;
  std::vector<float> mask;
  Tensor<float> corrupted;  // the encoder's input under the denoising objective
};

// Fills `batch` with windows idx[from .. from + count) of `clips`: features, trajectory channels
// and mask.
void fill_batch(const motion::ClipSet& clips, const std::vector<int>& idx, std::size_t from,
                std::size_t count, Batch& b);

// One training run: the data, the networks being trained, the optimiser and the draws.
//
// Under mpirun every rank holds the whole run (data, weights, Adam state, generator) and they stay
// equal: each rank takes its contiguous part of every mini-batch (the same mini-batches as one
// process), the gradients of all parameters are summed over the ranks in one flat buffer, and
// every rank takes the same Adam step. Rank 0 alone writes files.
struct Run {
  const TrainConfig& config;
  int rank = parallel::rank(), ranks = parallel::size();
  std::vector<float> flat;       // every parameter's gradient, then this rank's loss: one allreduce
  double allreduce_seconds = 0;  // in this epoch
  std::vector<double> gradient_norms;  // of this epoch's steps, before clipping
  int clipped_steps = 0;               // in this epoch
  motion::ClipSet clips;               // normalised windows
  Split split;
  bool regressor_stage;
  Rng rng;
  Autoencoder<float> ae;
  Regressor<float> reg;
  std::vector<Parameter<float>*> params;  // the parameters being trained
  Adam<float> adam;
  long long step = 0;  // Adam steps taken
  int epoch = 0;       // epochs done
  nlohmann::ordered_json history = nlohmann::ordered_json::array();
  Batch batch;
  Tensor<float> dy, dh;

  explicit Run(const TrainConfig& c)
      : config(c),
        clips(motion::load_clips(c.data)),
        regressor_stage(c.stage == TrainStage::regressor),
        rng(c.seed),
        ae(autoencoder_config(c, clips.channels, false)),
        reg([&] {
          RegressorConfig rc;
          rc.hidden = c.hidden;
          return rc;
        }()),
        adam(AdamOptions{c.learning_rate, 0.9, 0.999, 1e-8}) {
    if (regressor_stage) {
      const auto ck = Checkpoint::load(c.autoencoder);
      ck.get_parameters(ae.parameters());
      ae.set_frozen(true);
      reg.init(rng);
      // The windows are read as the autoencoder read its own (and the model is written with
      // those statistics): a clip set prepared apart has others.
      clips.stats = checkpoint_stats(ck, clips.channels, c.autoencoder);
    } else {
      ae.init(rng);
    }
    for (auto& w : clips.windows) normalise(w, clips.stats);
    split = split_by_take(clips, c.validation_share, c.seed);
    if (c.windows == TrainWindows::as_recorded) split = as_recorded(clips, split);
    if (split.train.empty()) throw std::runtime_error(c.data + ": no training windows");
    params = regressor_stage ? reg.parameters() : ae.parameters();
  }

  // The hidden units of the batch: the regressor's from the trajectory, or the encoder's (of
  // `input`: the batch, or its corrupted copy).
  const Tensor<float>& hidden_of(bool train, const Tensor<float>* input = nullptr) {
    return regressor_stage ? reg.forward(batch.traj, train, rng)
                           : ae.encode(input ? *input : batch.x, train, rng);
  }
};

// Restores the run's weights, Adam state, draws and history from its checkpoint
// (config.output). Throws std::runtime_error when the checkpoint is of another stage or its
// config differs (changed_settings) in a key outside `allow_changes`.
void resume_from_checkpoint(Run& run, const std::vector<std::string>& allow_changes);

// What a model file holds for inference, as training produces it.
struct ModelParts {
  const TrainConfig* config = nullptr;
  const motion::ClipSet* clips = nullptr;  // profile, fps, window, channels, stats, skeleton
  nn::Autoencoder<float>* autoencoder = nullptr;
  nn::Regressor<float>* regressor = nullptr;  // null for the autoencoder stage
};
// A checkpoint with the model's header (model_format, kind, stage, config, profile, fps,
// window, channels) and tensors (stats, networks): what load_model reads. Training adds its own
// state (epoch, history, optimiser, RNG) before saving it.
nn::Checkpoint model_checkpoint(const ModelParts& parts);

// What synthesis needs besides the networks, added once to a finished model: the style bank,
// the gait model, the profile and rest skeleton. Resuming a finished run adds whatever a model
// written by an older build lacks (an older style bank or gait model is fitted again whole:
// the same windows give the same entries), leaving the networks as they are. Adds them to `ck`
// and returns whether it added anything; the caller saves.
//
// The style bank and the gait model are statistics of performances, so they are fitted on the
// takes as recorded: a varied copy's swung limbs and changed speed are no style's and would blur
// each style's statistics and cadence. The classifier reads every window of the model's split
// (as the classifier stage does), whichever windows the stage trained on: the copies'
// proportions and places teach it to name a style on any skeleton.
bool finish_model(Run& run, Checkpoint& ck, TrainSummary& summary);

// The classifier stage: the heads trained on the finished model's frozen encoder, added to it.
TrainSummary train_classifier_stage(const TrainConfig& config);

}  // namespace strider::synth
