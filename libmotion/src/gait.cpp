#include "strider/motion/gait.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace strider::motion {

namespace {

constexpr int kColumns = 6;
// A contact that starts after at least this many frames off the ground: shorter gaps are
// flicker of the contact labels, not a step.
constexpr int kMinGap = 4;

// Frames (among the real frames 0..n-1) where `contact` goes from off to on after a gap.
std::vector<int> onsets(const std::vector<double>& contact) {
  std::vector<int> out;
  int gap = 0;
  for (std::size_t t = 0; t < contact.size(); ++t) {
    if (contact[t] > 0.5) {
      if (gap >= kMinGap && t > 0) out.push_back(int(t));
      gap = 0;
    } else {
      ++gap;
    }
  }
  return out;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / double(v.size());
}

struct WindowGait {
  double speed = 0, cadence = 0, duty_ankle = 0, duty_toe = 0, toe_lag = 0;
  bool stepping = false;  // both ankles have two onsets, so cadence and toe lag are measured
};

WindowGait measure(const motion::Window& w, double fps) {
  const int W = w.frames;
  const auto layout = motion::FeatureLayout::of_channels(w.channels);
  std::vector<int> real;
  for (int t = 0; t < W; ++t)
    if (w.mask[std::size_t(t)] > 0) real.push_back(t);
  auto channel = [&](int c) {
    std::vector<double> v;
    for (int t : real) v.push_back(w.values[std::size_t(c) * W + t]);
    return v;
  };
  WindowGait g;
  std::vector<double> speed;
  for (int t : real)
    speed.push_back(std::hypot(w.values[std::size_t(layout.root_vx()) * W + t],
                               w.values[std::size_t(layout.root_vz()) * W + t]) *
                    fps);
  g.speed = mean(speed);
  double cadence = 0, lag = 0;
  int lags = 0;
  g.stepping = true;
  for (int foot = 0; foot < 2; ++foot) {
    const auto ankle = channel(layout.contact(2 * foot)),
               toe = channel(layout.contact(2 * foot + 1));
    g.duty_ankle += mean(ankle) / 2;
    g.duty_toe += mean(toe) / 2;
    const auto a = onsets(ankle), b = onsets(toe);
    if (a.size() < 2) {
      g.stepping = false;
      continue;
    }
    const double cycle = double(a.back() - a.front()) / double(a.size() - 1);  // frames
    cadence += fps / cycle / 2;
    for (int start : a) {
      // The toe's first onset within one cycle of the ankle's (toe strikes may also come first:
      // a lag near 1 means "just before the next ankle onset").
      for (int s : b)
        if (s >= start && s < start + cycle) {
          lag += double(s - start) / cycle;
          ++lags;
          break;
        }
    }
  }
  g.cadence = cadence;
  g.toe_lag = lags > 0 ? lag / lags : 0;
  return g;
}

double lerp(double a, double b, double u) { return a + (b - a) * u; }

}  // namespace

GaitBin GaitModel::at(double speed) const {
  if (bins.empty()) throw std::logic_error("gait model without bins");
  if (speed <= bins.front().speed) return bins.front();
  if (speed >= bins.back().speed) return bins.back();
  std::size_t i = 1;
  while (bins[i].speed < speed) ++i;
  const GaitBin &a = bins[i - 1], &b = bins[i];
  const double u = (speed - a.speed) / (b.speed - a.speed);
  GaitBin g;
  g.speed = speed;
  g.cadence = lerp(a.cadence, b.cadence, u);
  g.duty_ankle = lerp(a.duty_ankle, b.duty_ankle, u);
  g.duty_toe = lerp(a.duty_toe, b.duty_toe, u);
  g.toe_lag = lerp(a.toe_lag, b.toe_lag, u);
  g.windows = std::min(a.windows, b.windows);
  return g;
}

std::string content_kind(const std::string& content) {
  return content.substr(0, content.find('-'));
}

GaitModel fit_gait(const motion::ClipSet& clips, const std::vector<int>& windows, double bin_width,
                   int min_windows) {
  GaitModel model;
  std::map<int, std::vector<WindowGait>> bins;
  for (int i : windows) {
    const WindowGait g = measure(clips.windows.at(std::size_t(i)), clips.fps);
    if (!g.stepping || g.speed < model.standing_speed) continue;
    bins[int(std::floor(g.speed / bin_width))].push_back(g);
    const motion::ClipLabel* label =
        std::size_t(i) < clips.labels.size() ? &clips.labels[std::size_t(i)] : nullptr;
    if (label && !label->style.empty() && !label->content.empty()) {
      StyleGait& s = model.styles[label->style][content_kind(label->content)];
      s.speed += g.speed;
      s.cadence += g.cadence;
      ++s.windows;
    }
  }
  for (auto& [style, kinds] : model.styles)
    for (auto& [kind, s] : kinds) {
      s.speed /= s.windows;
      s.cadence /= s.windows;
    }
  // A small data set may fill no bin to min_windows: then every bin counts.
  const bool any_full = std::any_of(
      bins.begin(), bins.end(), [&](const auto& b) { return int(b.second.size()) >= min_windows; });
  for (const auto& [key, gs] : bins) {
    if (any_full && int(gs.size()) < min_windows) continue;
    GaitBin b;
    for (const auto& g : gs) {
      b.speed += g.speed;
      b.cadence += g.cadence;
      b.duty_ankle += g.duty_ankle;
      b.duty_toe += g.duty_toe;
      b.toe_lag += g.toe_lag;
    }
    const double n = double(gs.size());
    b.speed /= n;
    b.cadence /= n;
    b.duty_ankle /= n;
    b.duty_toe /= n;
    b.toe_lag /= n;
    b.windows = int(gs.size());
    model.bins.push_back(b);
  }
  if (model.bins.empty())
    throw std::runtime_error("the gait model found no stepping windows to fit");
  return model;
}

double style_cadence_scale(const GaitModel& gait, const std::string& style,
                           const std::string& kind) {
  const auto s = gait.styles.find(style);
  if (s == gait.styles.end()) return 1.0;
  const auto k = s->second.find(kind);
  if (k == s->second.end() || !(k->second.cadence > 0)) return 1.0;
  const double bins = gait.at(k->second.speed).cadence;
  return bins > 0 ? k->second.cadence / bins : 1.0;
}

std::vector<double> gait_contacts(const GaitModel& gait, const std::vector<double>& speed,
                                  double fps, double cadence_scale) {
  std::vector<double> out(speed.size() * 4, 0.0);
  double phase = 0;  // of the left foot, in cycles
  for (std::size_t t = 0; t < speed.size(); ++t) {
    double* c = out.data() + 4 * t;
    if (speed[t] < gait.standing_speed) {
      std::fill(c, c + 4, 1.0);
      continue;
    }
    const GaitBin g = gait.at(speed[t]);
    for (int foot = 0; foot < 2; ++foot) {
      const double p = phase + 0.5 * foot;
      const double ankle = p - std::floor(p);
      const double toe = (p - g.toe_lag) - std::floor(p - g.toe_lag);
      c[2 * foot] = ankle < g.duty_ankle ? 1.0 : 0.0;
      c[2 * foot + 1] = toe < g.duty_toe ? 1.0 : 0.0;
    }
    phase += cadence_scale * g.cadence / fps;
  }
  return out;
}

void put_gait(TensorFile& file, const GaitModel& gait) {
  std::vector<double> table;
  for (const auto& b : gait.bins)
    table.insert(table.end(),
                 {b.speed, b.cadence, b.duty_ankle, b.duty_toe, b.toe_lag, double(b.windows)});
  file.put("gait", {std::int64_t(gait.bins.size()), kColumns}, table.data());
  nlohmann::ordered_json styles = nlohmann::ordered_json::object();
  for (const auto& [style, kinds] : gait.styles)
    for (const auto& [kind, s] : kinds)
      styles[style][kind] = {
          {"speed_m_s", s.speed}, {"cadence_hz", s.cadence}, {"windows", s.windows}};
  file.meta["gait"] = {
      {"columns", {"speed_m_s", "cadence_hz", "duty_ankle", "duty_toe", "toe_lag", "windows"}},
      {"standing_speed_m_s", gait.standing_speed},
      {"styles", styles}};
}

GaitModel get_gait(const TensorFile& file) {
  if (!file.has("gait") || !file.meta.contains("gait"))
    throw TensorFileError(
        file.source() +
        ": holds no gait model (train the regressor stage to the end with this build)");
  const auto& t = file.tensor("gait");
  if (t.shape.size() != 2 || t.shape[1] != kColumns || t.shape[0] < 1)
    throw TensorFileError(file.source() + ": bad gait tensor");
  const auto v = file.values<double>("gait");
  GaitModel g;
  const auto& meta = file.meta.at("gait");
  g.standing_speed = meta.value("standing_speed_m_s", 0.15);
  if (meta.contains("styles")) {
    if (!meta["styles"].is_object()) throw TensorFileError(file.source() + ": bad gait styles");
    for (const auto& [style, kinds] : meta["styles"].items()) {
      if (!kinds.is_object()) throw TensorFileError(file.source() + ": bad gait styles");
      for (const auto& [kind, s] : kinds.items()) {
        StyleGait sg{s.at("speed_m_s").get<double>(), s.at("cadence_hz").get<double>(),
                     s.at("windows").get<int>()};
        if (!(sg.speed > 0 && sg.speed <= 50) || !(sg.cadence >= 0 && sg.cadence <= 50))
          throw TensorFileError(file.source() + ": bad gait of style " + style + " " + kind);
        g.styles[style][kind] = sg;
      }
    }
  }
  for (std::int64_t i = 0; i < t.shape[0]; ++i) {
    const double* r = v.data() + i * kColumns;
    g.bins.push_back({r[0], r[1], r[2], r[3], r[4], int(r[5])});
    if (i > 0 && !(r[0] > g.bins[std::size_t(i) - 1].speed))
      throw TensorFileError(file.source() + ": gait bins out of order");
  }
  return g;
}

}  // namespace strider::motion
