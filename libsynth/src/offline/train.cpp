#include "strider/synth/train.h"

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>

#include "strider/common/fileio.h"
#include "strider/common/parallel.h"
#include "strider/common/timing.h"
#include "strider/motion/dataset.h"
#include "strider/nn/adam.h"
#include "strider/nn/checkpoint.h"
#include "strider/nn/loss.h"
#include "strider/nn/modules.h"
#include "strider/synth/classify.h"
#include "strider/synth/gait.h"
#include "strider/synth/model.h"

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

namespace {

void put_rng(Checkpoint& ck, const Rng& rng) {
  double words[4];
  std::memcpy(words, rng.state(), sizeof words);  // 64-bit words kept bit for bit
  ck.put("train.rng", {4}, words);
}
void get_rng(const Checkpoint& ck, Rng& rng) {
  const auto& bytes = ck.tensor("train.rng").bytes;
  std::uint64_t s[4];
  if (bytes.size() != sizeof s) throw CheckpointError(ck.source() + ": bad train.rng");
  std::memcpy(s, bytes.data(), sizeof s);
  rng.set_state(s);
}

struct Batch {
  Tensor<float> x, traj;
  std::vector<float> mask;
  Tensor<float> corrupted;  // the encoder's input under the denoising objective
};

void fill_batch(const motion::ClipSet& clips, const std::vector<int>& idx, std::size_t from,
                std::size_t count, Batch& b) {
  const int C = clips.channels, W = clips.window;
  const auto layout = motion::FeatureLayout::of_channels(C);
  constexpr int T = motion::FeatureLayout::kTrajectoryChannels;
  b.x.reshape(int(count), C, W);
  b.traj.reshape(int(count), T, W);
  b.mask.resize(count * std::size_t(W));
  for (std::size_t k = 0; k < count; ++k) {
    const motion::Window& w = clips.windows[std::size_t(idx[from + k])];
    std::copy(w.values.begin(), w.values.end(), b.x.sample(int(k)));
    std::copy(w.values.begin() + std::ptrdiff_t(layout.trajectory()) * W,
              w.values.begin() + std::ptrdiff_t(layout.trajectory() + T) * W,
              b.traj.sample(int(k)));
    std::copy(w.mask.begin(), w.mask.end(), b.mask.begin() + std::ptrdiff_t(k * std::size_t(W)));
  }
}

void write_history_csv(const std::string& path, const nlohmann::ordered_json& history) {
  std::string csv = "epoch,train_loss,validation_loss,seconds\n";
  char line[160];
  for (const auto& h : history) {
    // No validation takes: an empty field, not a loss of 0.
    char valid[32] = "";
    if (h.contains("validation") && h.at("validation").is_number())
      std::snprintf(valid, sizeof valid, "%.9g", h.at("validation").get<double>());
    std::snprintf(line, sizeof line, "%d,%.9g,%s,%.3f\n", h.at("epoch").get<int>(),
                  h.at("train").get<double>(), valid, h.at("seconds").get<double>());
    csv += line;
  }
  write_file_atomic(path, csv);
}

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
        add(kinds[label.style][content_kind(label.content)], g, double(real.size()));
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

namespace {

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
  motion::ClipSet clips;         // normalised windows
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

// The parents of the clip set's points (the shared order's, or its profile's).
std::vector<int> point_parents(const motion::ClipSet& clips) {
  const auto layout = motion::FeatureLayout::of_channels(clips.channels);
  if (std::size_t(layout.joints) == motion::kSharedPoints)
    return {motion::kSharedParents.begin(), motion::kSharedParents.end()};
  if (clips.profile_definition.is_object() && !clips.profile_definition.empty())
    return motion::profile_from_json(clips.profile_definition, "the clip set's profile").parents;
  throw std::runtime_error("corrupt_share needs a clip set whose profile it holds (prepare it "
                           "again with this motion-prep)");
}

// The denoising objective's input: the rank's part [first, first + part) of a batch of `count`
// from `from` in `order`, with config.corrupt_share of the windows corrupted. Every rank draws
// for the whole batch, so that the generator stays the same on all of them. Returns the batch
// itself when nothing is corrupted.
const Tensor<float>* corrupted_input(Run& run, const std::vector<int>& order, std::size_t from,
                                     std::size_t count, std::size_t first, std::size_t part,
                                     const std::vector<int>& parents) {
  const TrainConfig& c = run.config;
  run.batch.corrupted = run.batch.x;
  bool any = false;
  for (std::size_t k = 0; k < count; ++k) {
    const bool hit = run.rng.uniform() < c.corrupt_share;
    const std::uint64_t seed = run.rng.next_u64();
    if (!hit || k < first || k >= first + part) continue;
    const motion::Window& source = run.clips.windows[std::size_t(order[from + k])];
    motion::Window w = source;  // normalised
    motion::denormalise(w, run.clips.stats);
    motion::corrupt_window(w, parents,
                           {c.corrupt_noise_degrees, c.corrupt_spike_share,
                            c.corrupt_spike_degrees, seed, false});
    motion::normalise(w, run.clips.stats);
    std::copy(w.values.begin(), w.values.end(), run.batch.corrupted.sample(int(k - first)));
    any = true;
  }
  return any ? &run.batch.corrupted : &run.batch.x;
}

// Continues from the checkpoint at config.output: weights, Adam state, epoch, history, draws.
void resume_from_checkpoint(Run& run, const std::vector<std::string>& allow_changes) {
  const auto ck = Checkpoint::load(run.config.output);
  if (ck.meta.value("stage", "") != to_string(run.config.stage))
    throw std::runtime_error(run.config.output + ": is not a checkpoint of the " +
                             std::string(to_string(run.config.stage)) + " stage; cannot resume");
  if (ck.meta.contains("config")) {
    const auto changed = changed_settings(run.config, ck.meta["config"], allow_changes);
    if (!changed.empty()) {
      std::string list;
      for (const auto& c : changed) list += (list.empty() ? "" : "; ") + c;
      throw std::runtime_error(run.config.output + ": cannot resume with a changed config (" +
                               list + "); restore it, or pass --allow-config-change KEY");
    }
  }
  ck.get_parameters(run.params);
  // The frozen autoencoder the regressor was trained through is the one in the model file.
  if (run.regressor_stage) ck.get_parameters(run.ae.parameters());
  run.step = ck.get_optimizer("adam", run.adam);
  run.epoch = ck.meta.at("epoch").get<int>();
  run.history = ck.meta.at("history");
  get_rng(ck, run.rng);
  // Every rank reads the file itself. Had it changed between their reads (a run of the same
  // output still writing it), they would resume at different epochs and wait on each other's
  // allreduce forever: all ranks equal iff the sums of e and e^2 are ranks times their own.
  if (run.ranks > 1) {
    const double e = run.epoch;
    double sums[2] = {e, e * e};
    parallel::sum(sums, 2);
    if (sums[0] != run.ranks * e || sums[1] != run.ranks * e * e)
      throw std::runtime_error(run.config.output +
                               ": the ranks read it at different epochs; is another run still "
                               "writing it? Stop that run and resume again");
  }
}

// The rank's contiguous part [first, first + count) of a mini-batch of `count` windows.
std::pair<std::size_t, std::size_t> part_of(const Run& run, std::size_t count) {
  const std::size_t first = count * std::size_t(run.rank) / std::size_t(run.ranks),
                    next = count * std::size_t(run.rank + 1) / std::size_t(run.ranks);
  return {first, next - first};
}

// While it lives, the layers see the rank's part of a batch of `count` from `first` (layers.h).
struct ShardScope {
  ShardScope(const Run& run, std::size_t first, std::size_t count) {
    set_batch_shard({int(first), run.ranks > 1 ? int(count) : 0});
  }
  ~ShardScope() { set_batch_shard({}); }
  ShardScope(const ShardScope&) = delete;
  ShardScope& operator=(const ShardScope&) = delete;
};

// Sums every parameter's gradient and `loss` (this rank's part of the batch loss) over the
// ranks: one MPI_Allreduce on one flat buffer. Nothing to do for one rank.
void sum_over_ranks(Run& run, double& loss) {
  if (run.ranks == 1) return;
  std::size_t n = 1;
  for (const auto* p : run.params) n += p->size();
  run.flat.resize(n);
  float* at = run.flat.data();
  for (const auto* p : run.params) at = std::copy(p->grad.begin(), p->grad.end(), at);
  *at = float(loss);
  const auto start = std::chrono::steady_clock::now();
  parallel::sum(run.flat.data(), n);
  run.allreduce_seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const float* from = run.flat.data();
  for (auto* p : run.params) {
    std::copy(from, from + p->size(), p->grad.begin());
    from += p->size();
  }
  loss = *from;
}

// The global L2 norm of the gradients of `params`, summed in double in parameter order (so every
// rank, holding the same summed gradients, gets the same norm).
double gradient_norm(const std::vector<Parameter<float>*>& params) {
  double sum = 0;
  for (const auto* p : params)
    for (float g : p->grad) sum += double(g) * double(g);
  return std::sqrt(sum);
}

// Scales the gradients down to config.clip_norm where their norm exceeds it; records the norm.
void clip_gradients(Run& run) {
  const double norm = gradient_norm(run.params);
  if (!std::isfinite(norm))
    throw std::runtime_error("epoch " + std::to_string(run.epoch) +
                             ": the gradient is not finite; lower learning_rate or set clip_norm "
                             "in the config and start again");
  run.gradient_norms.push_back(norm);
  if (run.config.clip_norm <= 0 || norm <= run.config.clip_norm) return;
  const float scale = float(run.config.clip_norm / norm);
  for (auto* p : run.params)
    for (float& g : p->grad) g *= scale;
  ++run.clipped_steps;
}

// One pass over the shuffled training windows; returns the mean batch loss.
double train_epoch(Run& run, const std::function<void(int, int, int, double)>& on_batch) {
  const TrainConfig& config = run.config;
  std::vector<int> order = run.split.train;
  shuffle(order, run.rng);
  const bool denoising = !run.regressor_stage && config.corrupt_share > 0;
  const std::vector<int> parents = denoising ? point_parents(run.clips) : std::vector<int>{};
  const int batches =
      int((order.size() + std::size_t(config.batch) - 1) / std::size_t(config.batch));
  double sum = 0, exact = 0;  // exact: this rank's loss parts in double, summed once per epoch
  for (int b = 0; b < batches; ++b) {
    const std::size_t from = std::size_t(b) * std::size_t(config.batch);
    const std::size_t count = std::min(std::size_t(config.batch), order.size() - from);
    const auto [first, part] = part_of(run, count);
    fill_batch(run.clips, order, from + first, part, run.batch);
    // The whole batch's real frames, added in masked_mse's order, so that the ranks' parts of the
    // loss add up to the loss of the batch.
    double frames = 0;
    for (std::size_t k = 0; k < count; ++k)
      for (float m : run.clips.windows[std::size_t(order[from + k])].mask) frames += double(m);
    zero_grad(run.params);
    double loss = 0;
    {
      const ShardScope shard(run, first, count);
      const Tensor<float>* input =
          denoising ? corrupted_input(run, order, from, count, first, part, parents) : nullptr;
      const Tensor<float>& h = run.hidden_of(true, input);
      const Tensor<float>& y = run.ae.decode(h, true, run.rng);
      loss = masked_mse(y, run.batch.x, run.batch.mask, &run.dy, frames);
      run.dh.resize_zero(h.batch, h.channels, h.frames);
    }
    exact += loss;
    const double l1 = l1_penalty(run.params, config.l1);
    if (run.rank > 0) zero_grad(run.params);  // the penalty's gradient counts once, on rank 0
    run.ae.backward_decode(run.dy, &run.dh);
    if (run.regressor_stage)
      run.reg.backward(run.dh, nullptr);
    else
      run.ae.backward_encode(run.dh, nullptr);
    sum_over_ranks(run, loss);
    loss += l1;
    exact += l1 / run.ranks;
    if (!std::isfinite(loss))
      throw std::runtime_error("epoch " + std::to_string(run.epoch) + ": the loss is " +
                               (std::isnan(loss) ? "NaN" : "infinite") +
                               "; lower learning_rate in the config and start again");
    clip_gradients(run);
    run.adam.options().lr = learning_rate_at(config, run.step + 1, (long long)config.epochs * batches);
    run.adam.step(run.params, ++run.step);
    sum += loss;
    if (on_batch) on_batch(run.epoch, b + 1, batches, loss);
  }
  if (run.ranks == 1) return sum / batches;
  parallel::sum(&exact, 1);
  return exact / batches;
}

// The masked MSE over the validation windows' real frames; none without validation windows.
// Each rank takes its part of every batch, as in training: the random slots of unpooling draw
// (RandomSlot) even at inference, and the generator stays in step with one process's.
std::optional<double> validate(Run& run) {
  const std::vector<int>& idx = run.split.validation;
  double sums[2] = {0, 0};  // loss x frames, frames
  for (std::size_t from = 0; from < idx.size(); from += std::size_t(run.config.batch)) {
    const std::size_t count = std::min(std::size_t(run.config.batch), idx.size() - from);
    const auto [first, part] = part_of(run, count);
    fill_batch(run.clips, idx, from + first, part, run.batch);
    const ShardScope shard(run, first, count);
    const Tensor<float>& h = run.hidden_of(false);
    double frames = 0;
    for (float m : run.batch.mask) frames += m;
    sums[0] +=
        masked_mse(run.ae.decode(h, false, run.rng), run.batch.x, run.batch.mask, nullptr) * frames;
    sums[1] += frames;
  }
  parallel::sum(sums, 2);
  if (sums[1] <= 0) return std::nullopt;
  return sums[0] / sums[1];
}

// The model file with this run's training state, and its loss CSV.
void save_checkpoint(Run& run) {
  ModelParts parts{&run.config, &run.clips, &run.ae, run.regressor_stage ? &run.reg : nullptr};
  Checkpoint ck = model_checkpoint(parts);
  ck.meta["epoch"] = run.epoch;
  ck.meta["complete"] = run.epoch == run.config.epochs;
  ck.meta["history"] = run.history;
  ck.put_optimizer("adam", run.adam, run.step);
  put_rng(ck, run.rng);
  ck.save(run.config.output);
  write_history_csv(run.config.output + ".csv", run.history);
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
      put_gait(ck, fit_gait(motion::load_clips(run.config.data), recorded.train));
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

}  // namespace

double learning_rate_at(const TrainConfig& config, long long step, long long total) {
  if (config.schedule == LearningRateSchedule::constant || total <= 1) return config.learning_rate;
  const double t = std::clamp(double(step - 1) / double(total - 1), 0.0, 1.0);
  return config.final_learning_rate +
         0.5 * (config.learning_rate - config.final_learning_rate) * (1 + std::cos(M_PI * t));
}

std::vector<std::string> changed_settings(const TrainConfig& config, const nlohmann::json& saved,
                                          const std::vector<std::string>& allow_changes) {
  std::vector<std::string> out;
  const auto now = train_settings().to_json(config);
  // A key the saved config lacks was written by a build before the key existed, which behaved
  // as its default does.
  const auto defaults = train_settings().to_json(TrainConfig{});
  for (const auto& [key, value] : now.items()) {
    if (key == "epochs" || key == "threads" || key == "output") continue;
    if (std::find(allow_changes.begin(), allow_changes.end(), key) != allow_changes.end()) continue;
    const nlohmann::json was = saved.contains(key)       ? nlohmann::json(saved[key])
                               : defaults.contains(key) ? nlohmann::json(defaults[key])
                                                        : nlohmann::json();
    if (nlohmann::json::parse(value.dump()) != was)
      out.push_back(key + " " + was.dump() + " -> " + value.dump());
  }
  return out;
}

TrainSummary refit_model(const TrainConfig& config) {
  if (config.stage != TrainStage::regressor)
    throw std::runtime_error(config.output + ": only a finished model (the regressor stage's) is refitted");
  set_threads(config.threads);
  Run run(config);
  resume_from_checkpoint(run, {"data", "autoencoder"});
  if (run.epoch != config.epochs)
    throw std::runtime_error(config.output + ": is not finished (epoch " +
                             std::to_string(run.epoch) + " of " + std::to_string(config.epochs) +
                             "); train it to the end first");
  Checkpoint ck = Checkpoint::load(config.output);
  for (const char* key : {"styles", "style_kinds", "gait", "classifier"}) ck.meta.erase(key);
  for (const char* prefix : {"style.", "style_kind.", "gait", "classifier."}) ck.erase_prefix(prefix);
  TrainSummary summary;
  summary.complete = true;
  if (run.rank == 0) {
    finish_model(run, ck, summary);
    ck.save(config.output);
  }
  return summary;
}

TrainSummary train(const TrainConfig& config, bool resume, int stop_after,
                   const std::function<void(int, int, int, double)>& on_batch,
                   const std::function<void(const EpochReport&)>& on_epoch,
                   const std::vector<std::string>& allow_changes) {
  set_threads(config.threads);
  if (config.stage == TrainStage::classifier) return train_classifier_stage(config);
  Run run(config);
  if (resume) resume_from_checkpoint(run, allow_changes);
  TrainSummary summary;
  while (run.epoch < config.epochs && (stop_after <= 0 || summary.epochs_run < stop_after)) {
    ++run.epoch;
    ++summary.epochs_run;
    const auto start = std::chrono::steady_clock::now();
    run.allreduce_seconds = 0;
    run.gradient_norms.clear();
    run.clipped_steps = 0;
    const double train_loss = train_epoch(run, on_batch);
    const std::optional<double> validation_loss = validate(run);
    const EpochReport report{
        run.epoch,
        config.epochs,
        train_loss,
        validation_loss,
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
        int((run.split.train.size() + std::size_t(config.batch) - 1) / std::size_t(config.batch)),
        run.allreduce_seconds,
        median(run.gradient_norms),
        *std::max_element(run.gradient_norms.begin(), run.gradient_norms.end()),
        run.clipped_steps,
        run.adam.options().lr};
    run.history.push_back(
        {{"epoch", report.epoch},
         {"train", report.train_loss},
         {"validation", report.validation_loss ? nlohmann::ordered_json(*report.validation_loss)
                                               : nlohmann::ordered_json()},
         {"seconds", report.seconds},
         {"gradient_norm_median", report.gradient_norm_median},
         {"gradient_norm_max", report.gradient_norm_max},
         {"clipped_steps", report.clipped_steps},
         {"learning_rate", report.learning_rate}});
    if (run.rank == 0) save_checkpoint(run);
    if (on_epoch) on_epoch(report);
  }
  summary.complete = run.epoch == config.epochs;
  if (run.regressor_stage && summary.complete && run.rank == 0) {
    Checkpoint ck = Checkpoint::load(config.output);
    if (finish_model(run, ck, summary)) ck.save(config.output);
  }
  return summary;
}

}  // namespace strider::synth
