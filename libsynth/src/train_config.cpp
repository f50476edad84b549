#include "strider/synth/train_config.h"

#include <cmath>
#include <set>

#include "strider/nn/rng.h"

namespace strider::synth {

using namespace strider::nn;

const settings::Schema<TrainConfig>& train_settings() {
  static const auto schema = [] {
    settings::Schema<TrainConfig> s("the training config");
    s.choice("stage", &TrainConfig::stage,
             {{"autoencoder", TrainStage::autoencoder},
              {"regressor", TrainStage::regressor},
              {"classifier", TrainStage::classifier}},
             "What to train: the manifold, the regressor through its frozen decoder, or the "
             "style and content classifier of a finished model")
        .text("data", &TrainConfig::data, "Clip set from motion-prep")
        .text("output", &TrainConfig::output,
              "Checkpoint written every epoch (OUTPUT.csv holds the losses)")
        .text("autoencoder", &TrainConfig::autoencoder,
              "Regressor stage: the trained autoencoder checkpoint; classifier stage: the "
              "finished model")
        .integer("hidden", &TrainConfig::hidden, 1, 4096, "Hidden units of the manifold")
        .integer("width", &TrainConfig::width, 1, 255, "Convolution width (frames)")
        .integer("epochs", &TrainConfig::epochs, 1, 100000, "Epochs to train")
        .integer("batch", &TrainConfig::batch, 1, 65536, "Windows per mini-batch")
        .integer("threads", &TrainConfig::threads, 1, 1024,
                 "Threads (of each rank, under mpirun: ranks x threads fill a node)")
        .number("learning_rate", &TrainConfig::learning_rate, 1e-9, 10, "Adam step size")
        .choice("schedule", &TrainConfig::schedule,
                {{"constant", LearningRateSchedule::constant},
                 {"cosine", LearningRateSchedule::cosine}},
                "Step size over the run: held at learning_rate, or a half cosine from "
                "learning_rate down to final_learning_rate at the last step")
        .number("final_learning_rate", &TrainConfig::final_learning_rate, 0, 10,
                "The cosine schedule's step size at the last step")
        .number("clip_norm", &TrainConfig::clip_norm, 0, 1e9,
                "Largest global L2 norm of the gradient; a larger one is scaled down to it "
                "(0: no clipping). Keeps a rare extreme window from throwing the weights off")
        .number("l1", &TrainConfig::l1, 0, 100, "Weight of the mean absolute weight")
        .number("dropout", &TrainConfig::dropout, 0, 0.95,
                "Dropout rate while training: the encoder's input (and the regressor's layers)")
        .number("hidden_dropout", &TrainConfig::hidden_dropout, 0, 0.95,
                "Dropout rate while training on the decoder's unpooled hidden units")
        .number("corrupt_share", &TrainConfig::corrupt_share, 0, 1,
                "Denoising objective: the share of training windows the encoder sees corrupted "
                "as bvh-edit --corrupt corrupts a take (the loss still compares with the clean "
                "window; 0: off)")
        .number("corrupt_noise_deg", &TrainConfig::corrupt_noise_degrees, 0, 180,
                "The corrupted windows' rotation noise: sigma of each joint's Euler angles (deg)")
        .number("corrupt_spike_share", &TrainConfig::corrupt_spike_share, 0, 1,
                "The share of a corrupted window's frames in which one joint spikes")
        .number("corrupt_spike_deg", &TrainConfig::corrupt_spike_degrees, 0, 180,
                "The spike on each of that joint's Euler angles (deg, sign drawn)")
        .number("validation_share", &TrainConfig::validation_share, 0, 0.9,
                "Share of the takes held out for validation")
        .choice("activation", &TrainConfig::activation,
                {{"relu", Activation::ReLU}, {"prelu", Activation::PReLU}},
                "Activation after the encoder's pooling")
        .choice("unpool", &TrainConfig::unpool,
                {{"repeat", UnpoolMode::Repeat}, {"random", UnpoolMode::RandomSlot}},
                "Unpooling in the decoder")
        .choice("windows", &TrainConfig::windows,
                {{"all", TrainWindows::all}, {"as_recorded", TrainWindows::as_recorded}},
                "Windows to train and validate on: all, or those of the takes as recorded "
                "(without motion-prep's varied copies)")
        .integer("seed", &TrainConfig::seed, 0, 18446744073709551615.0,
                 "Seed of initialisation, batches, dropout and the validation split")
        .rule([](const TrainConfig& c, const std::string& where) {
          if (c.data.empty() || c.output.empty())
            throw settings::SettingsError(where + ": \"data\" and \"output\" are required");
          if (c.stage == TrainStage::regressor && c.autoencoder.empty())
            throw settings::SettingsError(where + ": the regressor stage needs \"autoencoder\"");
          if (c.stage == TrainStage::classifier && c.autoencoder.empty())
            throw settings::SettingsError(where +
                                          ": the classifier stage needs \"autoencoder\" (the "
                                          "finished model)");
        });
    return s;
  }();
  return schema;
}

AutoencoderConfig autoencoder_config(const TrainConfig& c, int channels, bool inference) {
  return {channels,
          c.hidden,
          c.width,
          inference ? 0.0 : c.dropout,
          inference ? 0.0 : c.hidden_dropout,
          c.activation,
          c.unpool};
}

Split split_by_take(const motion::ClipSet& clips, double share, std::uint64_t seed) {
  std::set<std::string> names;
  for (const auto& l : clips.labels) names.insert(l.file);
  std::vector<std::string> takes(names.begin(), names.end());
  Rng rng(seed ^ 0x5eed5911ULL);  // its own stream: the split does not move with the training draws
  shuffle(takes, rng);
  std::size_t n_valid = std::size_t(std::ceil(share * double(takes.size())));
  if (takes.size() < 2) n_valid = 0;
  const std::set<std::string> valid(takes.begin(), takes.begin() + std::ptrdiff_t(n_valid));
  Split split;
  for (std::size_t i = 0; i < clips.labels.size(); ++i)
    (valid.count(clips.labels[i].file) ? split.validation : split.train).push_back(int(i));
  return split;
}

Split as_recorded(const motion::ClipSet& clips, const Split& split) {
  auto recorded = [&](const std::vector<int>& windows) {
    std::vector<int> out;
    for (int i : windows)
      if (std::size_t(i) >= clips.labels.size() || clips.labels[std::size_t(i)].proportions == 0)
        out.push_back(i);
    return out;
  };
  return {recorded(split.train), recorded(split.validation)};
}

}  // namespace strider::synth
