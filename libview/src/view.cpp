// motion-view's page: the takes' data as JSON, three.js and the player embedded as text.
#include "strider/view/view.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>

#include "strider/common/fileio.h"
#include "strider/common/text.h"
#include "strider/motion/bvh.h"
#include "strider/motion/edit.h"
#include "strider/version.h"

namespace strider::view {

namespace embedded {
extern const std::string_view three_core, three_module, orbit_controls, player_html, player_css,
    player_js;
}

namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() > tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// Little-endian float32 bytes of the values, base64-encoded.
std::string float32_base64(const std::vector<float>& values) {
  std::string bytes(values.size() * 4, '\0');
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::uint32_t u;
    std::memcpy(&u, &values[i], 4);
    for (int b = 0; b < 4; ++b) bytes[4 * i + std::size_t(b)] = char((u >> (8 * b)) & 0xff);
  }
  return base64(bytes);
}

// JSON text safe inside an HTML <script> element: every '<' becomes \u003c, so neither
// "</script" nor "<!--" can appear (JSON strings only: '<' occurs nowhere else in JSON).
std::string script_safe_json(const nlohmann::ordered_json& j) {
  const std::string text = json_text(j);
  std::string out;
  out.reserve(text.size() + text.size() / 16);
  for (char c : text) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

std::string html_escape(const std::string& s) { return escape_markup(s, Markup::html); }

// Replaces the one occurrence of `marker` in `page` with `text`; a template without it is a
// build defect.
void fill(std::string& page, const std::string& marker, const std::string& text) {
  const std::size_t at = page.find(marker);
  if (at == std::string::npos)
    throw std::logic_error("the embedded player.html lacks the marker " + marker);
  page.replace(at, marker.size(), text);
}

}  // namespace

bool player_available() { return !embedded::three_module.empty(); }

std::string three_version() { return STRIDER_THREE_VERSION; }

void check_output_path(const std::string& path) {
  const std::string s = ascii_lowercase(path);
  const std::string name = s.substr(s.find_last_of('/') + 1);
  if (!ends_with(name, ".html") && !ends_with(name, ".htm"))
    throw OptionError("the output '" + path + "' must end in .html or .htm");
}

std::string hex_color(const render::Rgb& c) {
  static const char digits[] = "0123456789abcdef";
  std::string out = "#";
  for (double v : {c.r, c.g, c.b}) {
    const int k = int(std::lround(std::clamp(v, 0.0, 1.0) * 255));
    out += digits[k / 16];
    out += digits[k % 16];
  }
  return out;
}

std::string base64(std::string_view bytes) {
  static const char table[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16 |
                            std::uint32_t(std::uint8_t(bytes[i + 1])) << 8 |
                            std::uint32_t(std::uint8_t(bytes[i + 2]));
    for (int s : {18, 12, 6, 0}) out += table[(v >> s) & 63];
  }
  if (i < bytes.size()) {
    std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= std::uint32_t(std::uint8_t(bytes[i + 1])) << 8;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

nlohmann::ordered_json take_data(const render::FigureTrack& track, const motion::BvhDocument& doc,
                                 const render::Rgb& color) {
  nlohmann::ordered_json t;
  t["label"] = track.label;
  t["color"] = hex_color(color);
  t["frames"] = track.frames;
  t["frame_time"] = track.frame_time;
  t["clock_frame_time"] = motion::source_frame_time(doc);
  t["nodes"] = track.nodes;
  t["joints"] = doc.joint_count();
  t["profile"] = track.profile;
  t["metres_per_unit"] = track.metres_per_unit;
  t["height_m"] = track.height_m;
  auto names = nlohmann::ordered_json::array(), channels = nlohmann::ordered_json::array(),
       end_site = nlohmann::ordered_json::array(), bone = nlohmann::ordered_json::array();
  for (std::size_t n = 0; n < doc.joints.size(); ++n) {
    const motion::BvhJoint& j = doc.joints[n];
    names.push_back(j.end_site ? std::string("End Site") : j.name);
    std::string list;
    for (motion::Channel c : j.channels) {
      if (!list.empty()) list += ' ';
      list += to_string(c);
    }
    channels.push_back(list);
    end_site.push_back(j.end_site ? 1 : 0);
    bone.push_back(int(track.bone[n]));
  }
  t["names"] = names;
  t["parents"] = track.parents;
  t["end_site"] = end_site;
  t["bone"] = bone;
  t["channels"] = channels;

  std::vector<float> positions;
  positions.reserve(track.positions.size() * 3);
  for (const motion::vec3& p : track.positions) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw std::runtime_error(track.label +
                               ": forward kinematics gives a position that is not "
                               "finite (OFFSET or channel values too large)");
    for (double v : {p.x, p.y, p.z}) positions.push_back(float(v));
  }
  t["positions"] = float32_base64(positions);
  t["feet"] = track.feet;
  std::string planted(track.planted.size(), '0');
  for (std::size_t i = 0; i < planted.size(); ++i)
    if (track.planted[i]) planted[i] = '1';
  t["planted"] = planted;
  t["path_node"] = track.path_node;
  std::vector<float> path;
  path.reserve(std::size_t(track.frames) * 3);
  for (int f = 0; f < track.frames; ++f) {
    const motion::vec3 p = track.at(f)[track.path_node];
    for (double v : {p.x, 0.0, p.z}) path.push_back(float(v));
  }
  t["path"] = float32_base64(path);
  return t;
}

namespace {

// The page, with one warning per take that fits no skeleton profile.
std::string page_for(const std::vector<render::Take>& takes, const ViewOptions& options,
                     std::vector<std::string>& warnings) {
  if (takes.empty()) throw std::invalid_argument("make_page: no takes");
  if (!player_available())
    throw std::runtime_error(
        "this motion-view was built without three.js (libview/web-deps/node_modules is missing): "
        "run "
        "scripts/dev/setup.sh, then rebuild");
  nlohmann::ordered_json data;
  data["generator"] = std::string("motion-view (strider) ") + kVersion;
  data["three"] = three_version();
  data["takes"] = nlohmann::ordered_json::array();
  std::string labels;
  for (std::size_t k = 0; k < takes.size(); ++k) {
    const render::FigureTrack track =
        render::make_track(takes[k], options.profiles_dir, options.contact);
    if (!options.profiles_dir.empty() && track.profile.empty())
      warnings.push_back(takes[k].label +
                         ": not a humanoid; units guessed from the height, no planted "
                         "feet marked");
    const render::Rgb color =
        k < options.colors.size() ? options.colors[k] : render::default_color(k);
    data["takes"].push_back(take_data(track, takes[k].doc, color));
    if (!labels.empty()) labels += ", ";
    labels += takes[k].label;
  }
  const nlohmann::ordered_json sources = {{"core", embedded::three_core},
                                          {"module", embedded::three_module},
                                          {"orbit", embedded::orbit_controls}};
  std::string page(embedded::player_html);
  fill(page, "<!--STRIDER_TITLE-->", html_escape(options.title.empty() ? labels : options.title));
  fill(page, "/*STRIDER_CSS*/", std::string(embedded::player_css));
  fill(page, "<!--STRIDER_DATA-->", script_safe_json(data));
  fill(page, "<!--STRIDER_SOURCES-->", script_safe_json(sources));
  fill(page, "/*STRIDER_PLAYER*/", std::string(embedded::player_js));
  return page;
}

}  // namespace

std::string make_page(const std::vector<render::Take>& takes, const ViewOptions& options) {
  std::vector<std::string> warnings;
  return page_for(takes, options, warnings);
}

std::vector<std::string> write_view(const std::vector<render::Take>& takes,
                                    const ViewOptions& options, const std::string& output) {
  check_output_path(output);
  std::vector<std::string> warnings;
  const std::string page = page_for(takes, options, warnings);
  write_file_atomic(output, page);
  return warnings;
}

}  // namespace strider::view
