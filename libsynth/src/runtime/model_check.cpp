// The checks a model file passes before any network is built from its header.
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "strider/motion/dataset.h"
#include "strider/synth/model.h"

namespace strider::synth {

namespace {

std::string shape_text(const std::vector<std::int64_t>& s) {
  std::string t = "[";
  for (std::size_t i = 0; i < s.size(); ++i) t += (i ? "," : "") + std::to_string(s[i]);
  return t + "]";
}

bool all_finite(const NamedTensor& t) {
  const std::size_t width = t.dtype == "f64" ? 8 : 4;
  for (std::size_t at = 0; at + width <= t.bytes.size(); at += width) {
    double v;
    if (width == 8) {
      std::memcpy(&v, t.bytes.data() + at, 8);
    } else {
      float f;
      std::memcpy(&f, t.bytes.data() + at, 4);
      v = f;
    }
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace

void check_model_header(const TensorFile& file, const std::string& path) {
  auto fail = [&](const std::string& what) { return TensorFileError(path + ": " + what); };
  const auto& meta = file.meta;
  auto integer = [&](const nlohmann::ordered_json& obj, const char* key, const std::string& where,
                     long long lo, long long hi) {
    if (!obj.is_object() || !obj.contains(key) || !obj.at(key).is_number())
      throw fail("bad model header: " + where + key + " is missing or not a number");
    const double v = obj.at(key).get<double>();
    if (v != std::floor(v) || v < double(lo) || v > double(hi))
      throw fail("bad model header: " + where + key + " = " + obj.at(key).dump() + " is outside [" +
                 std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return int(v);
  };
  const int C = integer(meta, "channels", "", 13, nn::kMaxLayerSize);
  const int W = integer(meta, "window", "", motion::kMinClipWindow, motion::kMaxClipWindow);
  if (W % 2 != 0) throw fail("bad model header: window " + std::to_string(W) + " is odd");
  if (!meta.contains("fps") || !meta.at("fps").is_number() ||
      !(meta.at("fps").get<double>() >= 1 && meta.at("fps").get<double>() <= motion::kMaxClipFps))
    throw fail("bad model header: fps must be a number in [1, " +
               std::to_string(int(motion::kMaxClipFps)) + "]");
  if (meta.contains("canonical_leg_length_m") &&
      !(meta.at("canonical_leg_length_m").is_number() &&
        meta.at("canonical_leg_length_m").get<double>() >= 0 &&
        meta.at("canonical_leg_length_m").get<double>() <= 10))
    throw fail("bad model header: canonical_leg_length_m must be a number in [0, 10] m");
  if (!meta.contains("config") || !meta.at("config").is_object())
    throw fail("bad model header: config is missing");
  const auto& config = meta.at("config");
  const int H = integer(config, "hidden", "config.", 1, nn::kMaxLayerSize);
  const int K = integer(config, "width", "config.", 1, nn::kMaxLayerSize);
  for (const char* key : {"activation", "unpool"})
    if (!config.contains(key) || !config.at(key).is_string())
      throw fail(std::string("bad model header: config.") + key + " is missing or not a string");
  const bool prelu = config.at("activation").get<std::string>() == "prelu";
  // The tensor table must hold what the header describes, before anything is sized by it.
  std::vector<std::pair<std::string, std::vector<std::int64_t>>> expected = {
      {"ae.enc.weight", {H, C, K}}, {"ae.enc.bias", {H}}, {"ae.dec.weight", {C, H, K}},
      {"ae.dec.bias", {C}},         {"stats.mean", {C}},  {"stats.std", {C}}};
  if (prelu) expected.push_back({"ae.act.slope", {H}});
  if (file.has("reg.conv1.weight")) {
    const nn::RegressorConfig rc;
    const std::int64_t c0 = rc.channels[0], c1 = rc.channels[1];
    expected.insert(expected.end(), {{"reg.conv1.weight", {c0, rc.inputs, rc.widths[0]}},
                                     {"reg.conv1.bias", {c0}},
                                     {"reg.conv2.weight", {c1, c0, rc.widths[1]}},
                                     {"reg.conv2.bias", {c1}},
                                     {"reg.conv3.weight", {H, c1, rc.widths[2]}},
                                     {"reg.conv3.bias", {H}}});
    if (file.has("reg.act.slope")) expected.push_back({"reg.act.slope", {H}});
  }
  if (meta.contains("styles")) {
    if (!meta.at("styles").is_object()) throw fail("bad model header: styles is not an object");
    for (const auto& [style, windows] : meta.at("styles").items())
      expected.push_back({"style." + style, {H, H}});
  }
  if (meta.contains("style_kinds")) {
    if (!meta.at("style_kinds").is_object())
      throw fail("bad model header: style_kinds is not an object");
    for (const auto& [style, kinds] : meta.at("style_kinds").items()) {
      if (!kinds.is_object())
        throw fail("bad model header: style_kinds." + style + " is not an object");
      for (const auto& [kind, windows] : kinds.items())
        expected.push_back({"style_kind." + style + "." + kind, {H, H}});
    }
  }
  for (const auto& [name, shape] : expected) {
    if (!file.has(name))
      throw fail("has no tensor '" + name + "' (was it written by another kind of model?)");
    if (file.tensor(name).shape != shape)
      throw fail("tensor '" + name + "' has shape " + shape_text(file.tensor(name).shape) +
                 ", but the header (channels " + std::to_string(C) + ", hidden " +
                 std::to_string(H) + ", width " + std::to_string(K) + ") says " +
                 shape_text(shape));
  }
  for (const auto& t : file.tensors())
    if (!all_finite(t))
      throw fail("tensor '" + t.name + "' holds NaN or Inf values; the model is damaged");
}

}  // namespace strider::synth
