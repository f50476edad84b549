#include "strider/synth/classify.h"

#include "../classify_parts.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "strider/common/random.h"
#include "strider/motion/profile.h"

#include "strider/motion/gait.h"
#include "strider/synth/model.h"
#include "strider/synth/synth.h"

namespace strider::synth {

using namespace strider::nn;

namespace classify_parts {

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

}  // namespace classify_parts

using namespace classify_parts;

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
