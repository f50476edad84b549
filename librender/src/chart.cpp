#include "chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace strider::render {

namespace {

double to_axis(const Axis& a, double v) { return a.log ? std::log10(v) : v; }

bool drawable(const Axis& a, double v) { return std::isfinite(v) && (!a.log || v > 0); }

// 1, 2 or 5 times a power of ten, the nearest to `raw`.
double nice_step(double raw) {
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / power;
  return power * (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10);
}

std::string tick_text(double v, const Axis& axis, const std::vector<double>& ticks) {
  char s[32];
  if (axis.log) {
    std::snprintf(s, sizeof s, "%g", v);
    return s;
  }
  // As many decimals as the step between ticks needs.
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1;
  const int decimals = std::clamp(int(-std::floor(std::log10(step) + 1e-9)), 0, 6);
  std::snprintf(s, sizeof s, "%.*f", decimals, std::fabs(v) < step * 1e-6 ? 0.0 : v);
  return s;
}

}  // namespace

double Plot::px(double v) const {
  const double t = (to_axis(x, v) - to_axis(x, x.lo)) / (to_axis(x, x.hi) - to_axis(x, x.lo));
  return area.x + t * area.w;
}

double Plot::py(double v) const {
  const double t = (to_axis(y, v) - to_axis(y, y.lo)) / (to_axis(y, y.hi) - to_axis(y, y.lo));
  return area.y + area.h - t * area.h;
}

Axis axis_for(const std::vector<double>& values, bool log) {
  Axis a;
  a.log = log;
  double lo = INFINITY, hi = -INFINITY;
  for (double v : values)
    if (drawable(a, v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (!(lo <= hi)) throw std::invalid_argument("a chart needs at least one finite value");
  if (log) {
    a.lo = lo / 1.15;
    a.hi = hi * 1.15;
    return a;
  }
  if (hi - lo < 1e-12 * std::max(1.0, std::fabs(hi))) {
    // Widened by at least a few units in the last place, so the range is never empty.
    const double w = std::max(0.5, std::fabs(hi) * 1e-9);
    lo -= w;
    hi += w;
  }
  const double pad = 0.05 * (hi - lo);
  a.lo = lo - pad;
  a.hi = hi + pad;
  return a;
}

std::vector<double> ticks_for(const Axis& a, int target) {
  std::vector<double> ticks;
  if (a.log) {
    const int first = int(std::floor(std::log10(a.lo))), last = int(std::ceil(std::log10(a.hi)));
    const bool fine = last - first <= 3;
    for (int e = first; e <= last; ++e)
      for (double m : {1.0, 2.0, 5.0}) {
        const double v = m * std::pow(10.0, e);
        if ((m == 1 || fine) && v >= a.lo && v <= a.hi) ticks.push_back(v);
      }
    return ticks;
  }
  const double step = nice_step((a.hi - a.lo) / std::max(target, 1));
  if (!(step > 0) || !std::isfinite(step)) return ticks;
  // Multiples of the step, counted in integers so that rounding does not accumulate, and at
  // most kMaxTicks of them (far from zero k + 1 may not advance).
  constexpr int kMaxTicks = 1000;
  const double first = std::ceil(a.lo / step);
  for (int i = 0; i < kMaxTicks && (first + i) * step <= a.hi + step * 1e-9; ++i)
    ticks.push_back((first + i) * step);
  return ticks;
}

void draw_axes(Canvas& c, const Plot& p, const std::string& x_title, const std::string& y_title,
               bool x_labels) {
  c.fill_rect(p.area, kPanel);
  const auto xt = ticks_for(p.x, std::max(2, int(p.area.w / 90)));
  const auto yt = ticks_for(p.y, std::max(2, int(p.area.h / 50)));
  c.set_dash(Dash::solid, 1);
  c.set_colour(kGrid);
  for (double v : xt) {
    cairo_move_to(c.cr(), std::round(p.px(v)) + 0.5, p.area.y);
    cairo_line_to(c.cr(), std::round(p.px(v)) + 0.5, p.area.y + p.area.h);
  }
  for (double v : yt) {
    cairo_move_to(c.cr(), p.area.x, std::round(p.py(v)) + 0.5);
    cairo_line_to(c.cr(), p.area.x + p.area.w, std::round(p.py(v)) + 0.5);
  }
  cairo_stroke(c.cr());
  c.set_colour(kDimText);
  cairo_rectangle(c.cr(), p.area.x + 0.5, p.area.y + 0.5, p.area.w - 1, p.area.h - 1);
  cairo_stroke(c.cr());

  for (double v : yt)
    c.text(p.area.x - 8, p.py(v) + 4, tick_text(v, p.y, yt), 12, kDimText, Align::right);
  if (x_labels) {
    for (double v : xt)
      c.text(p.px(v), p.area.y + p.area.h + 18, tick_text(v, p.x, xt), 12, kDimText, Align::centre);
    c.text(p.area.x + p.area.w / 2, p.area.y + p.area.h + 40, x_title, 14, kText, Align::centre);
  }
  // The y title reads bottom to top along the left side, clear of the widest tick label.
  double widest = 0;
  for (double v : yt) widest = std::max(widest, c.text_width(tick_text(v, p.y, yt), 12));
  cairo_save(c.cr());
  cairo_translate(c.cr(), p.area.x - widest - 18, p.area.y + p.area.h / 2);
  cairo_rotate(c.cr(), -motion::kPi / 2);
  c.text(0, 0, y_title, 14, kText, Align::centre);
  cairo_restore(c.cr());
}

void draw_series(Canvas& c, const Plot& p, const std::vector<double>& xs,
                 const std::vector<double>& ys, Rgb colour, Dash dash, double width) {
  cairo_save(c.cr());
  cairo_rectangle(c.cr(), p.area.x, p.area.y, p.area.w, p.area.h);
  cairo_clip(c.cr());
  bool drawing = false;
  std::size_t points = 0;
  for (std::size_t i = 0; i < std::min(xs.size(), ys.size()); ++i) {
    if (!drawable(p.x, xs[i]) || !drawable(p.y, ys[i])) {
      drawing = false;
      continue;
    }
    if (drawing)
      cairo_line_to(c.cr(), p.px(xs[i]), p.py(ys[i]));
    else
      cairo_move_to(c.cr(), p.px(xs[i]), p.py(ys[i]));
    drawing = true;
    ++points;
  }
  // A lone point would draw nothing as a line: mark every point instead when there are few.
  if (points <= 2)
    for (std::size_t i = 0; i < std::min(xs.size(), ys.size()); ++i)
      if (drawable(p.x, xs[i]) && drawable(p.y, ys[i])) {
        cairo_new_sub_path(c.cr());
        cairo_arc(c.cr(), p.px(xs[i]), p.py(ys[i]), width + 1, 0, 2 * motion::kPi);
      }
  c.set_colour(colour);
  c.set_dash(dash, width);
  cairo_stroke(c.cr());
  cairo_restore(c.cr());
}

Size chart_size(const ChartOptions& options, Size fallback) {
  const Size s{options.width > 0 ? options.width : fallback.width,
               options.height > 0 ? options.height : fallback.height};
  if (s.width < 400 || s.height < 300)
    throw OptionError("a chart needs at least 400 x 300 pixels, not " + std::to_string(s.width) +
                      " x " + std::to_string(s.height));
  return s;
}

Rect panels_area(Size size, double legend_w) {
  const double left = 96, top = 52, bottom = 58, right = legend_w + 28;
  const Rect area{left, top, size.width - left - right, size.height - top - bottom};
  if (area.w < 150)
    throw OptionError("a chart " + std::to_string(size.width) +
                      " pixels wide leaves no room beside its legend (" +
                      std::to_string(int(legend_w)) + " pixels); give a larger --width");
  return area;
}

void draw_title(Canvas& c, const std::string& title) {
  c.text(24, 30, title, 17, kText, Align::left, true);
}

double legend_width(Canvas& c, const std::vector<LegendEntry>& entries) {
  double w = 0;
  for (const auto& e : entries) w = std::max(w, c.text_width(e.text, kLegendSize));
  return w + 48;
}

double legend_height(const std::vector<LegendEntry>& entries) {
  return (kLegendSize + 9) * double(entries.size());
}

void draw_legend(Canvas& c, double x, double y, const std::vector<LegendEntry>& entries,
                 bool boxed) {
  const double row = kLegendSize + 9;
  if (boxed) {
    const Rect box{x, y, legend_width(c, entries), legend_height(entries)};
    c.fill_rect(box, kPanel, 0.9);
    c.set_colour(kGrid);
    c.set_dash(Dash::solid, 1);
    cairo_rectangle(c.cr(), box.x + 0.5, box.y + 0.5, box.w - 1, box.h - 1);
    cairo_stroke(c.cr());
  }
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (entries[i].text.empty()) continue;  // a spacer row
    const double cy = y + row * double(i) + row / 2;
    cairo_move_to(c.cr(), x + 4, cy);
    cairo_line_to(c.cr(), x + 32, cy);
    c.set_colour(entries[i].colour);
    c.set_dash(entries[i].dash, 2.5);
    cairo_stroke(c.cr());
    c.text(x + 40, cy + kLegendSize * 0.35, entries[i].text, kLegendSize, kText);
  }
  c.set_dash(Dash::solid, 1);
}

}  // namespace strider::render
