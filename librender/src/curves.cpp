// Curves of one joint over time: world position above, rotation channels below.
#include <array>

#include "chart.h"
#include "strider/render/render.h"

namespace strider::render {

namespace {

const Dash kAxisDash[3] = {Dash::solid, Dash::dashed, Dash::dotted};  // X, Y, Z

struct JointCurves {
  std::vector<double> time;                                   // seconds
  std::array<std::vector<double>, 3> position;                // metres, world X, Y, Z
  std::vector<std::pair<int, std::vector<double>>> rotation;  // per rotation channel: axis, degrees
};

int joint_index(const Take& take, const std::string& joint) {
  const int j = take.doc.find_joint(joint);
  if (j >= 0) return j;
  std::string names;
  for (const auto& b : take.doc.joints)
    if (!b.end_site) names += (names.empty() ? "" : ", ") + b.name;
  throw std::runtime_error(take.label + ": no joint '" + joint + "' (joints: " + names + ")");
}

// Adds or subtracts whole turns so that no step between frames exceeds half a turn: a stored
// angle that wraps from 179 to -179 degrees is a small motion, not a jump across the chart.
void unwrap_degrees(std::vector<double>& v) {
  double shift = 0;
  for (std::size_t i = 1; i < v.size(); ++i) {
    const double raw = v[i] + shift;
    const double step = raw - v[i - 1];
    shift -= 360 * std::round(step / 360);
    v[i] += shift;
  }
}

JointCurves curves_of(const Take& take, int joint, const std::string& profiles_dir) {
  const FigureTrack track = make_track(take, profiles_dir);
  const motion::BvhJoint& b = take.doc.joints[std::size_t(joint)];
  JointCurves c;
  for (int f = 0; f < track.frames; ++f) {
    c.time.push_back(f * track.frame_time);
    const motion::vec3 p = track.at(f)[joint];
    for (int a = 0; a < 3; ++a) c.position[std::size_t(a)].push_back(at(p, a));
  }
  for (std::size_t k = 0; k < b.channels.size(); ++k) {
    if (is_position(b.channels[k])) continue;
    std::vector<double> degrees;
    for (int f = 0; f < take.doc.frame_count; ++f)
      degrees.push_back(take.doc.frame(f)[b.first_channel + int(k)]);
    unwrap_degrees(degrees);
    c.rotation.emplace_back(axis_of(b.channels[k]), std::move(degrees));
  }
  return c;
}

std::vector<LegendEntry> legend_for(const std::vector<Take>& takes, const ChartOptions& options) {
  std::vector<LegendEntry> entries;
  for (std::size_t k = 0; k < takes.size(); ++k)
    entries.push_back(
        {takes[k].label, k < options.colors.size() ? options.colors[k] : default_color(k)});
  entries.push_back({"", kPage});  // a spacer row between the files and the line styles
  for (int a = 0; a < 3; ++a)
    entries.push_back({std::string(1, char('X' + a)) + " axis", kText, kAxisDash[a]});
  return entries;
}

}  // namespace

void render_curves(const std::vector<Take>& takes, const std::string& joint,
                   const ChartOptions& options, const std::string& output) {
  if (takes.empty()) throw std::invalid_argument("curves need at least one take");
  format_for_path(output);
  std::vector<JointCurves> curves;
  for (const auto& take : takes)
    curves.push_back(curves_of(take, joint_index(take, joint), options.profiles_dir));

  std::vector<double> times, positions, degrees;
  for (const auto& c : curves) {
    times.insert(times.end(), c.time.begin(), c.time.end());
    for (const auto& axis : c.position) positions.insert(positions.end(), axis.begin(), axis.end());
    for (const auto& [axis, values] : c.rotation)
      degrees.insert(degrees.end(), values.begin(), values.end());
  }
  if (degrees.empty()) degrees = {0};  // no rotation channels: an empty, labelled panel
  const Axis time_axis = axis_for(times, false);
  const Size size = chart_size(options, {1200, 800});

  render_to_file(output, size.width, size.height, joint + " curves", [&](Canvas& c) {
    const auto legend = legend_for(takes, options);
    const Rect area = panels_area(size, legend_width(c, legend));
    const double gap = 20, half = (area.h - gap) / 2;
    const Plot top{{area.x, area.y, area.w, half}, time_axis, axis_for(positions, false)};
    const Plot bottom{
        {area.x, area.y + half + gap, area.w, half}, time_axis, axis_for(degrees, false)};
    draw_title(c, joint + ": world position and rotation channels");
    draw_axes(c, top, "", "position (m)", false);
    draw_axes(c, bottom, "time (s)", "rotation (degrees)");
    for (std::size_t k = 0; k < curves.size(); ++k) {
      const Rgb colour = legend[k].colour;
      for (std::size_t a = 0; a < 3; ++a)
        draw_series(c, top, curves[k].time, curves[k].position[a], colour, kAxisDash[a]);
      for (const auto& [axis, values] : curves[k].rotation)
        draw_series(c, bottom, curves[k].time, values, colour, kAxisDash[axis]);
    }
    draw_legend(c, area.x + area.w + 20, area.y, legend);
  });
}

}  // namespace strider::render
