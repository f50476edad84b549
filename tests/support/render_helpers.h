#pragma once
// What the picture tests (tests/render, tests/view) share: the skeleton profiles and golden takes
// they draw, a scratch directory per suite, whole-file reads of what they wrote, and how a pixel
// is told to show a figure's colour.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "strider/motion/bvh.h"
#include "strider/render/render.h"
#include "test_data.h"

namespace strider::test {

// configs/skeletons, where the tools find the skeleton profiles.
inline const std::string kProfilesDir = std::string(STRIDER_SOURCE_DIR) + "/configs/skeletons";

// A golden take of the shared data (test_data.h), named by its file name as the tools name it.
inline render::Take golden_take(const std::string& name) {
  return {name, motion::read_bvh_file(golden(name).string())};
}

// `name` under the system's temporary directory in `suite`'s own folder ("DIR/NAME" makes DIR
// too), so that suites running at once do not share files.
inline std::filesystem::path scratch_in(const std::string& suite, const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / suite / name;
  std::filesystem::create_directories(path.parent_path());
  return path;
}

// The whole file as bytes ("" for a file that cannot be opened).
inline std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A 0x00RRGGBB pixel (cairo's and the decoded animations' layout) as a colour in [0, 1].
inline render::Rgb rgb_of(std::uint32_t v) {
  return {((v >> 16) & 0xFF) / 255.0, ((v >> 8) & 0xFF) / 255.0, (v & 0xFF) / 255.0};
}

// Whether a pixel shows `colour`, full or shaded darker for depth (figures darken their far
// side to half): the pixel is k times the colour for some k in [0.45, 1.05], within a small
// tolerance, so that the dark background, the grey grid and the blue path never count.
inline bool shows(render::Rgb p, render::Rgb colour) {
  const double k = (p.r * colour.r + p.g * colour.g + p.b * colour.b) /
                   (colour.r * colour.r + colour.g * colour.g + colour.b * colour.b);
  if (k < 0.45 || k > 1.05) return false;
  return std::fabs(p.r - k * colour.r) < 0.06 && std::fabs(p.g - k * colour.g) < 0.06 &&
         std::fabs(p.b - k * colour.b) < 0.06;
}

}  // namespace strider::test
