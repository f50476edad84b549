// Training curves: the loss CSVs that motion-train writes, drawn against epoch.
#include <charconv>
#include <cmath>

#include "chart.h"
#include "strider/common/fileio.h"
#include "strider/render/render.h"

namespace strider::render {

namespace {

std::string trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return std::string(s);
}

std::vector<std::string> split_fields(std::string_view line) {
  std::vector<std::string> fields;
  for (std::size_t start = 0;;) {
    const auto comma = line.find(',', start);
    fields.push_back(trim(line.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  for (std::size_t start = 0; start < text.size();) {
    const auto end = text.find('\n', start);
    lines.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    start = end == std::string::npos ? text.size() : end + 1;
  }
  return lines;
}

// A field as a number; an empty field or "nan" is a missing value (a run without validation).
double parse_field(const std::string& field, const std::string& column, const std::string& where) {
  if (field.empty() || field == "nan" || field == "NaN") return NAN;
  double v = 0;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
  if (ec != std::errc() || end != field.data() + field.size() || !std::isfinite(v))
    throw std::runtime_error(where + ": expected a number for " + column + ", found '" + field +
                             "'");
  return v;
}

int column_index(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return int(i);
  return -1;
}

}  // namespace

LossCurve read_loss_csv(const std::string& path) {
  std::string text;
  try {
    text = read_text_file(path, kMaxLossCsvBytes);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  const auto lines = split_lines(text);
  const auto header = lines.empty() ? std::vector<std::string>{} : split_fields(lines[0]);
  const int epoch = column_index(header, "epoch"), train = column_index(header, "train_loss");
  const int validation = column_index(header, "validation_loss");
  if (epoch < 0 || train < 0)
    throw std::runtime_error(
        path +
        ":1: expected a header naming the columns epoch and train_loss (as motion-train "
        "writes), found '" +
        (lines.empty() ? "" : trim(lines[0])) + "'");
  LossCurve curve;
  curve.label = base_name(path);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (trim(lines[i]).empty()) continue;
    const std::string where = path + ":" + std::to_string(i + 1);
    const auto fields = split_fields(lines[i]);
    if (fields.size() != header.size())
      throw std::runtime_error(where + ": expected " + std::to_string(header.size()) +
                               " comma-separated values, found " + std::to_string(fields.size()));
    curve.epoch.push_back(parse_field(fields[std::size_t(epoch)], "epoch", where));
    if (std::isnan(curve.epoch.back())) throw std::runtime_error(where + ": the epoch is missing");
    curve.train.push_back(parse_field(fields[std::size_t(train)], "train_loss", where));
    curve.validation.push_back(
        validation < 0 ? NAN
                       : parse_field(fields[std::size_t(validation)], "validation_loss", where));
  }
  if (curve.epoch.empty()) throw std::runtime_error(path + ": no loss rows after the header");
  return curve;
}

bool loss_uses_log_scale(const std::vector<LossCurve>& curves) {
  double lo = INFINITY, hi = 0;
  for (const auto& c : curves)
    for (const auto* series : {&c.train, &c.validation})
      for (double v : *series)
        if (std::isfinite(v) && v > 0) {
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
  return hi > 10 * lo;
}

void render_loss(const std::vector<LossCurve>& curves, const ChartOptions& options,
                 const std::string& output) {
  if (curves.empty()) throw std::invalid_argument("a loss chart needs at least one curve");
  format_for_path(output);
  const bool log = loss_uses_log_scale(curves);
  std::vector<double> epochs, losses;
  for (const auto& c : curves) {
    epochs.insert(epochs.end(), c.epoch.begin(), c.epoch.end());
    losses.insert(losses.end(), c.train.begin(), c.train.end());
    losses.insert(losses.end(), c.validation.begin(), c.validation.end());
  }
  const Axis x = axis_for(epochs, false), y = axis_for(losses, log);
  const Size size = chart_size(options, {1000, 600});

  std::vector<LegendEntry> legend;
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const Rgb colour = k < options.colors.size() ? options.colors[k] : default_color(k);
    legend.push_back({curves[k].label + ": training", colour, Dash::solid});
    legend.push_back({curves[k].label + ": validation", colour, Dash::dashed});
  }
  render_to_file(output, size.width, size.height, "training loss", [&](Canvas& c) {
    // The legend goes inside, top right: losses fall, so that corner is where the curves are not.
    const Plot plot{panels_area(size, 0), x, y};
    draw_title(c, "Training and validation loss");
    draw_axes(c, plot, "epoch", log ? "loss (log scale)" : "loss");
    for (std::size_t k = 0; k < curves.size(); ++k) {
      draw_series(c, plot, curves[k].epoch, curves[k].train, legend[2 * k].colour, Dash::solid);
      draw_series(c, plot, curves[k].epoch, curves[k].validation, legend[2 * k].colour,
                  Dash::dashed);
    }
    draw_legend(c, plot.area.x + plot.area.w - legend_width(c, legend) - 10, plot.area.y + 10,
                legend, true);
  });
}

}  // namespace strider::render
