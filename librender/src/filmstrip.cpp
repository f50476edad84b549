// Filmstrips: one row per take, one column per time, a stick figure in every cell.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "scene.h"

namespace strider::render {

namespace {

constexpr double kMargin = 16, kHeader = 34, kRowTitle = 26, kGap = 3;
constexpr int kCellWidth = 200, kCellHeight = 280;

// An orthographic camera: picture right, picture up, and the viewing direction (into the picture).
struct Camera {
  motion::vec3 right, up, forward;
};

Camera camera_for(const View& v) {
  const double a = motion::deg_to_rad(v.azimuth_deg), e = motion::deg_to_rad(v.elevation_deg);
  const motion::vec3 along{std::sin(a), 0, std::cos(a)};
  return {{-std::cos(a), 0, std::sin(a)},
          motion::vec3{0, std::cos(e), 0} + along * std::sin(e),
          along * std::cos(e) - motion::vec3{0, std::sin(e), 0}};
}

// Maps world points (metres) into one cell: `focus` (the figure's ground point) lands on
// (cx, cy), `scale` pixels per metre.
struct Projector {
  Camera camera;
  double scale, cx, cy;
  motion::vec3 focus;
  double x(motion::vec3 p) const { return cx + scale * dot(p - focus, camera.right); }
  double y(motion::vec3 p) const { return cy - scale * dot(p - focus, camera.up); }
  double depth(motion::vec3 p) const { return dot(p - focus, camera.forward); }
};

void line(Canvas& c, const Projector& p, motion::vec3 a, motion::vec3 b) {
  cairo_move_to(c.cr(), p.x(a), p.y(a));
  cairo_line_to(c.cr(), p.x(b), p.y(b));
}

// A 0.5 m grid on the floor around the figure, fixed to the world, so it slides under a moving
// figure.
constexpr int kMaxGridLines = 1000;

void draw_grid(Canvas& c, const Projector& p, const Rect& cell) {
  const double step = 0.5, reach = 0.75 * std::max(cell.w, cell.h) / p.scale + 0.5;
  const double x0 = std::floor((p.focus.x - reach) / step) * step,
               z0 = std::floor((p.focus.z - reach) / step) * step;
  const double x1 = p.focus.x + reach, z1 = p.focus.z + reach;
  // Lines counted from the range (far from the origin x += step would not advance), at most
  // kMaxGridLines a side.
  const double nx = std::floor((x1 - x0) / step), nz = std::floor((z1 - z0) / step);
  const int lines_x = nx >= 0 && nx < kMaxGridLines ? int(nx) : kMaxGridLines;
  const int lines_z = nz >= 0 && nz < kMaxGridLines ? int(nz) : kMaxGridLines;
  for (int i = 0; i <= lines_x; ++i) line(c, p, {x0 + i * step, 0, z0}, {x0 + i * step, 0, z1});
  for (int i = 0; i <= lines_z; ++i) line(c, p, {x0, 0, z0 + i * step}, {x1, 0, z0 + i * step});
  c.set_colour(kGrid);
  c.set_dash(Dash::solid, 1);
  cairo_stroke(c.cr());
}

// The path node's trace on the floor: the part walked so far strong, the rest faint.
void draw_path(Canvas& c, const Projector& p, const FigureTrack& t, int frame) {
  auto trace = [&](int from, int to, double alpha) {
    for (int f = from; f <= to; ++f) {
      const motion::vec3 q = t.at(f)[t.path_node];
      const motion::vec3 ground{q.x, 0, q.z};
      if (f == from)
        cairo_move_to(c.cr(), p.x(ground), p.y(ground));
      else
        cairo_line_to(c.cr(), p.x(ground), p.y(ground));
    }
    c.set_colour(kPath, alpha);
    c.set_dash(Dash::solid, 2);
    cairo_stroke(c.cr());
  };
  trace(frame, t.frames - 1, 0.35);
  trace(0, frame, 0.9);
}

// Bones far from the camera drawn darker than near ones, so left and right limbs separate.
double depth_shade(double depth_m) { return std::clamp(0.80 - 1.2 * depth_m, 0.5, 1.0); }

void draw_figure(Canvas& c, const Projector& p, const FigureTrack& t, int frame, Rgb colour,
                 double alpha) {
  const motion::vec3* pos = t.at(frame);
  struct Segment {
    int node;
    double depth;
  };
  std::vector<Segment> segments;
  for (int n = 0; n < t.nodes; ++n)
    if (t.bone[std::size_t(n)])
      segments.push_back({n, p.depth(lerp(pos[n], pos[t.parents[std::size_t(n)]], 0.5))});
  std::sort(segments.begin(), segments.end(),
            [](const Segment& a, const Segment& b) { return a.depth > b.depth; });
  const double width = std::max(1.5, 0.035 * p.scale);
  for (const Segment& s : segments) {
    line(c, p, pos[t.parents[std::size_t(s.node)]], pos[s.node]);
    c.set_colour(scaled(colour, depth_shade(s.depth)), alpha);
    c.set_dash(Dash::solid, width);
    cairo_stroke(c.cr());
  }
  // The head: a 10 cm circle above the Head joint, along the neck.
  if (t.head >= 0 && t.parents[std::size_t(t.head)] >= 0) {
    const motion::vec3 neck = pos[t.head] - pos[t.parents[std::size_t(t.head)]];
    const double n = length(neck);
    const motion::vec3 centre =
        pos[t.head] + (n > 1e-6 ? neck * (0.1 / n) : motion::vec3{0, 0.1, 0});
    cairo_new_sub_path(c.cr());
    cairo_arc(c.cr(), p.x(centre), p.y(centre), 0.1 * p.scale, 0, 2 * motion::kPi);
    c.set_colour(colour, alpha);
    c.set_dash(Dash::solid, width * 0.8);
    cairo_stroke(c.cr());
  }
}

void draw_planted_feet(Canvas& c, const Projector& p, const FigureTrack& t, int frame) {
  const double radius = std::max(3.0, 0.045 * p.scale);
  for (std::size_t k = 0; k < t.feet.size(); ++k) {
    if (!t.is_planted(frame, k)) continue;
    const motion::vec3 q = t.at(frame)[t.feet[k]];
    cairo_new_sub_path(c.cr());
    cairo_arc(c.cr(), p.x(q), p.y(q), radius, 0, 2 * motion::kPi);
    c.set_colour(kPlanted);
    cairo_fill_preserve(c.cr());
    c.set_colour(kPage);
    c.set_dash(Dash::solid, 1);
    cairo_stroke(c.cr());
  }
}

// The ground point of the figure sits lower in the cell for a side view (room for the body)
// and in the middle for a view from above.
double anchor_fraction(const View& v) {
  return 0.78 - 0.28 * std::clamp(v.elevation_deg, 0.0, 90.0) / 90.0;
}

// Draws the column's cells: one per take, or one for them all when overlaid.
void draw_column(Canvas& c, const FilmstripLayout& layout, const FilmstripOptions& options,
                 const std::vector<FigureTrack>& tracks, std::size_t column) {
  std::vector<SceneFigure> figures;
  for (std::size_t take = 0; take < tracks.size(); ++take) {
    const std::size_t i = layout.index(take, column);
    figures.push_back(
        {&tracks[take], layout.frames[i], colour_of(options.colors, take), layout.ended[i] != 0});
  }
  if (layout.overlay) {
    draw_scene(c, layout.cell(0, column), options.view, layout.pixels_per_metre, figures);
    return;
  }
  for (std::size_t take = 0; take < tracks.size(); ++take)
    draw_scene(c, layout.cell(take, column), options.view, layout.pixels_per_metre,
               {figures[take]});
}

void draw_labels(Canvas& c, const FilmstripLayout& layout, const std::vector<FigureTrack>& tracks,
                 const FilmstripOptions& options) {
  for (std::size_t col = 0; col < layout.times.size(); ++col) {
    const Rect& cell = layout.cells[col];
    c.text(cell.x + cell.w / 2, kHeader - 11, "t = " + format_time(layout.times[col]), 14, kText,
           Align::centre);
  }
  if (layout.overlay) {  // the labels in a row, in their colours
    double x = layout.cells[0].x;
    for (std::size_t take = 0; take < tracks.size(); ++take) {
      c.text(x, layout.cells[0].y - 8, tracks[take].label, 14, colour_of(options.colors, take),
             Align::left, true);
      x += c.text_width(tracks[take].label, 14, true) + 14;
    }
    return;
  }
  for (std::size_t row = 0; row < tracks.size(); ++row) {
    const FigureTrack& t = tracks[row];
    const Rect& first = layout.cell(row, 0);
    const double y = first.y - 8;
    c.text(first.x, y, t.label, 14, colour_of(options.colors, row), Align::left, true);
    char info[128];
    std::snprintf(info, sizeof info, "%.4g fps, %s, %s", 1.0 / t.frame_time,
                  format_time(t.duration()).c_str(),
                  t.profile.empty() ? "no skeleton profile" : ("profile " + t.profile).c_str());
    c.text(first.x + c.text_width(t.label, 14, true) + 12, y, info, 12, kDimText);
  }
}

}  // namespace

Rgb colour_of(const std::vector<Rgb>& colours, std::size_t k) {
  return k < colours.size() ? colours[k] : default_color(k);
}

std::string format_time(double seconds) {
  char s[32];
  std::snprintf(s, sizeof s, "%.2f s", seconds);
  return s;
}

void draw_scene(Canvas& c, const Rect& cell, const View& view, double pixels_per_metre,
                const std::vector<SceneFigure>& figures) {
  cairo_save(c.cr());
  cairo_rectangle(c.cr(), cell.x, cell.y, cell.w, cell.h);
  cairo_clip(c.cr());
  c.fill_rect(cell, kPanel);
  if (!figures.empty()) {
    const FigureTrack& first = *figures.front().track;
    const motion::vec3 root = first.at(figures.front().frame)[first.path_node];
    const Projector p{camera_for(view),
                      pixels_per_metre,
                      cell.x + cell.w / 2,
                      cell.y + cell.h * anchor_fraction(view),
                      {root.x, 0, root.z}};
    draw_grid(c, p, cell);
    for (const SceneFigure& f : figures) draw_path(c, p, *f.track, f.frame);
    double note_y = cell.y + 16;
    for (const SceneFigure& f : figures) {
      draw_figure(c, p, *f.track, f.frame, f.colour, f.ended ? 0.35 : 1.0);
      if (!f.ended) {
        draw_planted_feet(c, p, *f.track, f.frame);
      } else {
        c.text(cell.x + 6, note_y, "ended at " + format_time(f.track->duration()), 11,
               figures.size() > 1 ? f.colour : kDimText);
        note_y += 15;
      }
    }
  }
  cairo_restore(c.cr());
}

double scene_scale(double cell_w, double cell_h, double tallest_m, const View& view) {
  const bool from_above = view.elevation_deg > 60;
  const double world = std::max(from_above ? 2.4 : 2.3, 1.3 * tallest_m);
  return from_above ? std::min(cell_w, cell_h) / world : std::min(cell_h / world, cell_w / 1.5);
}

std::vector<FigureTrack> make_tracks(const std::vector<Take>& takes,
                                     const std::string& profiles_dir,
                                     const motion::FeatureOptions& contact,
                                     std::vector<std::string>& warnings) {
  std::vector<FigureTrack> tracks;
  for (const auto& take : takes) {
    tracks.push_back(make_track(take, profiles_dir, contact));
    if (tracks.back().profile.empty()) {
      char unit[32];
      std::snprintf(unit, sizeof unit, "%g", tracks.back().metres_per_unit);
      warnings.push_back(take.label + ": not a humanoid; units guessed from the height (" + unit +
                         " m per unit), feet not marked");
    }
  }
  return tracks;
}

FilmstripLayout filmstrip_layout(const std::vector<FigureTrack>& tracks,
                                 const FilmstripOptions& options) {
  if (tracks.empty()) throw std::invalid_argument("a filmstrip needs at least one take");
  if (options.times < 1) throw OptionError("--times must be at least 1");
  const auto rows = options.overlay ? 1 : tracks.size(), columns = std::size_t(options.times);
  FilmstripLayout l;
  l.overlay = options.overlay;
  l.width = options.width > 0 ? options.width : int(2 * kMargin) + int(columns) * kCellWidth;
  l.height = options.height > 0 ? options.height
                                : int(kHeader + kMargin) + int(rows) * int(kRowTitle + kCellHeight);
  const double cell_w = (l.width - 2 * kMargin) / double(columns);
  const double cell_h = (l.height - kHeader - kMargin) / double(rows) - kRowTitle;
  if (cell_w - 2 * kGap < 40 || cell_h < 60)
    throw OptionError("a " + std::to_string(l.width) + " x " + std::to_string(l.height) +
                      " picture leaves too little " + "room for " + std::to_string(rows) + " x " +
                      std::to_string(columns) + " figures (each needs 46 x 86 pixels)");

  double longest = 0, tallest = 0;
  for (const auto& t : tracks) {
    longest = std::max(longest, t.duration());
    tallest = std::max(tallest, t.height_m);
  }
  for (std::size_t c = 0; c < columns; ++c)
    l.times.push_back(columns == 1 ? 0 : longest * double(c) / double(columns - 1));

  // One scale for every cell, so that figures compare.
  l.pixels_per_metre = scene_scale(cell_w, cell_h, tallest, options.view);

  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < columns; ++c)
      l.cells.push_back({kMargin + double(c) * cell_w + kGap,
                         kHeader + double(r) * (kRowTitle + cell_h) + kRowTitle, cell_w - 2 * kGap,
                         cell_h});
  for (const FigureTrack& t : tracks)
    for (std::size_t c = 0; c < columns; ++c) {
      l.frames.push_back(t.frame_at(l.times[c]));
      l.ended.push_back(t.ended_at(l.times[c]));
    }
  return l;
}

std::vector<std::string> render_filmstrip(const std::vector<Take>& takes,
                                          const FilmstripOptions& options,
                                          const std::string& output) {
  if (is_animation(format_for_path(output)))  // a wrong format fails before any work
    throw OptionError("a filmstrip is a still picture: write '" + output + "' as .png or .svg");
  std::vector<std::string> warnings;
  const std::vector<FigureTrack> tracks =
      make_tracks(takes, options.profiles_dir, options.contact, warnings);
  std::string title = "strider filmstrip:";
  for (const auto& take : takes) title += " " + take.label;
  const FilmstripLayout layout = filmstrip_layout(tracks, options);
  render_to_file(output, layout.width, layout.height, title, [&](Canvas& c) {
    for (std::size_t col = 0; col < layout.times.size(); ++col)
      draw_column(c, layout, options, tracks, col);
    draw_labels(c, layout, tracks, options);
  });
  return warnings;
}

}  // namespace strider::render
