#include "strider/synth/train.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "run.h"
#include "strider/common/fileio.h"
#include "strider/common/timing.h"
#include "strider/nn/loss.h"

namespace strider::synth {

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

}  // namespace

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

namespace {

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

// The parents of the clip set's points (the shared order's, or its profile's).
std::vector<int> point_parents(const motion::ClipSet& clips) {
  const auto layout = motion::FeatureLayout::of_channels(clips.channels);
  if (std::size_t(layout.joints) == motion::kSharedPoints)
    return {motion::kSharedParents.begin(), motion::kSharedParents.end()};
  if (clips.profile_definition.is_object() && !clips.profile_definition.empty())
    return motion::profile_from_json(clips.profile_definition, "the clip set's profile").parents;
  throw std::runtime_error(
      "corrupt_share needs a clip set whose profile it holds (prepare it "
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
    motion::corrupt_window(
        w, parents,
        {c.corrupt_noise_degrees, c.corrupt_spike_share, c.corrupt_spike_degrees, seed, false});
    motion::normalise(w, run.clips.stats);
    std::copy(w.values.begin(), w.values.end(), run.batch.corrupted.sample(int(k - first)));
    any = true;
  }
  return any ? &run.batch.corrupted : &run.batch.x;
}

// Continues from the checkpoint at config.output: weights, Adam state, epoch, history, draws.
}  // namespace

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

namespace {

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
    run.adam.options().lr =
        learning_rate_at(config, run.step + 1, (long long)config.epochs * batches);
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
    const nlohmann::json was = saved.contains(key)      ? nlohmann::json(saved[key])
                               : defaults.contains(key) ? nlohmann::json(defaults[key])
                                                        : nlohmann::json();
    if (nlohmann::json::parse(value.dump()) != was)
      out.push_back(key + " " + was.dump() + " -> " + value.dump());
  }
  return out;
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
