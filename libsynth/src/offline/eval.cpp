#include "strider/synth/eval.h"

#include <cmath>
#include <set>

#include "strider/motion/dataset.h"
#include "strider/nn/checkpoint.h"
#include "strider/nn/modules.h"
#include "strider/synth/model.h"
#include "strider/synth/train_config.h"

namespace strider::synth {

using namespace strider::nn;

namespace {

// Sum over real frames and the J profile joints of the distance between root-local positions
// (un-normalised, metres); adds the frame-joint count to `n` and, given `by_point` (J sums),
// each point's distances to its own sum.
double position_error(const float* predicted, const motion::Window& truth,
                      const motion::Normalisation& stats, const motion::FeatureLayout& layout,
                      double& n, std::vector<double>* by_point = nullptr) {
  const int W = truth.frames;
  double sum = 0;
  for (int t = 0; t < W; ++t) {
    if (truth.mask[std::size_t(t)] == 0) continue;
    for (int j = 0; j < layout.joints; ++j) {
      double d2 = 0;
      for (int k = 0; k < 3; ++k) {
        const int c = layout.position(j) + k;
        const double p = predicted[std::size_t(c) * W + t] * stats.std[std::size_t(c)] +
                         stats.mean[std::size_t(c)];
        const double q = truth.values[std::size_t(c) * W + t];  // un-normalised
        d2 += (p - q) * (p - q);
      }
      sum += std::sqrt(d2);
      if (by_point) (*by_point)[std::size_t(j)] += std::sqrt(d2);
      n += 1;
    }
  }
  return sum;
}

}  // namespace

nlohmann::ordered_json to_json(const ModelEvaluation& e) {
  nlohmann::ordered_json r;
  r["model"] = e.model;
  r["clips"] = e.clips;
  r["windows"] = e.windows;
  r["takes"] = e.all_takes ? "all" : "validation";
  r["files"] = e.files;
  r["autoencoder_mpjpe_cm"] = e.autoencoder_mpjpe_cm;
  auto& points = r["autoencoder_mpjpe_by_point_cm"] = nlohmann::ordered_json::object();
  for (const auto& [point, cm] : e.autoencoder_mpjpe_by_point_cm) points[point] = cm;
  if (e.regressor_mpjpe_cm) r["regressor_mpjpe_cm"] = *e.regressor_mpjpe_cm;
  r["mean_pose_mpjpe_cm"] = e.mean_pose_mpjpe_cm;
  if (e.regressor_to_mean_pose) r["regressor_to_mean_pose"] = *e.regressor_to_mean_pose;
  if (e.classifier) r["classifier"] = *e.classifier;
  return r;
}

ModelEvaluation evaluate_model(const std::string& model_path, const std::string& clips_path,
                               const std::string& profiles_dir, bool all_takes) {
  const auto model = load_model(model_path, profiles_dir);
  const motion::ClipSet clips = motion::load_clips(clips_path);
  if (clips.channels != model->channels || clips.window % 2 != 0)
    throw std::runtime_error(clips_path + ": has " + std::to_string(clips.channels) +
                             " channels; the model " + model_path + " has " +
                             std::to_string(model->channels));
  // The model's own normalisation (of its training clips), as repair and synthesis use it: a clip
  // set prepared apart has its own, and read with that one the network would see other inputs.
  const motion::Normalisation& stats = model->stats;
  std::vector<int> idx;
  if (all_takes) {
    for (std::size_t i = 0; i < clips.windows.size(); ++i) idx.push_back(int(i));
  } else {
    idx = split_by_take(clips, model->config.validation_share, model->config.seed).validation;
  }
  if (idx.empty())
    throw std::runtime_error(clips_path + ": no validation windows for this model's split");
  set_threads(model->config.threads);
  Workspace ws(*model);
  const int C = clips.channels, W = clips.window;
  const auto layout = motion::FeatureLayout::of_channels(C);
  constexpr int T = motion::FeatureLayout::kTrajectoryChannels;
  double ae_sum = 0, reg_sum = 0, mean_sum = 0, n = 0, n2 = 0, n3 = 0;
  Tensor<float> x(1, C, W), traj(1, T, W);
  std::vector<double> ae_by_point(std::size_t(layout.joints), 0.0);
  // The mean pose is 0 once normalised.
  const std::vector<float> mean_pose(std::size_t(C) * W, 0.f);
  for (int i : idx) {
    const motion::Window& truth = clips.windows[std::size_t(i)];
    motion::Window normal = truth;
    normalise(normal, stats);
    std::copy(normal.values.begin(), normal.values.end(), x.data.begin());
    std::copy(normal.values.begin() + layout.trajectory() * W,
              normal.values.begin() + (layout.trajectory() + T) * W, traj.data.begin());
    const auto& y = ws.autoencoder.decode(ws.autoencoder.encode(x));
    ae_sum += position_error(y.data.data(), truth, stats, layout, n, &ae_by_point);
    mean_sum += position_error(mean_pose.data(), truth, stats, layout, n3);
    if (ws.regressor) {
      const auto& z = ws.autoencoder.decode(ws.regressor->forward(traj));
      reg_sum += position_error(z.data.data(), truth, stats, layout, n2);
    }
  }
  const bool has_regressor = ws.regressor.has_value();
  ModelEvaluation r;
  r.model = model_path;
  r.clips = clips_path;
  r.windows = idx.size();
  r.all_takes = all_takes;
  std::set<std::string> files;
  for (int i : idx) files.insert(clips.labels[std::size_t(i)].file);
  r.files.assign(files.begin(), files.end());
  r.autoencoder_mpjpe_cm = 100 * ae_sum / n;
  // Which points the manifold misses (named as the model's own skeleton names them).
  for (int j = 0; j < layout.joints; ++j)
    r.autoencoder_mpjpe_by_point_cm.emplace_back(
        j < int(model->profile.joints.size()) ? model->profile.joints[std::size_t(j)]
                                              : std::to_string(j),
        100 * ae_by_point[std::size_t(j)] / (n / layout.joints));
  if (has_regressor) r.regressor_mpjpe_cm = 100 * reg_sum / n2;
  r.mean_pose_mpjpe_cm = 100 * mean_sum / n3;
  if (has_regressor) r.regressor_to_mean_pose = (reg_sum / n2) / (mean_sum / n3);
  // The classifier's record on the model's held-out takes, as training measured it.
  if (model->classifier) r.classifier = model->classifier->validation;
  return r;
}

}  // namespace strider::synth
