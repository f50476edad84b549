#pragma once
// The training settings a model is made with and records in its file (meta.config), and the
// split of a clip set's takes they define. Read by training (train.h) and, to rebuild the
// networks and the held-out takes, by everything that loads a model (model.h).
#include <cstdint>
#include <string>
#include <vector>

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
// copies of motion-prep's augmentation (augment.h).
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
