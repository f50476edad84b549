#include "strider/synth/eval.h"

#include <cmath>
#include <set>

#include "strider/motion/dataset.h"
#include "strider/nn/checkpoint.h"
#include "strider/nn/modules.h"
#include "strider/synth/model.h"
#include "strider/synth/train.h"

namespace strider::synth {

using namespace strider::nn;

namespace {

// Sum over real frames and the J profile joints of the distance between root-local positions
// (un-normalised, metres); adds the frame-joint count to `n`.
double position_error(const float* predicted, const motion::Window& truth,
                      const motion::Normalisation& stats, int joints, double& n) {
  const int W = truth.frames;
  double sum = 0;
  for (int t = 0; t < W; ++t) {
    if (truth.mask[std::size_t(t)] == 0) continue;
    for (int j = 1; j <= joints; ++j) {
      double d2 = 0;
      for (int k = 0; k < 3; ++k) {
        const int c = 3 * j + k;
        const double p = predicted[std::size_t(c) * W + t] * stats.std[std::size_t(c)] +
                         stats.mean[std::size_t(c)];
        const double q = truth.values[std::size_t(c) * W + t];  // un-normalised
        d2 += (p - q) * (p - q);
      }
      sum += std::sqrt(d2);
      n += 1;
    }
  }
  return sum;
}

}  // namespace

nlohmann::ordered_json evaluate_model(const std::string& model_path, const std::string& clips_path,
                                      bool all_takes) {
  const auto ck = Checkpoint::load(model_path);
  check_model_header(ck, model_path);
  const auto config = ck.meta.at("config");
  const motion::ClipSet clips = motion::load_clips(clips_path);
  const motion::Normalisation& stats = clips.stats;
  std::vector<int> idx;
  if (all_takes) {
    for (std::size_t i = 0; i < clips.windows.size(); ++i) idx.push_back(int(i));
  } else {
    idx = split_by_take(clips, config.at("validation_share").get<double>(),
                        config.at("seed").get<std::uint64_t>())
              .validation;
  }
  if (idx.empty())
    throw std::runtime_error(clips_path + ": no validation windows for this model's split");
  set_threads(config.value("threads", 2));
  const int C = clips.channels, W = clips.window, J = (C - 7) / 3 - 1;
  const AutoencoderConfig ac = inference_autoencoder_config(config, C);
  Autoencoder<float> ae(ac);
  ck.get_parameters(ae.parameters());
  const bool has_regressor = ck.has("reg.conv1.weight");
  RegressorConfig rc;
  rc.hidden = ac.hidden;
  // The regressor's last activation is ReLU as in the seed unless the model holds PReLU slopes.
  rc.activation = ck.has("reg.act.slope") ? Activation::PReLU : Activation::ReLU;
  Regressor<float> reg(rc);
  if (has_regressor) ck.get_parameters(reg.parameters());
  Rng rng(0);
  double ae_sum = 0, reg_sum = 0, mean_sum = 0, n = 0, n2 = 0, n3 = 0;
  Tensor<float> x(1, C, W), traj(1, 7, W);
  const std::vector<float> mean_pose(std::size_t(C) * W,
                                     0.f);  // the mean pose is 0 once normalised
  for (int i : idx) {
    const motion::Window& truth = clips.windows[std::size_t(i)];
    motion::Window normal = truth;
    normalise(normal, stats);
    std::copy(normal.values.begin(), normal.values.end(), x.data.begin());
    std::copy(normal.values.end() - 7 * W, normal.values.end(), traj.data.begin());
    const auto& y = ae.decode(ae.encode(x, false, rng), false, rng);
    ae_sum += position_error(y.data.data(), truth, stats, J, n);
    mean_sum += position_error(mean_pose.data(), truth, stats, J, n3);
    if (has_regressor) {
      const auto& z = ae.decode(reg.forward(traj, false, rng), false, rng);
      reg_sum += position_error(z.data.data(), truth, stats, J, n2);
    }
  }
  nlohmann::ordered_json r;
  r["model"] = model_path;
  r["clips"] = clips_path;
  r["windows"] = idx.size();
  r["takes"] = all_takes ? "all" : "validation";
  std::set<std::string> files;
  for (int i : idx) files.insert(clips.labels[std::size_t(i)].file);
  r["files"] = files;
  r["autoencoder_mpjpe_cm"] = 100 * ae_sum / n;
  if (has_regressor) r["regressor_mpjpe_cm"] = 100 * reg_sum / n2;
  r["mean_pose_mpjpe_cm"] = 100 * mean_sum / n3;
  if (has_regressor) r["regressor_to_mean_pose"] = (reg_sum / n2) / (mean_sum / n3);
  return r;
}

}  // namespace strider::synth
