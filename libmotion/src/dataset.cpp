#include "strider/motion/dataset.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace strider {

std::vector<Window> make_windows(const Features& f, int source, int window, int stride) {
  if (window <= 0 || stride <= 0) throw std::invalid_argument("window and stride must be positive");
  std::vector<Window> out;
  if (f.frames == 0) return out;
  const int C = f.channels, root = C - 7;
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
        const bool moving = c >= root && c < root + 3;
        w.values[std::size_t(c) * window + t] = float(real || !moving ? row[c] : 0.0);
      }
      w.mask[std::size_t(t)] = real ? 1.f : 0.f;
    }
    out.push_back(std::move(w));
    if (start + window >= f.frames) break;
  }
  return out;
}

Normalisation compute_normalisation(const std::vector<Window>& windows) {
  if (windows.empty()) throw std::invalid_argument("no windows to normalise");
  const int C = windows[0].channels, root = C - 7;
  Normalisation n;
  n.mean.assign(std::size_t(C), 0.0);
  n.std.assign(std::size_t(C), 1.0);
  std::vector<double> sum(std::size_t(C), 0.0), sq(std::size_t(C), 0.0);
  double count = 0;
  for (const auto& w : windows)
    for (int t = 0; t < w.frames; ++t) {
      if (w.mask[std::size_t(t)] == 0) continue;
      count += 1;
      for (int c = 0; c < C; ++c) {
        const double v = w.values[std::size_t(c) * w.frames + t];
        sum[std::size_t(c)] += v;
        sq[std::size_t(c)] += v * v;
      }
    }
  if (count == 0) throw std::invalid_argument("no real frames to normalise");
  std::vector<double> var(static_cast<std::size_t>(C));
  for (int c = 0; c < C; ++c) {
    n.mean[std::size_t(c)] = sum[std::size_t(c)] / count;
    var[std::size_t(c)] = std::max(0.0, sq[std::size_t(c)] / count - n.mean[std::size_t(c)] * n.mean[std::size_t(c)]);
  }
  double shared = 0;
  for (int c = 0; c < root; ++c) shared += var[std::size_t(c)];
  shared = std::sqrt(shared / root);
  for (int c = 0; c < root; ++c) n.std[std::size_t(c)] = shared > 0 ? shared : 1.0;
  for (int c = root; c < root + 3; ++c) n.std[std::size_t(c)] = var[std::size_t(c)] > 0 ? std::sqrt(var[std::size_t(c)]) : 1.0;
  for (int c = root + 3; c < C; ++c) {
    n.mean[std::size_t(c)] = 0.5;
    n.std[std::size_t(c)] = 0.5;
  }
  return n;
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

}  // namespace strider
