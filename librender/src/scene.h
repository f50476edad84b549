#pragma once
// What filmstrips and animations share: one panel of stick figures at one time each (ground
// grid, root path, figure, planted feet), the scale figures are drawn at, and the tracks of the
// takes with their warnings. Private to strider_render.
#include <string>
#include <vector>

#include "canvas.h"
#include "strider/render/render.h"

namespace strider::render {

// One figure in a panel: its track, the frame shown, its colour, and whether the take has
// ended (then it is dimmed and its feet are not marked).
struct SceneFigure {
  const FigureTrack* track = nullptr;
  int frame = 0;
  Rgb colour;
  bool ended = false;
};

// Draws one panel into `cell` at `pixels_per_metre`, centred on the ground point of the first
// figure's path node: the panel ground, a 0.5 m grid, then per figure its root path (walked so
// far strong, the rest faint), the stick figure and its planted feet at its frame; an ended take
// says when it ended. Draws nothing but the panel for no figures.
void draw_scene(Canvas& c, const Rect& cell, const View& view, double pixels_per_metre,
                const std::vector<SceneFigure>& figures);

// Pixels per metre for panels of this size, so that the tallest figure (or 1.8 m) fits with room.
double scene_scale(double cell_w, double cell_h, double tallest_m, const View& view);

// The colour of the k-th take: colours[k] if given, else default_color(k).
Rgb colour_of(const std::vector<Rgb>& colours, std::size_t k);

// "1.23 s".
std::string format_time(double seconds);

// The tracks of the takes (make_track); `warnings` gets one line per take that fits no
// skeleton profile.
std::vector<FigureTrack> make_tracks(const std::vector<Take>& takes,
                                     const std::string& profiles_dir,
                                     const motion::FeatureOptions& contact,
                                     std::vector<std::string>& warnings);

}  // namespace strider::render
