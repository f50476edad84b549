#include "strider/synth/classify.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "strider/common/random.h"
#include "strider/motion/prep.h"
#include "strider/nn/adam.h"
#include "strider/motion/gait.h"
#include "strider/synth/model.h"
#include "strider/synth/synth.h"
#include "strider/synth/train.h"

namespace strider::synth {

using namespace strider::nn;

namespace {

// Descriptors of a batch of normalised windows: per window, mean then std over the real hidden
// frames of each hidden unit. `mask` is batch x frames (input rate).
std::vector<std::vector<double>> descriptors(Autoencoder<float>& encoder, const Tensor<float>& x,
                                             const std::vector<float>& mask) {
  const Tensor<float>& h = encoder.encode(x);
  const int H = h.channels, F = h.frames, W = x.frames;
  std::vector<std::vector<double>> out;
  for (int b = 0; b < h.batch; ++b) {
    std::vector<double> d(std::size_t(2 * H), 0.0);
    const float* hs = h.sample(b);
    int n = 0;
    for (int t = 0; t < F; ++t)
      if (mask[std::size_t(b) * W + 2 * std::size_t(t)] > 0) ++n;
    for (int i = 0; i < H; ++i) {
      double sum = 0, sq = 0;
      for (int t = 0; t < F; ++t) {
        if (mask[std::size_t(b) * W + 2 * std::size_t(t)] <= 0) continue;
        const double v = hs[std::size_t(i) * F + t];
        sum += v;
        sq += v * v;
      }
      const double mean = n > 0 ? sum / n : 0;
      d[std::size_t(i)] = mean;
      d[std::size_t(H + i)] = n > 0 ? std::sqrt(std::max(0.0, sq / n - mean * mean)) : 0;
    }
    out.push_back(std::move(d));
  }
  return out;
}

// Softmax probabilities of one head for a standardised descriptor.
std::vector<double> head(const std::vector<double>& w, const std::vector<double>& bias,
                         const std::vector<double>& d) {
  const std::size_t K = bias.size(), D = d.size();
  std::vector<double> z(K);
  for (std::size_t k = 0; k < K; ++k) {
    double s = bias[k];
    for (std::size_t i = 0; i < D; ++i) s += w[k * D + i] * d[i];
    z[k] = s;
  }
  const double top = *std::max_element(z.begin(), z.end());
  double sum = 0;
  for (auto& v : z) sum += (v = std::exp(v - top));
  for (auto& v : z) v /= sum;
  return z;
}

std::vector<double> standardised(const Classifier& c, std::vector<double> d) {
  for (std::size_t i = 0; i < d.size(); ++i)
    d[i] = (d[i] - c.descriptor_mean[i]) / c.descriptor_std[i];
  return d;
}

// Trains one softmax head on standardised descriptors `x` with labels `y` (indices < K).
void train_head(const std::vector<std::vector<double>>& x, const std::vector<int>& y, int K,
                const ClassifierOptions& o, std::vector<double>& weight,
                std::vector<double>& bias) {
  const int D = int(x.front().size());
  Parameter<double> w("w", {K, D}), b("b", {K});
  Rng rng(o.seed ^ 0xc1a551f1ULL);
  const double limit = std::sqrt(6.0 / (K + D));  // Glorot-uniform
  for (auto& v : w.value) v = (2 * rng.uniform() - 1) * limit;
  Adam<double> adam(AdamOptions{o.learning_rate, 0.9, 0.999, 1e-8});
  std::vector<int> order(x.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = int(i);
  long long step = 0;
  const std::vector<Parameter<double>*> params = {&w, &b};
  for (int epoch = 0; epoch < o.epochs; ++epoch) {
    shuffle(order, rng);
    for (std::size_t from = 0; from < order.size(); from += std::size_t(o.batch)) {
      const std::size_t to = std::min(order.size(), from + std::size_t(o.batch));
      w.zero_grad();
      b.zero_grad();
      for (std::size_t k = from; k < to; ++k) {
        const auto& d = x[std::size_t(order[k])];
        auto p = head(w.value, b.value, d);
        p[std::size_t(y[std::size_t(order[k])])] -= 1;  // d(cross-entropy)/dz
        const double scale = 1.0 / double(to - from);
        for (int c = 0; c < K; ++c) {
          b.grad[std::size_t(c)] += scale * p[std::size_t(c)];
          for (int i = 0; i < D; ++i)
            w.grad[std::size_t(c) * D + i] += scale * p[std::size_t(c)] * d[std::size_t(i)];
        }
      }
      const double l1 = o.l1 / double(w.size());
      for (std::size_t i = 0; i < w.size(); ++i)
        w.grad[i] += l1 * (w.value[i] > 0 ? 1.0 : w.value[i] < 0 ? -1.0 : 0.0);
      adam.step(params, ++step);
    }
  }
  weight = w.value;
  bias = b.value;
}

int index_of(const std::vector<std::string>& v, const std::string& s) {
  const auto it = std::find(v.begin(), v.end(), s);
  return it == v.end() ? -1 : int(it - v.begin());
}

int argmax(const std::vector<double>& p) {
  return int(std::max_element(p.begin(), p.end()) - p.begin());
}

// The window set's position channels replaced by `posture` (normalised, channels entries).
void paste_posture(Tensor<float>& x, const std::vector<double>& posture,
                   const motion::FeatureLayout& layout) {
  for (int b = 0; b < x.batch; ++b)
    for (int c = layout.positions; c < layout.root; ++c)
      std::fill(x.sample(b) + std::size_t(c) * x.frames,
                x.sample(b) + std::size_t(c + 1) * x.frames, float(posture[std::size_t(c)]));
}

}  // namespace

Classifier train_classifier(Autoencoder<float>& encoder, const motion::ClipSet& clips,
                            const Split& split, const ClassifierOptions& options) {
  const int C = clips.channels, W = clips.window;
  const auto layout = motion::FeatureLayout::of_channels(C);
  Classifier c;
  std::set<std::string> styles, contents;
  for (int i : split.train) {
    const auto& l = clips.labels[std::size_t(i)];
    if (!l.style.empty() && !l.content.empty())
      styles.insert(l.style), contents.insert(motion::content_kind(l.content));
  }
  if (styles.size() < 2)
    throw std::runtime_error("the classifier needs training windows of two style labels at least");
  c.styles.assign(styles.begin(), styles.end());
  c.contents.assign(contents.begin(), contents.end());

  // Descriptors of a list of windows, with a posture pasted on when given.
  auto describe = [&](const std::vector<int>& idx, const std::vector<double>* posture) {
    std::vector<std::vector<double>> out;
    constexpr std::size_t kBatch = 64;
    Tensor<float> x;
    std::vector<float> mask;
    for (std::size_t from = 0; from < idx.size(); from += kBatch) {
      const std::size_t n = std::min(kBatch, idx.size() - from);
      x.reshape(int(n), C, W);
      mask.resize(n * std::size_t(W));
      for (std::size_t k = 0; k < n; ++k) {
        const motion::Window& w = clips.windows[std::size_t(idx[from + k])];
        std::copy(w.values.begin(), w.values.end(), x.sample(int(k)));
        std::copy(w.mask.begin(), w.mask.end(), mask.begin() + std::ptrdiff_t(k * W));
      }
      if (posture) paste_posture(x, *posture, layout);
      for (auto& d : descriptors(encoder, x, mask)) out.push_back(std::move(d));
    }
    return out;
  };

  std::vector<int> train, style_y, content_y;
  for (int i : split.train) {
    const auto& l = clips.labels[std::size_t(i)];
    if (l.style.empty() || l.content.empty()) continue;
    train.push_back(i);
    style_y.push_back(index_of(c.styles, l.style));
    content_y.push_back(index_of(c.contents, motion::content_kind(l.content)));
  }
  auto x = describe(train, nullptr);
  const std::size_t D = x.front().size();
  c.descriptor = int(D);
  c.descriptor_mean.assign(D, 0.0);
  c.descriptor_std.assign(D, 0.0);
  for (const auto& d : x)
    for (std::size_t i = 0; i < D; ++i) c.descriptor_mean[i] += d[i] / double(x.size());
  for (const auto& d : x)
    for (std::size_t i = 0; i < D; ++i)
      c.descriptor_std[i] += (d[i] - c.descriptor_mean[i]) * (d[i] - c.descriptor_mean[i]);
  for (auto& s : c.descriptor_std) s = std::max(std::sqrt(s / double(x.size())), 1e-6);
  for (auto& d : x) d = standardised(c, std::move(d));
  train_head(x, style_y, int(c.styles.size()), options, c.style_weight, c.style_bias);
  train_head(x, content_y, int(c.contents.size()), options, c.content_weight, c.content_bias);

  // Each style's mean posture over its training windows' real frames (normalised, then stored
  // un-normalised).
  std::vector<std::vector<double>> posture(c.styles.size(), std::vector<double>(std::size_t(C), 0));
  std::vector<double> frames(c.styles.size(), 0);
  for (std::size_t k = 0; k < train.size(); ++k) {
    const motion::Window& w = clips.windows[std::size_t(train[k])];
    const auto s = std::size_t(style_y[k]);
    for (int t = 0; t < W; ++t) {
      if (w.mask[std::size_t(t)] <= 0) continue;
      for (int ch = 0; ch < C; ++ch)
        posture[s][std::size_t(ch)] += w.values[std::size_t(ch) * W + t];
      frames[s] += 1;
    }
  }
  for (std::size_t s = 0; s < posture.size(); ++s)
    for (int ch = 0; ch < C; ++ch) {
      posture[s][std::size_t(ch)] /= std::max(frames[s], 1.0);
      c.posture.push_back(posture[s][std::size_t(ch)] * clips.stats.std[std::size_t(ch)] +
                          clips.stats.mean[std::size_t(ch)]);
    }

  // Held-out takes: the mean of their windows' probabilities.
  std::map<std::string, std::vector<int>> takes;
  for (int i : split.validation) {
    const auto& l = clips.labels[std::size_t(i)];
    if (index_of(c.styles, l.style) >= 0 && index_of(c.contents, motion::content_kind(l.content)) >= 0)
      takes[l.file].push_back(i);
  }
  auto take_vote = [&](const std::vector<std::vector<double>>& ds, const std::vector<double>& w,
                       const std::vector<double>& b) {
    std::vector<double> mean(b.size(), 0.0);
    for (const auto& d : ds) {
      const auto p = head(w, b, standardised(c, d));
      for (std::size_t k = 0; k < p.size(); ++k) mean[k] += p[k] / double(ds.size());
    }
    return argmax(mean);
  };
  int style_right = 0, content_right = 0, posture_right = 0, posture_tries = 0;
  for (const auto& [file, idx] : takes) {
    const auto& l = clips.labels[std::size_t(idx.front())];
    const auto ds = describe(idx, nullptr);
    style_right += take_vote(ds, c.style_weight, c.style_bias) == index_of(c.styles, l.style);
    content_right += take_vote(ds, c.content_weight, c.content_bias) ==
                     index_of(c.contents, motion::content_kind(l.content));
    for (std::size_t s = 0; s < c.styles.size(); ++s) {
      if (c.styles[s] == "normal") continue;
      const auto pd = describe(idx, &posture[s]);
      posture_right += take_vote(pd, c.style_weight, c.style_bias) == int(s);
      ++posture_tries;
    }
  }
  const double n = std::max<double>(1, double(takes.size()));
  c.validation = {{"takes", takes.size()},
                  {"style_accuracy", style_right / n},
                  {"content_accuracy", content_right / n},
                  {"posture_baseline_style_accuracy",
                   posture_tries > 0 ? double(posture_right) / posture_tries : 0.0},
                  {"training_windows", train.size()}};
  return c;
}

void put_classifier(TensorFile& file, const Classifier& c) {
  const auto S = std::int64_t(c.styles.size()), K = std::int64_t(c.contents.size()),
             D = std::int64_t(c.descriptor);
  file.put("classifier.descriptor_mean", {D}, c.descriptor_mean.data());
  file.put("classifier.descriptor_std", {D}, c.descriptor_std.data());
  file.put("classifier.style.weight", {S, D}, c.style_weight.data());
  file.put("classifier.style.bias", {S}, c.style_bias.data());
  file.put("classifier.content.weight", {K, D}, c.content_weight.data());
  file.put("classifier.content.bias", {K}, c.content_bias.data());
  file.put("classifier.posture", {S, std::int64_t(c.posture.size()) / std::max<std::int64_t>(S, 1)},
           c.posture.data());
  file.meta["classifier"] = {
      {"descriptor", "mean and std over time of each encoder hidden unit, standardised"},
      {"styles", c.styles},
      {"contents", c.contents},
      {"validation", c.validation}};
}

std::optional<Classifier> get_classifier(const TensorFile& file, int hidden, int channels) {
  if (!file.meta.contains("classifier")) return std::nullopt;
  const auto& meta = file.meta.at("classifier");
  Classifier c;
  try {
    c.styles = meta.at("styles").get<std::vector<std::string>>();
    c.contents = meta.at("contents").get<std::vector<std::string>>();
    c.validation = meta.value("validation", nlohmann::ordered_json::object());
  } catch (const nlohmann::json::exception& e) {
    throw TensorFileError(file.source() + ": bad classifier header: " + e.what());
  }
  const auto S = std::int64_t(c.styles.size()), K = std::int64_t(c.contents.size()),
             D = 2 * std::int64_t(hidden);
  if (S < 2 || K < 1) throw TensorFileError(file.source() + ": bad classifier labels");
  c.descriptor = int(D);
  c.descriptor_mean = file.values<double>("classifier.descriptor_mean", {D});
  c.descriptor_std = file.values<double>("classifier.descriptor_std", {D});
  c.style_weight = file.values<double>("classifier.style.weight", {S, D});
  c.style_bias = file.values<double>("classifier.style.bias", {S});
  c.content_weight = file.values<double>("classifier.content.weight", {K, D});
  c.content_bias = file.values<double>("classifier.content.bias", {K});
  c.posture = file.values<double>("classifier.posture", {S, channels});
  for (double s : c.descriptor_std)
    if (!(s > 0)) throw TensorFileError(file.source() + ": bad classifier.descriptor_std");
  return c;
}

TakeClass classify_features(Workspace& ws, motion::Features f, const std::string& posture_style) {
  const Model& model = ws.model;
  if (!model.classifier)
    throw std::runtime_error(model.source +
                             ": holds no classifier (motion-train --config "
                             "configs/classifier.json adds one)");
  const Classifier& c = *model.classifier;
  const auto layout = motion::FeatureLayout::of_channels(model.channels);
  if (!posture_style.empty()) {
    const int s = index_of(c.styles, posture_style);
    if (s < 0)
      throw std::runtime_error(model.source + ": the classifier knows no style '" + posture_style +
                               "'");
    for (int t = 0; t < f.frames; ++t)
      for (int ch = layout.positions; ch < layout.root; ++ch)
        f.row(t)[ch] = c.posture[std::size_t(s) * model.channels + std::size_t(ch)];
  }
  auto windows = motion::make_windows(f, 0, model.window, model.window / 2);
  Tensor<float> x(int(windows.size()), model.channels, model.window);
  std::vector<float> mask;
  for (std::size_t b = 0; b < windows.size(); ++b) {
    motion::normalise(windows[b], model.stats);
    std::copy(windows[b].values.begin(), windows[b].values.end(), x.sample(int(b)));
    mask.insert(mask.end(), windows[b].mask.begin(), windows[b].mask.end());
  }
  std::vector<double> style(c.styles.size(), 0.0), content(c.contents.size(), 0.0);
  for (const auto& d : descriptors(ws.autoencoder, x, mask)) {
    const auto sd = standardised(c, d);
    const auto ps = head(c.style_weight, c.style_bias, sd),
               pc = head(c.content_weight, c.content_bias, sd);
    for (std::size_t k = 0; k < ps.size(); ++k) style[k] += ps[k] / double(windows.size());
    for (std::size_t k = 0; k < pc.size(); ++k) content[k] += pc[k] / double(windows.size());
  }
  TakeClass out;
  for (std::size_t k = 0; k < style.size(); ++k) out.style[c.styles[k]] = style[k];
  for (std::size_t k = 0; k < content.size(); ++k) out.content[c.contents[k]] = content[k];
  out.best_style = c.styles[std::size_t(argmax(style))];
  out.best_content = c.contents[std::size_t(argmax(content))];
  return out;
}

nlohmann::ordered_json classify_files(const std::string& model_path,
                                      const std::vector<std::string>& files,
                                      const std::string& posture_style,
                                      const std::string& profiles_dir) {
  const auto model = load_model(model_path, profiles_dir);
  Workspace ws(*model);
  nlohmann::ordered_json out;
  out["model"] = model_path;
  if (!posture_style.empty()) out["posture_style"] = posture_style;
  out["takes"] = nlohmann::ordered_json::array();
  for (const auto& file : files) {
    const auto doc = motion::read_bvh_file(file);
    const auto profile = profile_for_take(*model, doc, file, "", profiles_dir);
    const TakeClass t =
        classify_features(ws, path_from_clip(*model, doc, profile, file).motion, posture_style);
    nlohmann::ordered_json s = nlohmann::ordered_json::object(),
                           k = nlohmann::ordered_json::object();
    for (const auto& [name, p] : t.style) s[name] = p;
    for (const auto& [name, p] : t.content) k[name] = p;
    out["takes"].push_back({{"file", file},
                            {"style", t.best_style},
                            {"style_probabilities", s},
                            {"content", t.best_content},
                            {"content_probabilities", k}});
  }
  return out;
}

}  // namespace strider::synth
