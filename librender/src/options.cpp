// The option values the pictures share: colours, output formats and views.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

#include "strider/common/text.h"
#include "strider/render/render.h"

namespace strider::render {

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

struct NamedColour {
  const char* name;
  Rgb rgb;
};

// Tones chosen to read on the dark background and to stay apart from each other.
const NamedColour kNamed[] = {{"green", {0.36, 0.85, 0.42}}, {"yellow", {0.98, 0.83, 0.25}},
                              {"white", {0.95, 0.95, 0.95}}, {"orange", {1.00, 0.55, 0.22}},
                              {"cyan", {0.30, 0.80, 0.95}},  {"magenta", {0.90, 0.45, 0.90}},
                              {"red", {0.95, 0.30, 0.30}},   {"blue", {0.40, 0.55, 1.00}},
                              {"grey", {0.62, 0.62, 0.66}},  {"gray", {0.62, 0.62, 0.66}}};

}  // namespace

Rgb parse_color(const std::string& text) {
  const std::string s = ascii_lowercase(text);
  for (const auto& c : kNamed)
    if (s == c.name) return c.rgb;
  const std::string hex = !s.empty() && s[0] == '#' ? s.substr(1) : s;
  unsigned value = 0;
  const auto [end, ec] = std::from_chars(hex.data(), hex.data() + hex.size(), value, 16);
  if (hex.size() != 6 || ec != std::errc() || end != hex.data() + hex.size())
    throw OptionError("unknown colour '" + text +
                      "' (use #rrggbb or green, yellow, white, orange, cyan, magenta, "
                      "red, blue, grey)");
  return {((value >> 16) & 0xFF) / 255.0, ((value >> 8) & 0xFF) / 255.0, (value & 0xFF) / 255.0};
}

Rgb default_color(std::size_t k) {
  static const char* order[] = {"green", "yellow",  "white", "orange",
                                "cyan",  "magenta", "red",   "blue"};
  return parse_color(order[k % std::size(order)]);
}

ImageFormat format_for_path(const std::string& path) {
  if (path.empty()) throw OptionError("an output path is required: -o PATH.png or PATH.svg");
  const std::string s = ascii_lowercase(path);
  if (ends_with(s, ".png") && s.size() > 4) return ImageFormat::png;
  if (ends_with(s, ".svg") && s.size() > 4) return ImageFormat::svg;
  if (ends_with(s, ".gif") && s.size() > 4) return ImageFormat::gif;
  if (ends_with(s, ".webp") && s.size() > 5) return ImageFormat::webp;
  throw OptionError("the output '" + path + "' must end in .png, .svg, .gif or .webp");
}

View parse_view(const std::string& text) {
  const std::string s = ascii_lowercase(text);
  if (s == "side") return {90, 15};
  if (s == "front") return {180, 15};
  if (s == "top") return {90, 90};
  double azimuth = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), azimuth);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size() || !std::isfinite(azimuth))
    throw OptionError("unknown view '" + text +
                      "' (use side, front, top or an azimuth in degrees)");
  // Past a full turn either way an azimuth only loses precision (1e308 degrees is no angle).
  if (std::fabs(azimuth) > 360)
    throw OptionError("azimuth " + text + " is not in [-360, 360] degrees");
  return {azimuth, 15};
}

double parse_fps(const std::string& text) {
  double fps = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), fps);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() ||
      !std::isfinite(fps) || fps <= 0 || fps > 120)
    throw OptionError("frames per second must be a number above 0 and at most 120, found '" + text +
                      "'");
  return fps;
}

TimeRange parse_seconds(const std::string& text) {
  const auto colon = text.find(':');
  const auto bad = [&](const std::string& why) {
    return OptionError("bad time range '" + text + "': " + why + " (use A:B in seconds, A: or :B)");
  };
  if (colon == std::string::npos) throw bad("no ':'");
  const auto number = [&](const std::string& part, double fallback) {
    if (part.empty()) return fallback;
    double v = 0;
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), v);
    if (ec != std::errc() || end != part.data() + part.size() || !std::isfinite(v))
      throw bad("'" + part + "' is not a number of seconds");
    return v;
  };
  const TimeRange r{number(text.substr(0, colon), 0), number(text.substr(colon + 1), -1)};
  if (colon + 1 == text.size() && colon == 0) throw bad("give a start, an end or both");
  if (r.start < 0) throw bad("the start is negative");
  if (colon + 1 < text.size() && r.end <= r.start) throw bad("the end is not after the start");
  return r;
}

}  // namespace strider::render
