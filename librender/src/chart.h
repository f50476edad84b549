#pragma once
// Line charts: axes with ticks and labels, series, legends. Private to strider_render.
#include <string>
#include <vector>

#include "canvas.h"

namespace strider::render {

struct Axis {
  double lo = 0, hi = 1;
  bool log = false;
};

// A chart panel: data coordinates mapped into `area` (pixels).
struct Plot {
  Rect area;
  Axis x, y;
  double px(double v) const;
  double py(double v) const;
};

// The range of the finite values (positive ones for a log axis), padded by 5% (a factor on a
// log axis); a single value gets a unit-wide range. Values may hold several series.
Axis axis_for(const std::vector<double>& values, bool log);
// Tick positions: 1, 2 or 5 times a power of ten, about `target` of them (linear); powers of
// ten, with 2 and 5 times them when the range is short (log).
std::vector<double> ticks_for(const Axis& axis, int target);

// Panel background, grid lines at the ticks, tick labels, and the axis titles (the y title
// turned upright along the left side). `x_labels` false leaves out the x tick labels and title.
void draw_axes(Canvas& c, const Plot& p, const std::string& x_title, const std::string& y_title,
               bool x_labels = true);
// A polyline through (xs[i], ys[i]), broken at NaN (and at values <= 0 on a log axis), clipped
// to the panel.
void draw_series(Canvas& c, const Plot& p, const std::vector<double>& xs,
                 const std::vector<double>& ys, Rgb colour, Dash dash, double width = 2);

// A chart's size in pixels: the options' (0 taking the default), at least 400 x 300; throws
// OptionError for less.
struct Size {
  int width, height;
};
Size chart_size(const ChartOptions& options, Size fallback);
// What a chart of `size` leaves for its panels: a title on top, room for tick labels and axis
// titles left and below, and a legend `legend_w` wide on the right. Throws OptionError when
// the legend leaves the panels less than 150 pixels.
Rect panels_area(Size size, double legend_w);
// The chart's title, top left.
void draw_title(Canvas& c, const std::string& title);

struct LegendEntry {
  std::string text;
  Rgb colour;
  Dash dash = Dash::solid;
};
inline constexpr double kLegendSize = 13;
// The width a legend of these entries needs.
double legend_width(Canvas& c, const std::vector<LegendEntry>& entries);
double legend_height(const std::vector<LegendEntry>& entries);
// The legend with its top left corner at (x, y): a line sample and the text per entry (an
// entry without text is an empty spacer row). `boxed` puts it on a panel-coloured box, for a
// legend inside a plot.
void draw_legend(Canvas& c, double x, double y, const std::vector<LegendEntry>& entries,
                 bool boxed = false);

}  // namespace strider::render
