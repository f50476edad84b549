#pragma once
// A browser viewer of BVH takes (motion-view): one self-contained HTML page that plays the takes
// with three.js, offline (file://, no network), so it can be mailed or attached to a report.
//
// The page embeds, per take, the joint names, parents, the file's channels per joint, the frame
// count and time, and the world position of every joint and End Site in every frame, in metres,
// Y up, from our forward kinematics (kinematics.h) as the filmstrips draw them (render.h's
// make_track: the fitting skeleton profile's unit, else the unit guessed from the standing
// height, info.h); also the planted-foot flags and the root path of make_track. three.js and its
// OrbitControls addon are embedded at build time (libview/web-deps/node_modules, `npm ci`),
// gzip-compressed and base64-encoded; the page inflates them (DecompressionStream) and imports them
// from Blob URLs, since a file:// page cannot import sibling files.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "strider/motion/features.h"
#include "strider/render/render.h"

namespace strider::view {

// A bad option (an output that does not end in .html): the tools map it to exit code 2.
class OptionError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Whether this build embedded three.js (it needs libview/web-deps/node_modules from
// scripts/dev/setup.sh when it was configured). Without it write_view throws.
bool player_available();
// The three.js version embedded ("0.187.0"), empty when none is.
std::string three_version();

// Throws OptionError ("the output 'PATH' must end in .html or .htm") unless `path` ends in
// .html or .htm (any letter case) with a name before it.
void check_output_path(const std::string& path);

struct ViewOptions {
  std::string profiles_dir;         // configs/skeletons, for units and feet; empty: none
  motion::FeatureOptions contact;   // the planted-foot thresholds
  std::vector<render::Rgb> colors;  // per take; missing ones come from render::default_color
  std::string title;                // the page title; empty: the takes' labels
};

// "#rrggbb" for a colour (components rounded to the nearest of 0..255).
std::string hex_color(const render::Rgb& c);

// The data of one take as the page reads it (a JSON object): label, color ("#rrggbb"), frames,
// frame_time (s, as in the file), clock_frame_time (edit.h's source_frame_time: the rate a
// rounded frame time stands for, which the player's clock uses), nodes, joints (nodes that are not
// End Sites), names (End Sites named "End Site"), parents (-1 for a root), end_site and bone (0/1
// per node), channels (per node the file's channel names, space-separated, "" for none), positions
// (base64 of little-endian float32, frames x nodes x 3, metres, Y up), feet (node indices: left
// ankle, left toe, right ankle, right toe, or none), planted (a string of '0'/'1', frames x feet),
// path_node and path (base64 float32, frames x 3: the path node on the ground, y = 0), height_m,
// profile. Throws std::runtime_error "LABEL: ..." if a position is not finite.
nlohmann::ordered_json take_data(const render::FigureTrack& track, const motion::BvhDocument& doc,
                                 const render::Rgb& color);

// The whole page for `takes` (at least one). Throws std::invalid_argument for no takes,
// std::runtime_error if the build has no three.js ("... run scripts/dev/setup.sh, then rebuild")
// or a take's positions are not finite.
std::string make_page(const std::vector<render::Take>& takes, const ViewOptions& options);

// check_output_path, then make_page written to `output` through a temporary file renamed into
// place (never a partial page). Returns warnings for the user, one per take that fits no
// skeleton profile (no feet marked). Throws as make_page, std::runtime_error naming `output`
// if it cannot be written.
std::vector<std::string> write_view(const std::vector<render::Take>& takes,
                                    const ViewOptions& options, const std::string& output);

// Base64 (RFC 4648, with padding) of bytes.
std::string base64(std::string_view bytes);

}  // namespace strider::view
