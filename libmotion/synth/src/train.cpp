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
#include "strider/motion/dataset.h"
#include "strider/nn/adam.h"
#include "strider/nn/checkpoint.h"
#include "strider/nn/loss.h"
#include "strider/nn/modules.h"
#include "strider/synth/gait.h"

namespace strider::synth {

using namespace strider::nn;

nlohmann::ordered_json TrainConfig::to_json() const {
  return {{"stage", stage},
          {"data", data},
          {"output", output},
          {"autoencoder", autoencoder},
          {"hidden", hidden},
          {"width", width},
          {"epochs", epochs},
          {"batch", batch},
          {"threads", threads},
          {"learning_rate", learning_rate},
          {"l1", l1},
          {"dropout", dropout},
          {"validation_share", validation_share},
          {"activation", activation},
          {"unpool", unpool},
          {"seed", seed}};
}

TrainConfig load_train_config(const std::string& path) {
  TrainConfig c;
  const nlohmann::json j = read_json_object(path, "the training config");
  try {
    for (const auto& [key, v] : j.items()) {
      if (key == "stage")
        c.stage = v.get<std::string>();
      else if (key == "data")
        c.data = v.get<std::string>();
      else if (key == "output")
        c.output = v.get<std::string>();
      else if (key == "autoencoder")
        c.autoencoder = v.get<std::string>();
      else if (key == "hidden")
        c.hidden = v.get<int>();
      else if (key == "width")
        c.width = v.get<int>();
      else if (key == "epochs")
        c.epochs = v.get<int>();
      else if (key == "batch")
        c.batch = v.get<int>();
      else if (key == "threads")
        c.threads = v.get<int>();
      else if (key == "learning_rate")
        c.learning_rate = v.get<double>();
      else if (key == "l1")
        c.l1 = v.get<double>();
      else if (key == "dropout")
        c.dropout = v.get<double>();
      else if (key == "validation_share")
        c.validation_share = v.get<double>();
      else if (key == "activation")
        c.activation = v.get<std::string>();
      else if (key == "unpool")
        c.unpool = v.get<std::string>();
      else if (key == "seed")
        c.seed = v.get<std::uint64_t>();
      else if (key == "comment" || key.rfind("_", 0) == 0)
        continue;
      else
        throw std::runtime_error(path + ": unknown key '" + key + "' in the training config");
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  auto bad = [&](const std::string& what) { return std::runtime_error(path + ": " + what); };
  if (c.stage != "autoencoder" && c.stage != "regressor")
    throw bad("stage must be \"autoencoder\" or \"regressor\"");
  if (c.data.empty() || c.output.empty()) throw bad("\"data\" and \"output\" are required");
  if (c.stage == "regressor" && c.autoencoder.empty())
    throw bad("the regressor stage needs \"autoencoder\"");
  if (c.activation != "relu" && c.activation != "prelu")
    throw bad("activation must be \"relu\" or \"prelu\"");
  if (c.unpool != "repeat" && c.unpool != "random")
    throw bad("unpool must be \"repeat\" or \"random\"");
  if (c.epochs < 1 || c.batch < 1 || c.threads < 1 || c.hidden < 1 || c.width < 1)
    throw bad("epochs, batch, threads, hidden and width must be positive");
  if (!(c.learning_rate > 0) || c.l1 < 0 || c.dropout < 0 || c.dropout >= 1 ||
      c.validation_share < 0 || c.validation_share >= 1)
    throw bad("learning_rate > 0, l1 >= 0, 0 <= dropout < 1, 0 <= validation_share < 1");
  return c;
}

namespace {

AutoencoderConfig autoencoder_config(const TrainConfig& c, int channels) {
  return {channels,
          c.hidden,
          c.width,
          c.dropout,
          c.activation == "prelu" ? Activation::PReLU : Activation::ReLU,
          c.unpool == "random" ? UnpoolMode::RandomSlot : UnpoolMode::Repeat};
}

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
};

void fill_batch(const motion::ClipSet& clips, const std::vector<int>& idx, std::size_t from,
                std::size_t count, Batch& b) {
  const int C = clips.channels, W = clips.window;
  b.x.reshape(int(count), C, W);
  b.traj.reshape(int(count), 7, W);
  b.mask.resize(count * std::size_t(W));
  for (std::size_t k = 0; k < count; ++k) {
    const motion::Window& w = clips.windows[std::size_t(idx[from + k])];
    std::copy(w.values.begin(), w.values.end(), b.x.sample(int(k)));
    std::copy(w.values.end() - std::ptrdiff_t(7 * W), w.values.end(), b.traj.sample(int(k)));
    std::copy(w.mask.begin(), w.mask.end(), b.mask.begin() + std::ptrdiff_t(k * std::size_t(W)));
  }
}

void write_history_csv(const std::string& path, const nlohmann::ordered_json& history) {
  std::string csv = "epoch,train_loss,validation_loss,seconds\n";
  char line[160];
  for (const auto& h : history) {
    std::snprintf(line, sizeof line, "%d,%.9g,%.9g,%.3f\n", h.at("epoch").get<int>(),
                  h.at("train").get<double>(), h.at("validation").get<double>(),
                  h.at("seconds").get<double>());
    csv += line;
  }
  write_file_atomic(path, csv);
}

// Mean Gram matrix (H H^T / real hidden frames) of the encoded training windows per style label:
// "style.<label>" [hidden, hidden] and meta.styles {label: windows}.
void add_style_bank(Checkpoint& ck, Autoencoder<float>& ae, const motion::ClipSet& clips,
                    const std::vector<int>& idx, int batch_size, Rng& rng) {
  const int H = ae.config().hidden;
  std::map<std::string, std::pair<std::vector<double>, int>> bank;
  Batch batch;
  for (std::size_t from = 0; from < idx.size(); from += std::size_t(batch_size)) {
    const std::size_t count = std::min(std::size_t(batch_size), idx.size() - from);
    fill_batch(clips, idx, from, count, batch);
    const Tensor<float>& h = ae.encode(batch.x, false, rng);
    for (std::size_t k = 0; k < count; ++k) {
      const std::string& style = clips.labels[std::size_t(idx[from + k])].style;
      if (style.empty()) continue;
      auto& [sum, n] = bank[style];
      if (sum.empty()) sum.assign(std::size_t(H) * H, 0.0);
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
      for (int i = 0; i < H; ++i)
        for (int j = 0; j < H; ++j)
          sum[std::size_t(i) * H + j] += double(g(i, j)) / double(real.size());
      ++n;
    }
  }
  nlohmann::ordered_json styles = nlohmann::ordered_json::object();
  for (auto& [style, entry] : bank) {
    auto& [sum, n] = entry;
    for (auto& v : sum) v /= n;
    ck.put("style." + style, {H, H}, sum.data());
    styles[style] = n;
  }
  ck.meta["styles"] = styles;
}

}  // namespace

Split split_by_take(const motion::ClipSet& clips, double share, std::uint64_t seed) {
  std::set<std::string> names;
  for (const auto& l : clips.labels) names.insert(l.file);
  std::vector<std::string> takes(names.begin(), names.end());
  Rng rng(seed ^ 0x5eed5911ULL);  // its own stream: the split does not move with the training draws
  for (std::size_t i = takes.size(); i > 1; --i) std::swap(takes[i - 1], takes[rng.below(i)]);
  std::size_t n_valid = std::size_t(std::ceil(share * double(takes.size())));
  if (takes.size() < 2) n_valid = 0;
  const std::set<std::string> valid(takes.begin(), takes.begin() + std::ptrdiff_t(n_valid));
  Split split;
  for (std::size_t i = 0; i < clips.labels.size(); ++i)
    (valid.count(clips.labels[i].file) ? split.validation : split.train).push_back(int(i));
  return split;
}

void train(const TrainConfig& config, bool resume, int stop_after,
           const std::function<void(int, int, int, double)>& on_batch,
           const std::function<void(const EpochReport&)>& on_epoch) {
  set_threads(config.threads);
  motion::ClipSet clips = motion::load_clips(config.data);
  for (auto& w : clips.windows) normalise(w, clips.stats);
  const Split split = split_by_take(clips, config.validation_share, config.seed);
  const std::vector<int>& train_idx = split.train;
  const std::vector<int>& valid_idx = split.validation;
  if (train_idx.empty()) throw std::runtime_error(config.data + ": no training windows");

  const bool regressor_stage = config.stage == "regressor";
  Rng rng(config.seed);
  Autoencoder<float> ae(autoencoder_config(config, clips.channels));
  RegressorConfig rc;
  rc.hidden = config.hidden;
  Regressor<float> reg(rc);
  if (regressor_stage) {
    const auto ae_ck = Checkpoint::load(config.autoencoder);
    ae_ck.get_parameters(ae.parameters());
    ae.set_frozen(true);
    reg.init(rng);
  } else {
    ae.init(rng);
  }
  const auto params = regressor_stage ? reg.parameters() : ae.parameters();
  Adam<float> adam(AdamOptions{config.learning_rate, 0.9, 0.999, 1e-8});
  long long step = 0;
  int epoch = 0;
  nlohmann::ordered_json history = nlohmann::ordered_json::array();
  if (resume) {
    const auto ck = Checkpoint::load(config.output);
    if (ck.meta.value("stage", "") != config.stage)
      throw std::runtime_error(config.output + ": is not a checkpoint of the " + config.stage +
                               " stage; cannot resume");
    ck.get_parameters(params);
    step = ck.get_optimizer("adam", adam);
    epoch = ck.meta.at("epoch").get<int>();
    history = ck.meta.at("history");
    get_rng(ck, rng);
  }

  Batch batch;
  Tensor<float> dy, dh;
  const int batches =
      int((train_idx.size() + std::size_t(config.batch) - 1) / std::size_t(config.batch));
  int run_epochs = 0;
  while (epoch < config.epochs && (stop_after <= 0 || run_epochs < stop_after)) {
    ++epoch;
    ++run_epochs;
    const auto start = std::chrono::steady_clock::now();
    std::vector<int> order = train_idx;
    for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);
    double sum = 0;
    for (int b = 0; b < batches; ++b) {
      const std::size_t from = std::size_t(b) * std::size_t(config.batch);
      const std::size_t count = std::min(std::size_t(config.batch), order.size() - from);
      fill_batch(clips, order, from, count, batch);
      zero_grad(params);
      const Tensor<float>& h =
          regressor_stage ? reg.forward(batch.traj, true, rng) : ae.encode(batch.x, true, rng);
      const Tensor<float>& y = ae.decode(h, true, rng);
      double loss = masked_mse(y, batch.x, batch.mask, &dy);
      loss += l1_penalty(params, config.l1);
      if (!std::isfinite(loss))
        throw std::runtime_error("epoch " + std::to_string(epoch) + ": the loss is " +
                                 (std::isnan(loss) ? "NaN" : "infinite") +
                                 "; lower learning_rate in the config and start again");
      dh.resize_zero(h.batch, h.channels, h.frames);
      ae.backward_decode(dy, &dh);
      if (regressor_stage)
        reg.backward(dh, nullptr);
      else
        ae.backward_encode(dh, nullptr);
      adam.step(params, ++step);
      sum += loss;
      if (on_batch) on_batch(epoch, b + 1, batches, loss);
    }
    double valid = 0, weight = 0;
    for (std::size_t from = 0; from < valid_idx.size(); from += std::size_t(config.batch)) {
      const std::size_t count = std::min(std::size_t(config.batch), valid_idx.size() - from);
      fill_batch(clips, valid_idx, from, count, batch);
      const Tensor<float>& h =
          regressor_stage ? reg.forward(batch.traj, false, rng) : ae.encode(batch.x, false, rng);
      double frames = 0;
      for (float m : batch.mask) frames += m;
      valid += masked_mse(ae.decode(h, false, rng), batch.x, batch.mask, nullptr) * frames;
      weight += frames;
    }
    EpochReport report{
        epoch, config.epochs, sum / batches, weight > 0 ? valid / weight : 0.0,
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()};
    history.push_back({{"epoch", epoch},
                       {"train", report.train_loss},
                       {"validation", report.validation_loss},
                       {"seconds", report.seconds}});

    Checkpoint ck;
    ck.meta["kind"] = regressor_stage ? "model" : "autoencoder";
    ck.meta["stage"] = config.stage;
    ck.meta["config"] = config.to_json();
    ck.meta["epoch"] = epoch;
    ck.meta["complete"] = epoch == config.epochs;
    ck.meta["history"] = history;
    ck.meta["profile"] = clips.profile;
    ck.meta["fps"] = clips.fps;
    ck.meta["window"] = clips.window;
    ck.meta["channels"] = clips.channels;
    ck.meta["validation_takes_seed"] = config.seed;
    ck.put("stats.mean", {std::int64_t(clips.channels)}, clips.stats.mean.data());
    ck.put("stats.std", {std::int64_t(clips.channels)}, clips.stats.std.data());
    ck.put_parameters(ae.parameters());
    if (regressor_stage) ck.put_parameters(reg.parameters());
    ck.put_optimizer("adam", adam, step);
    put_rng(ck, rng);
    ck.save(config.output);
    write_history_csv(config.output + ".csv", history);
    if (on_epoch) on_epoch(report);
  }
  if (regressor_stage && epoch == config.epochs) {
    // The finished model gets what synthesis needs besides the networks, once; resuming a
    // finished run adds whatever a model written by an older build lacks.
    Checkpoint ck = Checkpoint::load(config.output);
    bool changed = false;
    if (!ck.meta.contains("styles")) {
      add_style_bank(ck, ae, clips, train_idx, config.batch, rng);
      changed = true;
    }
    if (!ck.has("gait")) {
      // Fitted on the un-normalised windows. A data set without stepping takes gets no gait
      // model; synthesis from a path spec then says so.
      try {
        put_gait(ck, fit_gait(motion::load_clips(config.data), train_idx));
        changed = true;
      } catch (const std::runtime_error&) {
      }
    }
    if (!ck.meta.contains("skeleton") && !clips.skeleton.empty()) {
      ck.meta["profile_definition"] = clips.profile_definition;
      ck.meta["skeleton"] = clips.skeleton;
      changed = true;
    }
    if (changed) ck.save(config.output);
  }
}

}  // namespace strider::synth
