// The classifier's training (classify.h): its two softmax heads on the frozen encoder's
// descriptors, each style's mean posture, and its held-out verdicts.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include "../classify_parts.h"
#include "strider/common/random.h"
#include "strider/motion/gait.h"
#include "strider/nn/adam.h"
#include "strider/synth/classify.h"
#include "strider/synth/train_config.h"

namespace strider::synth {

using namespace strider::nn;
using namespace classify_parts;

namespace {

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
    if (index_of(c.styles, l.style) >= 0 &&
        index_of(c.contents, motion::content_kind(l.content)) >= 0)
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

}  // namespace strider::synth
