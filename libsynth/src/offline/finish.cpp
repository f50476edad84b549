#include <Eigen/Core>
#include <map>
#include <stdexcept>

#include "run.h"
#include "strider/motion/gait.h"
#include "strider/synth/classify.h"

namespace strider::synth {

namespace {

// Mean Gram matrix (H H^T / real hidden frames) of the encoded training windows per style label,
// "style.<label>" [hidden, hidden] and meta.styles {label: windows}, and per style label and
// content kind (gait.h's content_kind), "style_kind.<label>.<kind>" and meta.style_kinds
// {label: {kind: windows}}.
void add_style_bank(Checkpoint& ck, Autoencoder<float>& ae, const motion::ClipSet& clips,
                    const std::vector<int>& idx, int batch_size, Rng& rng) {
  const int H = ae.config().hidden;
  using Sum = std::pair<std::vector<double>, int>;
  std::map<std::string, Sum> bank;
  std::map<std::string, std::map<std::string, Sum>> kinds;
  auto add = [&](Sum& entry, const Eigen::MatrixXf& g, double frames) {
    auto& [sum, n] = entry;
    if (sum.empty()) sum.assign(std::size_t(H) * H, 0.0);
    for (int i = 0; i < H; ++i)
      for (int j = 0; j < H; ++j) sum[std::size_t(i) * H + j] += double(g(i, j)) / frames;
    ++n;
  };
  Batch batch;
  for (std::size_t from = 0; from < idx.size(); from += std::size_t(batch_size)) {
    const std::size_t count = std::min(std::size_t(batch_size), idx.size() - from);
    fill_batch(clips, idx, from, count, batch);
    const Tensor<float>& h = ae.encode(batch.x, false, rng);
    for (std::size_t k = 0; k < count; ++k) {
      const motion::ClipLabel& label = clips.labels[std::size_t(idx[from + k])];
      if (label.style.empty()) continue;
      const float* hs = h.sample(int(k));
      const float* mask = batch.mask.data() + k * std::size_t(clips.window);
      std::vector<int> real;
      for (int t = 0; t < h.frames; ++t)
        if (mask[2 * t] > 0) real.push_back(t);
      if (real.empty()) continue;
      Eigen::MatrixXf m(H, int(real.size()));
      for (int i = 0; i < H; ++i)
        for (std::size_t r = 0; r < real.size(); ++r)
          m(i, int(r)) = hs[std::size_t(i) * h.frames + real[r]];
      const Eigen::MatrixXf g = m * m.transpose();
      add(bank[label.style], g, double(real.size()));
      if (!label.content.empty())
        add(kinds[label.style][motion::content_kind(label.content)], g, double(real.size()));
    }
  }
  // The whole-style entries as ever (f64); the per-kind ones in f32, as the model holds them.
  auto put = [&](const std::string& name, Sum& entry, bool f32) {
    auto& [sum, n] = entry;
    for (auto& v : sum) v /= n;
    if (f32)
      ck.put(name, {H, H}, std::vector<float>(sum.begin(), sum.end()).data());
    else
      ck.put(name, {H, H}, sum.data());
    return n;
  };
  nlohmann::ordered_json styles = nlohmann::ordered_json::object();
  for (auto& [style, entry] : bank) styles[style] = put("style." + style, entry, false);
  nlohmann::ordered_json style_kinds = nlohmann::ordered_json::object();
  for (auto& [style, by_kind] : kinds)
    for (auto& [kind, entry] : by_kind)
      style_kinds[style][kind] = put("style_kind." + style + "." + kind, entry, true);
  ck.meta["styles"] = styles;
  ck.meta["style_kinds"] = style_kinds;
}

}  // namespace

nn::Checkpoint model_checkpoint(const ModelParts& parts) {
  const TrainConfig& config = *parts.config;
  const motion::ClipSet& clips = *parts.clips;
  Checkpoint ck;
  ck.meta["model_format"] = kModelFormat;
  ck.meta["kind"] = parts.regressor ? "model" : "autoencoder";
  ck.meta["stage"] = to_string(config.stage);
  ck.meta["config"] = train_settings().to_json(config);
  ck.meta["profile"] = clips.profile;
  ck.meta["fps"] = clips.fps;
  ck.meta["window"] = clips.window;
  ck.meta["channels"] = clips.channels;
  ck.meta["validation_takes_seed"] = config.seed;
  ck.meta["canonical_leg_length_m"] = clips.config.value("canonical_leg_length_m", 0.0);
  ck.put("stats.mean", {std::int64_t(clips.channels)}, clips.stats.mean.data());
  ck.put("stats.std", {std::int64_t(clips.channels)}, clips.stats.std.data());
  ck.put_parameters(parts.autoencoder->parameters());
  if (parts.regressor) ck.put_parameters(parts.regressor->parameters());
  return ck;
}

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
bool finish_model(Run& run, Checkpoint& ck, TrainSummary& summary) {
  bool changed = false;
  const Split recorded = as_recorded(run.clips, run.split);
  if (!ck.meta.contains("styles") || !ck.meta.contains("style_kinds")) {
    add_style_bank(ck, run.ae, run.clips, recorded.train, run.config.batch, run.rng);
    changed = true;
  }
  if (!ck.has("gait") || !ck.meta["gait"].contains("styles")) {
    // Fitted on the un-normalised windows. A data set without stepping takes gets no gait
    // model, and synthesis from a path spec then says so.
    try {
      motion::put_gait(ck, motion::fit_gait(motion::load_clips(run.config.data), recorded.train));
      changed = true;
    } catch (const std::runtime_error& e) {
      summary.gait_missing = e.what();
    }
  }
  summary.has_gait = ck.has("gait");
  if (!ck.meta.contains("skeleton") && !run.clips.skeleton.empty()) {
    ck.meta["profile_definition"] = run.clips.profile_definition;
    ck.meta["skeleton"] = run.clips.skeleton;
    changed = true;
  }
  if (!ck.meta.contains("classifier")) {
    // A data set with fewer than two labelled styles gets no classifier.
    try {
      const Split every = split_by_take(run.clips, run.config.validation_share, run.config.seed);
      put_classifier(ck, train_classifier(run.ae, run.clips, every, ClassifierOptions{}));
      changed = true;
    } catch (const std::runtime_error& e) {
      summary.classifier_missing = e.what();
    }
  }
  return changed;
}

// The classifier stage: the heads trained on the finished model's frozen encoder, added to it.
TrainSummary train_classifier_stage(const TrainConfig& config) {
  Checkpoint ck = Checkpoint::load(config.autoencoder);
  if (ck.meta.value("kind", "") != "model")
    throw std::runtime_error(config.autoencoder +
                             ": is not a finished model (the regressor stage writes one)");
  TrainConfig saved;
  train_settings().read(saved, ck.meta.at("config"), config.autoencoder + " (training config)");
  motion::ClipSet clips = motion::load_clips(config.data);
  if (clips.channels != ck.meta.at("channels").get<int>())
    throw std::runtime_error(config.data + ": its channels differ from " + config.autoencoder +
                             "'s");
  clips.stats = checkpoint_stats(ck, clips.channels, config.autoencoder);
  for (auto& w : clips.windows) normalise(w, clips.stats);
  Autoencoder<float> ae(autoencoder_config(saved, clips.channels, true));
  ck.get_parameters(ae.parameters());
  ae.set_frozen(true);
  const Split split = split_by_take(clips, saved.validation_share, saved.seed);
  ClassifierOptions options;
  options.epochs = config.epochs;
  options.batch = config.batch;
  options.learning_rate = config.learning_rate;
  options.l1 = config.l1;
  options.seed = config.seed;
  put_classifier(ck, train_classifier(ae, clips, split, options));
  ck.save(config.output);
  TrainSummary summary;
  summary.complete = true;
  summary.has_gait = ck.has("gait");
  return summary;
}

TrainSummary refit_model(const TrainConfig& config) {
  if (config.stage != TrainStage::regressor)
    throw std::runtime_error(config.output +
                             ": only a finished model (the regressor stage's) is refitted");
  set_threads(config.threads);
  Run run(config);
  resume_from_checkpoint(run, {"data", "autoencoder"});
  if (run.epoch != config.epochs)
    throw std::runtime_error(config.output + ": is not finished (epoch " +
                             std::to_string(run.epoch) + " of " + std::to_string(config.epochs) +
                             "); train it to the end first");
  Checkpoint ck = Checkpoint::load(config.output);
  for (const char* key : {"styles", "style_kinds", "gait", "classifier"}) ck.meta.erase(key);
  for (const char* prefix : {"style.", "style_kind.", "gait", "classifier."})
    ck.erase_prefix(prefix);
  TrainSummary summary;
  summary.complete = true;
  if (run.rank == 0) {
    finish_model(run, ck, summary);
    ck.save(config.output);
  }
  return summary;
}

}  // namespace strider::synth
