#pragma once
// motion-train's work: the autoencoder stage (the motion manifold) and the regressor stage
// (trajectory -> hidden units through the frozen decoder), from a JSON config, with a loss CSV,
// a checkpoint after every epoch and exact resumption.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "strider/common/settings.h"
#include "strider/motion/dataset.h"
#include "strider/nn/modules.h"

namespace strider::synth {

enum class TrainStage {
  autoencoder,  // the motion manifold
  regressor,    // trajectory -> hidden units through the frozen decoder
  classifier,   // style and content heads on the frozen encoder of a finished model (classify.h)
};
inline const char* to_string(TrainStage s) {
  return s == TrainStage::regressor    ? "regressor"
         : s == TrainStage::classifier ? "classifier"
                                       : "autoencoder";
}

// How the Adam step size moves over a run: held, or a half cosine from learning_rate at the first
// step to final_learning_rate at the last (epochs x mini-batches per epoch).
enum class LearningRateSchedule { constant, cosine };

// Which of a clip set's windows a stage trains and validates on: every window, or only those of
// the takes as recorded (label.proportions == 0; mirrored ones included), leaving out the varied
// copies of motion-prep's augmentation (prep.h).
enum class TrainWindows { all, as_recorded };

struct TrainConfig {
  TrainStage stage = TrainStage::autoencoder;
  std::string data;         // clips.bin from motion-prep
  std::string output;       // checkpoint written every epoch; <output>.csv holds the losses
  std::string autoencoder;  // regressor stage: the trained autoencoder checkpoint; classifier
                            // stage: the finished model whose encoder the heads read
  int hidden = 256, width = 25;
  int epochs = 40, batch = 32, threads = 2;
  double learning_rate = 1e-3, l1 = 0.01, dropout = 0.25, hidden_dropout = 0.25,
         validation_share = 0.1;
  LearningRateSchedule schedule = LearningRateSchedule::constant;
  double final_learning_rate = 0;  // the cosine schedule's last step size
  // Largest global L2 norm of the gradient (all trained parameters, L1 penalty included); a
  // larger gradient is scaled down to it before the Adam step. 0: no clipping.
  double clip_norm = 0;
  // The denoising objective (autoencoder stage): this share of the training windows reaches the
  // encoder corrupted by motion::corrupt_window with these settings (each window its own seed),
  // while the loss still compares the decoder's output with the clean window. 0: off.
  double corrupt_share = 0, corrupt_noise_degrees = 3, corrupt_spike_share = 0.02,
         corrupt_spike_degrees = 30;
  nn::Activation activation = nn::Activation::PReLU;
  nn::UnpoolMode unpool = nn::UnpoolMode::Repeat;
  // The regressor learns how a performer moves along a path; a varied copy with swung limbs
  // moves along the same path as no performer did, so that stage can leave the copies out.
  TrainWindows windows = TrainWindows::all;
  std::uint64_t seed = 1;
};

// The settings table of training (settings.h; configs/autoencoder.json and regressor.json are
// two settings of it). Relative paths are taken relative to the current directory. Its rules:
// data and output are given, and the regressor stage names its autoencoder.
const settings::Schema<TrainConfig>& train_settings();

// The autoencoder a training config describes for `channels` feature channels; with
// `inference`, dropout off (inference never drops).
nn::AutoencoderConfig autoencoder_config(const TrainConfig& config, int channels, bool inference);

// The Adam step size of step `step` (1-based) of a run of `total` steps under the config's
// schedule: learning_rate throughout (constant), or final + (learning_rate - final)
// (1 + cos(pi (step - 1) / (total - 1))) / 2 (cosine: learning_rate at the first step,
// final_learning_rate at the last).
double learning_rate_at(const TrainConfig& config, long long step, long long total);

struct EpochReport {
  int epoch = 0, epochs = 0;
  double train_loss = 0;
  // None without validation windows (validation_share 0, or a single take): never a loss of 0.
  std::optional<double> validation_loss;
  double seconds = 0;
  int steps = 0;                 // optimizer steps (mini-batches) of the epoch
  double allreduce_seconds = 0;  // of them summing gradients over the ranks (0 for one rank),
                                 // waiting for the slowest rank included
  double gradient_norm_median = 0, gradient_norm_max = 0;  // global L2 norms before clipping
  int clipped_steps = 0;                                   // steps whose gradient was scaled down
  double learning_rate = 0;                                // the step size of the epoch's last step
};

// The classifier stage reads the finished model `autoencoder` and writes it to `output` (which
// may be the same file) with the classifier (classify.h) trained on `data` with epochs, batch,
// learning_rate, l1 and seed of the config; its split is the model's own (the model's
// validation_share and seed), so the held-out takes are unseen by encoder and heads alike. Its
// networks and everything else in it stay as they are. It runs whole in one call (resume
// repeats it).
//
// The regressor stage writes the model file: the frozen autoencoder, the regressor, the
// normalisation stats, and, once the last epoch is done, the style bank ("style.<label>", the
// mean Gram matrix of the encoded training windows per style label, meta.styles), the gait
// model (gait.h) and the profile and rest skeleton of the clip set (meta.profile_definition,
// meta.skeleton), and the classifier with the settings of configs/classifier.json
// (ClassifierOptions{}).
// Trains (or, with `resume`, continues the run whose checkpoint is config.output) until
// config.epochs, or stops after `stop_after` epochs of this call when it is positive. Calls
// `on_batch(epoch, batch, batches, loss)` and `on_epoch(report)` from the calling thread.
// Throws std::runtime_error on a NaN or Inf loss, naming the epoch.
struct TrainSummary {
  int epochs_run = 0;              // epochs this call trained
  bool complete = false;           // the run has reached config.epochs
  bool has_gait = false;           // the finished model holds a gait model
  std::string gait_missing;        // why it has none (no stepping takes), when it has none
  std::string classifier_missing;  // why the finished model has no classifier, when it has none
};
//
// Resuming with a config that differs from the checkpoint's is refused, naming each differing
// key, except for the keys that cannot change the result so far (epochs, threads, output: a
// run may be extended, moved or given more threads) and those in `allow_changes`.
TrainSummary train(const TrainConfig& config, bool resume, int stop_after,
                   const std::function<void(int, int, int, double)>& on_batch,
                   const std::function<void(const EpochReport&)>& on_epoch,
                   const std::vector<std::string>& allow_changes = {});

// Refits what the finished model at config.output holds besides its networks (the style bank,
// the gait model, the classifier) from config.data with the model's own split, as the regressor
// stage's finish step does, and writes it back; the networks, their training state and the
// profile stay. For a changed clip set of the same takes (new labels, say) without retraining.
// Throws std::runtime_error when the output is not a finished model of the regressor stage.
TrainSummary refit_model(const TrainConfig& config);

// The keys of `config` whose values differ from `saved` (a checkpoint's meta.config), as
// "key: saved -> now" texts, leaving out epochs, threads, output and `allow_changes`.
std::vector<std::string> changed_settings(const TrainConfig& config, const nlohmann::json& saved,
                                          const std::vector<std::string>& allow_changes);

// The split motion-train uses: whole takes (all windows of a file, mirrored ones too) go to
// validation, a share of the takes chosen by the seed. Indices into clips.windows.
struct Split {
  std::vector<int> train, validation;
};
Split split_by_take(const motion::ClipSet& clips, double share, std::uint64_t seed);

// The windows of `split` that belong to takes as recorded (label.proportions == 0), in order; a
// window without a label counts as recorded.
Split as_recorded(const motion::ClipSet& clips, const Split& split);

}  // namespace strider::synth
