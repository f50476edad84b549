#pragma once
// motion-train's work: the autoencoder stage (the motion manifold) and the regressor stage
// (trajectory -> hidden units through the frozen decoder), from a JSON config, with a loss CSV,
// a checkpoint after every epoch and exact resumption.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "strider/motion/dataset.h"
#include "strider/nn/modules.h"
#include "strider/synth/train_config.h"

namespace strider::synth {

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

}  // namespace strider::synth
