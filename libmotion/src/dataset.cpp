#include "strider/motion/dataset.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "strider/common/random.h"
#include "strider/motion/rotation.h"

namespace strider::motion {

std::vector<Window> make_windows(const Features& f, int source, int window, int stride) {
  if (window <= 0 || stride <= 0) throw std::invalid_argument("window and stride must be positive");
  std::vector<Window> out;
  if (f.frames == 0) return out;
  const int C = f.channels;
  const FeatureLayout layout = FeatureLayout::of_channels(C);
  for (int start = 0;; start += stride) {
    Window w;
    w.source = source;
    w.start = start;
    w.channels = C;
    w.frames = window;
    w.values.assign(std::size_t(C) * window, 0.f);
    w.mask.assign(std::size_t(window), 0.f);
    for (int t = 0; t < window; ++t) {
      const bool real = start + t < f.frames;
      const double* row = f.row(std::min(start + t, f.frames - 1));
      for (int c = 0; c < C; ++c) {
        const bool moving = c >= layout.root && c < layout.contacts;
        w.values[std::size_t(c) * window + t] = float(real || !moving ? row[c] : 0.0);
      }
      w.mask[std::size_t(t)] = real ? 1.f : 0.f;
    }
    out.push_back(std::move(w));
    if (start + window >= f.frames) break;
  }
  return out;
}

Moments window_moments(const std::vector<Window>& windows, std::size_t from, std::size_t to) {
  Moments m;
  if (from >= to) return m;
  const int C = windows[from].channels;
  m.sum.assign(std::size_t(C), 0.0);
  m.squares.assign(std::size_t(C), 0.0);
  for (std::size_t i = from; i < to; ++i) {
    const Window& w = windows[i];
    if (w.channels != C) throw std::invalid_argument("windows of different channel counts");
    for (int t = 0; t < w.frames; ++t) {
      if (w.mask[std::size_t(t)] == 0) continue;
      m.frames += 1;
      for (int c = 0; c < C; ++c) {
        const double v = w.values[std::size_t(c) * w.frames + t];
        m.sum[std::size_t(c)] += v;
        m.squares[std::size_t(c)] += v * v;
      }
    }
  }
  return m;
}

Normalisation normalisation_of(const std::vector<Moments>& moments) {
  if (moments.empty()) throw std::invalid_argument("no windows to normalise");
  const std::size_t C = moments[0].sum.size();
  Moments all;
  all.sum.assign(C, 0.0);
  all.squares.assign(C, 0.0);
  for (const Moments& m : moments) {
    if (m.sum.size() != C || m.squares.size() != C)
      throw std::invalid_argument("moments of different channel counts");
    all.frames += m.frames;
    for (std::size_t c = 0; c < C; ++c) {
      all.sum[c] += m.sum[c];
      all.squares[c] += m.squares[c];
    }
  }
  const double count = all.frames;
  if (count == 0) throw std::invalid_argument("no real frames to normalise");
  const FeatureLayout layout = FeatureLayout::of_channels(int(C));
  const int positions = layout.root;  // the position channels come first
  Normalisation n;
  n.mean.assign(C, 0.0);
  n.std.assign(C, 1.0);
  std::vector<double> var(C);
  for (std::size_t c = 0; c < C; ++c) {
    n.mean[c] = all.sum[c] / count;
    var[c] = std::max(0.0, all.squares[c] / count - n.mean[c] * n.mean[c]);
  }
  double shared = 0;
  for (int c = 0; c < positions; ++c) shared += var[std::size_t(c)];
  shared = std::sqrt(shared / positions);
  for (int c = 0; c < positions; ++c) n.std[std::size_t(c)] = shared > 0 ? shared : 1.0;
  for (int c = layout.root; c < layout.contacts; ++c)
    n.std[std::size_t(c)] = var[std::size_t(c)] > 0 ? std::sqrt(var[std::size_t(c)]) : 1.0;
  for (std::size_t c = std::size_t(layout.contacts); c < C; ++c) {
    n.mean[c] = 0.5;
    n.std[c] = 0.5;
  }
  return n;
}

Normalisation compute_normalisation(const std::vector<Window>& windows) {
  if (windows.empty()) throw std::invalid_argument("no windows to normalise");
  return normalisation_of({window_moments(windows, 0, windows.size())});
}

void normalise(Window& w, const Normalisation& n) {
  for (int c = 0; c < w.channels; ++c)
    for (int t = 0; t < w.frames; ++t) {
      float& v = w.values[std::size_t(c) * w.frames + t];
      v = float((v - n.mean[std::size_t(c)]) / n.std[std::size_t(c)]);
    }
}

void denormalise(Window& w, const Normalisation& n) {
  for (int c = 0; c < w.channels; ++c)
    for (int t = 0; t < w.frames; ++t) {
      float& v = w.values[std::size_t(c) * w.frames + t];
      v = float(v * n.std[std::size_t(c)] + n.mean[std::size_t(c)]);
    }
}

void corrupt_window(Window& w, const std::vector<int>& parents, const Corruption& c) {
  check_corruption(c);
  const int J = int(parents.size());
  if (J < 1 || w.channels != FeatureLayout(J).channels ||
      w.values.size() != std::size_t(w.channels) * std::size_t(w.frames) ||
      w.mask.size() != std::size_t(w.frames))
    throw std::invalid_argument("corrupt_window: the window is not the layout of " +
                                std::to_string(J) + " joints");
  if (parents[0] != -1)
    throw std::invalid_argument("corrupt_window: the first joint must have no parent");
  // below[j]: the joints whose chain to the first passes through j.
  std::vector<std::vector<int>> below(static_cast<std::size_t>(J));
  for (int k = 1; k < J; ++k) {
    if (parents[std::size_t(k)] < 0 || parents[std::size_t(k)] >= k)
      throw std::invalid_argument("corrupt_window: parents must come before their children");
    for (int a = parents[std::size_t(k)]; a >= 0; a = parents[std::size_t(a)])
      below[std::size_t(a)].push_back(k);
  }
  std::vector<int> turning;
  for (int j = 1; j < J; ++j)
    if (!below[std::size_t(j)].empty()) turning.push_back(j);
  std::vector<int> real;
  for (int t = 0; t < w.frames; ++t)
    if (w.mask[std::size_t(t)] > 0) real.push_back(t);
  if (turning.empty() || real.empty()) return;

  const FeatureLayout layout(J);
  auto value = [&](int channel, int t) -> float& {
    return w.values[std::size_t(channel) * std::size_t(w.frames) + std::size_t(t)];
  };
  auto get = [&](int t, int j) {
    const int x = layout.position(j);
    return vec3{value(x, t), value(x + 1, t), value(x + 2, t)};
  };
  auto turn_below = [&](int t, int j, const mat3& r) {
    const vec3 pivot = get(t, j);
    for (int k : below[std::size_t(j)]) {
      const vec3 p = pivot + r * (get(t, k) - pivot);
      const int x = layout.position(k);
      value(x, t) = float(p.x), value(x + 1, t) = float(p.y), value(x + 2, t) = float(p.z);
    }
  };
  SplitMix64 rng(c.seed);
  const double sigma = deg_to_rad(c.noise_degrees);
  if (sigma > 0)
    for (int t : real)
      for (int j : turning) {
        const std::array<double, 3> angles = {sigma * rng.normal(), sigma * rng.normal(),
                                              sigma * rng.normal()};
        turn_below(t, j, mat3_from_euler(EulerOrder::XYZ, angles));
      }
  const int spikes =
      std::min(int(real.size()), int(std::lround(c.spike_share * double(real.size()))));
  const double spike = deg_to_rad(c.spike_degrees);
  for (int i = 0; i < spikes; ++i) {  // a partial Fisher-Yates shuffle: distinct frames
    std::swap(real[std::size_t(i)], real[std::size_t(i) + rng.below(real.size() - std::size_t(i))]);
    const int j = turning[rng.below(turning.size())];
    std::array<double, 3> angles{};
    for (double& a : angles) a = rng.uniform() < 0.5 ? -spike : spike;
    turn_below(real[std::size_t(i)], j, mat3_from_euler(EulerOrder::XYZ, angles));
  }
}

}  // namespace strider::motion

#include "strider/common/tensor_file.h"

namespace strider::motion {

namespace {
// Format 2 added the per-take moments ("stats.takes") and the shard header; format 1 still loads.
constexpr TensorFileKind kClipsKind{{'S', 'T', 'R', 'I', 'D', 'R', 'C', 'L'},
                                    2,
                                    "clip set",
                                    "pass a clips.bin written by motion-prep"};
}  // namespace

namespace {

TensorFile clips_file(const ClipSet& clips) {
  TensorFile file(kClipsKind);
  const auto n = std::int64_t(clips.windows.size()), c = std::int64_t(clips.channels),
             w = std::int64_t(clips.window);
  std::vector<float> values, mask;
  values.reserve(std::size_t(n * c * w));
  mask.reserve(std::size_t(n * w));
  nlohmann::ordered_json labels = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < clips.windows.size(); ++i) {
    const Window& win = clips.windows[i];
    if (win.channels != clips.channels || win.frames != clips.window)
      throw std::invalid_argument("save_clips: window " + std::to_string(i) + " has another shape");
    values.insert(values.end(), win.values.begin(), win.values.end());
    mask.insert(mask.end(), win.mask.begin(), win.mask.end());
    const ClipLabel& l = clips.labels.at(i);
    labels.push_back({{"file", l.file},
                      {"content", l.content},
                      {"style", l.style},
                      {"start", l.start},
                      {"mirrored", l.mirrored},
                      {"source", win.source}});
    if (l.proportions != 0) labels.back()["proportions"] = l.proportions;
  }
  file.meta = {{"kind", "clips"},
               {"profile", clips.profile},
               {"profile_definition", clips.profile_definition},
               {"skeleton", clips.skeleton},
               {"fps", clips.fps},
               {"window", clips.window},
               {"stride", clips.stride},
               {"channels", clips.channels},
               {"config", clips.config},
               {"labels", labels}};
  file.put("windows", {n, c, w}, values.data());
  file.put("mask", {n, w}, mask.data());
  file.put("stats.mean", {c}, clips.stats.mean.data());
  file.put("stats.std", {c}, clips.stats.std.data());
  if (!clips.take_moments.empty()) {
    std::vector<double> takes;
    for (const Moments& m : clips.take_moments) {
      if (m.sum.size() != std::size_t(c) || m.squares.size() != std::size_t(c))
        throw std::invalid_argument("save_clips: take moments of another channel count");
      takes.push_back(m.frames);
      takes.insert(takes.end(), m.sum.begin(), m.sum.end());
      takes.insert(takes.end(), m.squares.begin(), m.squares.end());
    }
    file.put("stats.takes", {std::int64_t(clips.take_moments.size()), 1 + 2 * c}, takes.data());
  }
  if (clips.shard.count > 0)
    file.meta["shard"] = {{"index", clips.shard.index},
                          {"count", clips.shard.count},
                          {"first_take", clips.shard.first_take},
                          {"takes", clips.shard.takes}};
  return file;
}

}  // namespace

void save_clips(const ClipSet& clips, const std::string& path) { clips_file(clips).save(path); }
std::string serialize_clips(const ClipSet& clips) { return clips_file(clips).serialize(); }

namespace {

std::string shape_text(const std::vector<std::int64_t>& s) {
  std::string t = "[";
  for (std::size_t i = 0; i < s.size(); ++i) t += (i ? "," : "") + std::to_string(s[i]);
  return t + "]";
}

std::string short_number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

// Checks the header of a loaded clip set against the feature layout and the tensors actually
// present, before anything is sized by it.
void check_clip_header(const TensorFile& file, const std::string& path) {
  auto fail = [&](const std::string& what) { return TensorFileError(path + ": " + what); };
  const auto& meta = file.meta;
  for (const char* key : {"fps", "window", "stride", "channels"})
    if (!meta.contains(key) || !meta.at(key).is_number())
      throw fail(std::string("bad clip set header: '") + key + "' is missing or not a number");
  if (!meta.contains("labels") || !meta.at("labels").is_array())
    throw fail("bad clip set header: 'labels' is missing or not an array");
  const double fps = meta.at("fps").get<double>();
  if (!std::isfinite(fps) || fps <= 0 || fps > kMaxClipFps)
    throw fail("clip set fps " + short_number(fps) + " is outside (0, " +
               std::to_string(int(kMaxClipFps)) + "]");
  const auto window = meta.at("window").get<double>(), stride = meta.at("stride").get<double>(),
             channels = meta.at("channels").get<double>();
  if (window != std::floor(window) || window < kMinClipWindow || window > kMaxClipWindow ||
      std::fmod(window, 2) != 0)
    throw fail("clip set window " + short_number(window) +
               " must be an even number of frames in [" + std::to_string(kMinClipWindow) + ", " +
               std::to_string(kMaxClipWindow) + "] (the networks pool pairs of frames)");
  if (stride != std::floor(stride) || stride < 1 || stride > window)
    throw fail("clip set stride " + short_number(stride) + " must be in [1, window]");
  // The feature layout: 3 (J + 1) positions, 3 root-motion channels and 4 contacts.
  int joints = -1;
  if (meta.contains("profile_definition") && meta.at("profile_definition").is_object() &&
      meta.at("profile_definition").contains("joints") &&
      meta.at("profile_definition").at("joints").is_array())
    joints = int(meta.at("profile_definition").at("joints").size());
  const int layout = joints >= 1 ? FeatureLayout(joints).channels : -1;
  if (layout > 0 && channels != layout)
    throw fail("clip set channels " + std::to_string(std::int64_t(channels)) +
               " do not match its profile's feature layout: 3 * (" + std::to_string(joints) +
               " joints + 1) + 7 = " + std::to_string(layout));
  // Without a profile: any layout of 1 to kMaxLayoutJoints joints.
  constexpr int kMaxLayoutJoints = 10000;
  if (layout < 0 && (channels != std::floor(channels) || channels < FeatureLayout(1).channels ||
                     std::fmod(channels - FeatureLayout::kTrajectoryChannels, 3) != 0 ||
                     channels > FeatureLayout(kMaxLayoutJoints).channels))
    throw fail("clip set channels " + std::to_string(std::int64_t(channels)) +
               " are not a feature layout 3 * (J + 1) + 7 with J >= 1 joints");
  const auto n = std::int64_t(meta.at("labels").size()), c = std::int64_t(channels),
             w = std::int64_t(window);
  const std::vector<std::pair<const char*, std::vector<std::int64_t>>> expected = {
      {"windows", {n, c, w}}, {"mask", {n, w}}, {"stats.mean", {c}}, {"stats.std", {c}}};
  for (const auto& [name, shape] : expected) {
    if (!file.has(name)) throw fail(std::string("clip set has no tensor '") + name + "'");
    const auto& actual = file.tensor(name).shape;
    if (actual != shape)
      throw fail(std::string("clip set tensor '") + name + "' has shape " + shape_text(actual) +
                 ", but its header (" + std::to_string(n) + " labels, " + std::to_string(c) +
                 " channels, window " + std::to_string(w) + ") says " + shape_text(shape));
  }
}

void check_clip_values(const std::vector<float>& values, const std::vector<float>& mask,
                       const Normalisation& stats, const std::string& path) {
  for (float v : values)
    if (!std::isfinite(v)) throw TensorFileError(path + ": clip set windows hold NaN or Inf");
  for (float m : mask)
    if (!(m >= 0 && m <= 1)) throw TensorFileError(path + ": clip set mask is not within [0, 1]");
  for (std::size_t i = 0; i < stats.mean.size(); ++i)
    if (!std::isfinite(stats.mean[i]) || !std::isfinite(stats.std[i]) || !(stats.std[i] > 0))
      throw TensorFileError(path + ": clip set statistics of channel " + std::to_string(i) +
                            " are not finite with a positive std");
}

// The per-take moments and the shard header (format 2): finite, of the set's channels, one row per
// take its windows come from.
void read_take_moments(const TensorFile& file, const std::string& path, ClipSet& clips) {
  auto fail = [&](const std::string& what) { return TensorFileError(path + ": " + what); };
  if (file.meta.contains("shard")) {
    const auto& s = file.meta.at("shard");
    clips.shard = {s.at("index").get<int>(), s.at("count").get<int>(),
                   s.at("first_take").get<int>(), s.at("takes").get<int>()};
    if (clips.shard.count < 1 || clips.shard.index < 0 || clips.shard.index >= clips.shard.count ||
        clips.shard.first_take < 0 || clips.shard.first_take > clips.shard.takes)
      throw fail("bad clip set header: 'shard' is not a shard K of N");
  }
  if (!file.has("stats.takes")) {
    if (clips.shard.count > 0) throw fail("clip set shard has no tensor 'stats.takes'");
    return;
  }
  const auto& shape = file.tensor("stats.takes").shape;
  const std::int64_t c = clips.channels;
  if (shape.size() != 2 || shape[1] != 1 + 2 * c)
    throw fail("clip set tensor 'stats.takes' has shape " + shape_text(shape) + ", not [takes, " +
               std::to_string(1 + 2 * c) + "]");
  const auto rows = file.values<double>("stats.takes");
  for (double v : rows)
    if (!std::isfinite(v)) throw fail("clip set statistics 'stats.takes' hold NaN or Inf");
  const int first = clips.shard.first_take, takes = int(shape[0]);
  if (clips.shard.count > 0 && first + takes > clips.shard.takes)
    throw fail("clip set shard holds more takes than its header's " +
               std::to_string(clips.shard.takes));
  for (const Window& w : clips.windows)
    if (w.source < first || w.source >= first + takes)
      throw fail("clip set window of take " + std::to_string(w.source) +
                 " has no row in 'stats.takes' (takes " + std::to_string(first) + " to " +
                 std::to_string(first + takes - 1) + ")");
  for (int t = 0; t < takes; ++t) {
    const double* row = rows.data() + std::size_t(t) * std::size_t(1 + 2 * c);
    clips.take_moments.push_back({row[0], std::vector<double>(row + 1, row + 1 + c),
                                  std::vector<double>(row + 1 + c, row + 1 + 2 * c)});
  }
}

ClipSet clips_of(const TensorFile& file, const std::string& path) {
  check_clip_header(file, path);
  ClipSet clips;
  try {
    clips.profile = file.meta.at("profile").get<std::string>();
    clips.profile_definition = file.meta.value("profile_definition", nlohmann::ordered_json());
    clips.skeleton = file.meta.value("skeleton", "");
    clips.fps = file.meta.at("fps").get<double>();
    clips.window = file.meta.at("window").get<int>();
    clips.stride = file.meta.at("stride").get<int>();
    clips.channels = file.meta.at("channels").get<int>();
    clips.config = file.meta.at("config");
    const auto& labels = file.meta.at("labels");
    const auto n = std::int64_t(labels.size()), c = std::int64_t(clips.channels),
               w = std::int64_t(clips.window);
    const auto values = file.values<float>("windows", {n, c, w});
    const auto mask = file.values<float>("mask", {n, w});
    clips.stats.mean = file.values<double>("stats.mean", {c});
    clips.stats.std = file.values<double>("stats.std", {c});
    check_clip_values(values, mask, clips.stats, path);
    for (std::int64_t i = 0; i < n; ++i) {
      const auto& l = labels.at(std::size_t(i));
      if (l.at("start").get<int>() < 0 || l.at("source").get<int>() < 0 ||
          l.value("proportions", 0) < 0)
        throw TensorFileError(path + ": clip set label " + std::to_string(i) +
                              " has a negative start, source or proportions");
      clips.labels.push_back({l.at("file").get<std::string>(), l.at("content").get<std::string>(),
                              l.at("style").get<std::string>(), l.at("start").get<int>(),
                              l.at("mirrored").get<bool>(), l.value("proportions", 0)});
      Window win;
      win.source = l.at("source").get<int>();
      win.start = clips.labels.back().start;
      win.channels = clips.channels;
      win.frames = clips.window;
      win.values.assign(values.begin() + i * c * w, values.begin() + (i + 1) * c * w);
      win.mask.assign(mask.begin() + i * w, mask.begin() + (i + 1) * w);
      clips.windows.push_back(std::move(win));
    }
    read_take_moments(file, path, clips);
  } catch (const nlohmann::json::exception& e) {
    throw TensorFileError(path + ": bad clip set header: " + e.what());
  }
  return clips;
}

}  // namespace

ClipSet load_clips(const std::string& path) {
  TensorFile file(kClipsKind);
  file.load(path);
  return clips_of(file, path);
}

ClipSet parse_clips(const std::string& bytes, const std::string& source) {
  TensorFile file(kClipsKind);
  file.parse(bytes, source);
  return clips_of(file, source);
}

double padding_share(const ClipSet& clips) {
  double real = 0, all = 0;
  for (const auto& w : clips.windows)
    for (float m : w.mask) real += m, all += 1;
  return all > 0 ? 1 - real / all : 0.0;
}

}  // namespace strider::motion
