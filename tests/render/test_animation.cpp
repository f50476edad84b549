// Animations: the GIF and WebP files decode (giflib's DGifSlurp, libwebp's WebPAnimDecoder) to
// the frame count and timing that --fps and --seconds ask for, show the take in every frame, map
// animation time to take time, keep a planted foot's marker on the ground while it is planted,
// and fail cleanly; on the golden takes.
#include <gif_lib.h>
#include <webp/demux.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "strider/common/fileio.h"
#include "strider/motion/edit.h"
#include "strider/motion/rotation.h"
#include "strider/render/render.h"
#include "support/render_helpers.h"

using namespace strider;
using namespace strider::motion;
using namespace strider::render;
namespace fs = std::filesystem;

namespace {

const std::string& kProfiles = test::kProfilesDir;
const Rgb kMarker{1.00, 0.33, 0.22};  // the planted-foot marker of the pictures
using test::golden_take;
using test::read_all;
using test::shows;

fs::path scratch(const std::string& name) {
  return test::scratch_in("strider-animation-test", name);
}

// One decoded frame: 0x00RRGGBB pixels, row-major.
struct Frame {
  int width = 0, height = 0;
  std::vector<std::uint32_t> pixels;
  Rgb pixel(int x, int y) const {
    return test::rgb_of(pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]);
  }
};

// A decoded animation: the frames as a viewer shows them, and how long each is shown (ms).
struct Animation {
  std::vector<Frame> frames;
  std::vector<int> durations_ms;
};

// Decodes a GIF with giflib and composes its frames as a viewer does (each frame's
// non-transparent pixels over the previous picture; this encoder uses no other disposal).
Animation decode_gif(const fs::path& path) {
  int error = 0;
  GifFileType* gif = DGifOpenFileName(path.c_str(), &error);
  REQUIRE(gif != nullptr);
  REQUIRE(DGifSlurp(gif) == GIF_OK);
  Animation a;
  Frame canvas{gif->SWidth, gif->SHeight,
               std::vector<std::uint32_t>(std::size_t(gif->SWidth) * std::size_t(gif->SHeight))};
  for (int i = 0; i < gif->ImageCount; ++i) {
    const SavedImage& image = gif->SavedImages[i];
    GraphicsControlBlock gcb{};
    REQUIRE(DGifSavedExtensionToGCB(gif, i, &gcb) == GIF_OK);
    CHECK((gcb.DisposalMode == DISPOSE_DO_NOT || gcb.DisposalMode == DISPOSAL_UNSPECIFIED));
    const ColorMapObject* map =
        image.ImageDesc.ColorMap ? image.ImageDesc.ColorMap : gif->SColorMap;
    REQUIRE(map != nullptr);
    const GifImageDesc& d = image.ImageDesc;
    REQUIRE(d.Left + d.Width <= canvas.width);
    REQUIRE(d.Top + d.Height <= canvas.height);
    for (int y = 0; y < d.Height; ++y)
      for (int x = 0; x < d.Width; ++x) {
        const int c = image.RasterBits[std::size_t(y) * std::size_t(d.Width) + std::size_t(x)];
        if (c == gcb.TransparentColor) continue;
        const GifColorType& rgb = map->Colors[c];
        canvas
            .pixels[std::size_t(y + d.Top) * std::size_t(canvas.width) + std::size_t(x + d.Left)] =
            std::uint32_t(rgb.Red) << 16 | std::uint32_t(rgb.Green) << 8 | rgb.Blue;
      }
    a.frames.push_back(canvas);
    a.durations_ms.push_back(10 * gcb.DelayTime);
  }
  DGifCloseFile(gif, &error);
  return a;
}

// Decodes an animated WebP with libwebp's WebPAnimDecoder (which composes the frames).
Animation decode_webp(const fs::path& path) {
  const std::string bytes = read_all(path);
  WebPData data{reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()};
  WebPAnimDecoderOptions options;
  REQUIRE(WebPAnimDecoderOptionsInit(&options));
  options.color_mode = MODE_RGBA;
  WebPAnimDecoder* decoder = WebPAnimDecoderNew(&data, &options);
  REQUIRE(decoder != nullptr);
  WebPAnimInfo info;
  REQUIRE(WebPAnimDecoderGetInfo(decoder, &info));
  Animation a;
  int previous = 0;
  while (WebPAnimDecoderHasMoreFrames(decoder)) {
    std::uint8_t* rgba = nullptr;
    int timestamp = 0;  // when this frame ends
    REQUIRE(WebPAnimDecoderGetNext(decoder, &rgba, &timestamp));
    Frame f{int(info.canvas_width), int(info.canvas_height), {}};
    f.pixels.resize(std::size_t(f.width) * std::size_t(f.height));
    for (std::size_t p = 0; p < f.pixels.size(); ++p)
      f.pixels[p] =
          std::uint32_t(rgba[4 * p]) << 16 | std::uint32_t(rgba[4 * p + 1]) << 8 | rgba[4 * p + 2];
    a.frames.push_back(std::move(f));
    a.durations_ms.push_back(timestamp - previous);
    previous = timestamp;
  }
  CHECK(a.frames.size() == info.frame_count);
  WebPAnimDecoderDelete(decoder);
  return a;
}

bool exactly(Rgb p, Rgb colour) {
  return std::fabs(p.r - colour.r) < 0.01 && std::fabs(p.g - colour.g) < 0.01 &&
         std::fabs(p.b - colour.b) < 0.01;
}

int pixels_showing(const Frame& f, const Rect& r, Rgb colour) {
  int n = 0;
  for (int y = int(r.y); y < int(r.y + r.h) && y < f.height; ++y)
    for (int x = int(r.x); x < int(r.x + r.w) && x < f.width; ++x)
      n += shows(f.pixel(x, y), colour);
  return n;
}

int pixels_differing(const Frame& a, const Frame& b, const Rect& r) {
  int n = 0;
  for (int y = int(r.y); y < int(r.y + r.h); ++y)
    for (int x = int(r.x); x < int(r.x + r.w); ++x)
      n += a.pixels[std::size_t(y * a.width + x)] != b.pixels[std::size_t(y * b.width + x)];
  return n;
}

// Centroids of the 4-connected blobs of marker-coloured pixels inside `r`.
std::vector<std::pair<double, double>> marker_blobs(const Frame& f, const Rect& r) {
  const int x0 = int(r.x), y0 = int(r.y), w = int(r.w), h = int(r.h);
  std::vector<std::uint8_t> seen(std::size_t(w * h), 0);
  std::vector<std::pair<double, double>> blobs;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (seen[std::size_t(y * w + x)] || !exactly(f.pixel(x0 + x, y0 + y), kMarker)) continue;
      std::vector<std::pair<int, int>> stack = {{x, y}};
      seen[std::size_t(y * w + x)] = 1;
      double sx = 0, sy = 0;
      int n = 0;
      while (!stack.empty()) {
        const auto [px, py] = stack.back();
        stack.pop_back();
        sx += px, sy += py, ++n;
        const int next[4][2] = {{px + 1, py}, {px - 1, py}, {px, py + 1}, {px, py - 1}};
        for (const auto& q : next) {
          if (q[0] < 0 || q[1] < 0 || q[0] >= w || q[1] >= h) continue;
          auto& s = seen[std::size_t(q[1] * w + q[0])];
          if (s || !exactly(f.pixel(x0 + q[0], y0 + q[1]), kMarker)) continue;
          s = 1;
          stack.push_back({q[0], q[1]});
        }
      }
      if (n >= 12) blobs.push_back({x0 + sx / n, y0 + sy / n});  // a marker, not a stray pixel
    }
  return blobs;
}

}  // namespace

TEST_CASE("animation option values: frame rates and time ranges", "[render][animation]") {
  CHECK(format_for_path("a/b.GIF") == ImageFormat::gif);
  CHECK(format_for_path("b.webp") == ImageFormat::webp);
  CHECK(is_animation(ImageFormat::webp));
  CHECK_FALSE(is_animation(ImageFormat::png));
  CHECK_THROWS_WITH(format_for_path("b.jpg"),
                    Catch::Contains("must end in .png, .svg, .gif or .webp"));
  CHECK_THROWS_AS(format_for_path(".webp"), OptionError);
  CHECK(parse_fps("12.5") == 12.5);
  CHECK(parse_fps("120") == 120);
  for (const char* bad : {"0", "-3", "121", "nan", "inf", "", "12fps"})
    CHECK_THROWS_WITH(parse_fps(bad),
                      Catch::Contains("frames per second must be a number above 0"));
  const TimeRange r = parse_seconds("1.5:4");
  CHECK(r.start == 1.5);
  CHECK(r.end == 4);
  CHECK(parse_seconds("2:").end < 0);
  CHECK(parse_seconds(":3").start == 0);
  CHECK(parse_seconds(":3").end == 3);
  CHECK_THROWS_WITH(parse_seconds("4:2"), Catch::Contains("the end is not after the start"));
  CHECK_THROWS_WITH(parse_seconds("-1:2"), Catch::Contains("the start is negative"));
  CHECK_THROWS_WITH(parse_seconds("3"), Catch::Contains("no ':'"));
  CHECK_THROWS_WITH(parse_seconds("1:nan"), Catch::Contains("'nan' is not a number"));
  CHECK_THROWS_AS(parse_seconds(":"), OptionError);
}

TEST_CASE("animation layout: frames at --fps over --seconds, the size, the limits",
          "[render][animation][data]") {
  const std::vector<FigureTrack> walk = {
      make_track(golden_take("dataset-2_walk_normal_013.bvh"), kProfiles)};  // 210 at 30 fps
  AnimationOptions options;
  AnimationLayout l = animation_layout(walk, options);
  CHECK(l.fps == 30);
  CHECK(l.times.size() == 210);  // every frame of the take once
  CHECK(l.height == 480);
  REQUIRE(l.cells.size() == 1);
  CHECK(l.cells[0].w == Approx(0.68 * l.cells[0].h).margin(1));

  options.fps = 12;
  options.range = {1, 4};
  l = animation_layout(walk, options);
  REQUIRE(l.times.size() == 36);
  CHECK(l.times[0] == 1);
  CHECK(l.times[35] == Approx(1 + 35 / 12.0));
  CHECK(walk[0].frame_at(l.times[12]) == 60);  // 2 s at 30 fps

  options.range = {5, 100};  // cut at the take's end, 7 s
  CHECK(animation_layout(walk, options).times.size() == 24);
  options.range = {7.5, -1};
  CHECK_THROWS_WITH(
      animation_layout(walk, options),
      Catch::Contains("starts at 7.50 s, not before the end of the longest take (7.00 s)"));
  options.range = {};
  options.width = 5000;
  CHECK_THROWS_WITH(animation_layout(walk, options), Catch::Contains("too large"));
  options.width = 60;
  CHECK_THROWS_WITH(animation_layout(walk, options), Catch::Contains("too little room"));
  options.width = 0;
  options.fps = 1e9;
  CHECK_THROWS_AS(animation_layout(walk, options), OptionError);

  // The CMU take at 120 fps plays at 30 by default; two takes side by side are twice as wide.
  const std::vector<FigureTrack> two = {walk[0],
                                        make_track(golden_take("cmu_131_01.bvh"), kProfiles)};
  const AnimationLayout both = animation_layout(two, {});
  CHECK(both.fps == 30);
  CHECK(both.times.size() == std::size_t(std::ceil(994 / 120.0 * 30 - 1e-6)));
  REQUIRE(both.cells.size() == 2);
  CHECK(both.cells[1].x > both.cells[0].x + both.cells[0].w);
  AnimationOptions overlay;
  overlay.overlay = true;
  CHECK(animation_layout(two, overlay).cells.size() == 1);
}

TEST_CASE("GIF: frame count, delays and both takes in every frame", "[render][animation][data]") {
  const std::vector<Take> takes = {golden_take("dataset-2_walk_normal_013.bvh"),
                                   golden_take("dataset-2_walk_elderly_001.bvh")};
  AnimationOptions options;
  options.fps = 12;
  options.range = {1, 4};
  options.profiles_dir = kProfiles;
  const auto path = scratch("two.gif");
  fs::remove(path);
  CHECK(render_animation(takes, options, path.string()).empty());
  CHECK(read_all(path).substr(0, 6) == "GIF89a");
  CHECK(read_all(path).find("NETSCAPE2.0") != std::string::npos);  // loops

  const Animation a = decode_gif(path);
  REQUIRE(a.frames.size() == 36);  // 3 s at 12 fps
  int total = 0;
  for (int d : a.durations_ms) {
    CHECK((d == 80 || d == 90));  // 1/12 s in hundredths: 8 or 9
    total += d;
  }
  CHECK(total == 3000);

  std::vector<FigureTrack> tracks;
  for (const auto& t : takes) tracks.push_back(make_track(t, kProfiles));
  const AnimationLayout layout = animation_layout(tracks, options);
  REQUIRE(layout.cells.size() == 2);
  CHECK(a.frames[0].width == layout.width);
  CHECK(a.frames[0].height == layout.height);
  for (std::size_t k = 0; k < a.frames.size(); ++k)
    for (std::size_t take = 0; take < 2; ++take) {
      const int n = pixels_showing(a.frames[k], layout.cells[take], default_color(take));
      INFO("frame " << k << ", take " << take << ": " << n << " figure pixels");
      CHECK(n >= 300);
      // Each panel holds its own take only.
      CHECK(pixels_showing(a.frames[k], layout.cells[take], default_color(1 - take)) < 20);
    }
}

TEST_CASE("GIF: frame k of --seconds 1:4 shows what frame k + 12 of 0:4 shows",
          "[render][animation][data]") {
  const std::vector<Take> takes = {golden_take("dataset-2_walk_elderly_001.bvh")};
  AnimationOptions options;
  options.fps = 12;
  options.profiles_dir = kProfiles;
  options.range = {1, 4};
  const auto late = scratch("late.gif"), early = scratch("early.gif");
  render_animation(takes, options, late.string());
  options.range = {0, 4};
  render_animation(takes, options, early.string());
  const Animation a = decode_gif(late), b = decode_gif(early);
  REQUIRE(a.frames.size() == 36);
  REQUIRE(b.frames.size() == 48);
  const AnimationLayout layout = animation_layout({make_track(takes[0], kProfiles)}, options);
  for (std::size_t k = 0; k < a.frames.size(); k += 5) {
    CHECK(pixels_differing(a.frames[k], b.frames[k + 12], layout.cells[0]) == 0);
    CHECK(pixels_differing(a.frames[k], b.frames[k], layout.cells[0]) > 200);  // it moves
  }
}

TEST_CASE("GIF: a planted foot's marker stays on its spot of the ground while it is planted",
          "[render][animation][data]") {
  const Take take = golden_take("dataset-2_walk_normal_013.bvh");
  const FigureTrack t = make_track(take, kProfiles);
  AnimationOptions options;  // side view, 30 fps: animation frame k is take frame k
  options.profiles_dir = kProfiles;
  const auto path = scratch("planted.gif");
  render_animation({take}, options, path.string());
  const Animation a = decode_gif(path);
  const AnimationLayout layout = animation_layout({t}, options);
  REQUIRE(a.frames.size() == std::size_t(t.frames));
  const Rect cell = layout.cells[0];
  const double s = layout.pixels_per_metre,
               sin_e = std::sin(deg_to_rad(options.view.elevation_deg));

  // Markers appear exactly on the frames where a foot is planted.
  for (int f = 0; f < t.frames; ++f) {
    bool any = false;
    for (std::size_t k = 0; k < t.feet.size(); ++k) any = any || t.is_planted(f, k);
    INFO("frame " << f);
    CHECK(marker_blobs(a.frames[std::size_t(f)], cell).empty() == !any);
  }

  // The longest run of frames with the left ankle planted.
  int best_start = 0, best_length = 0;
  for (int f = 0; f < t.frames;) {
    int g = f;
    while (g < t.frames && t.is_planted(g, 0)) ++g;
    if (g - f > best_length) best_start = f, best_length = g - f;
    f = std::max(g, f + 1);
  }
  REQUIRE(best_length >= 10);
  // The side camera looks along +X and follows the hips' ground point: a point fixed on the
  // ground moves by -s dz across and s dx sin(elevation) down the picture as the hips move by
  // (dx, dz). Undoing that leaves the marker's place on the ground, in pixels.
  std::vector<double> across, down;
  for (int f = best_start + 2; f < best_start + best_length - 2; ++f) {
    const vec3 hips = t.at(f)[t.path_node], ankle = t.at(f)[t.feet[0]];
    const double expected_x = cell.x + cell.w / 2 + s * (ankle.z - hips.z);
    const auto blobs = marker_blobs(a.frames[std::size_t(f)], cell);
    REQUIRE_FALSE(blobs.empty());
    const auto nearest = *std::min_element(blobs.begin(), blobs.end(), [&](auto p, auto q) {
      return std::fabs(p.first - expected_x) < std::fabs(q.first - expected_x);
    });
    INFO("frame " << f << ": marker at x " << nearest.first << ", expected " << expected_x);
    CHECK(std::fabs(nearest.first - expected_x) < 2);
    across.push_back(nearest.first + s * hips.z);
    down.push_back(nearest.second - s * hips.x * sin_e);
  }
  const auto spread = [](const std::vector<double>& v) {
    return *std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end());
  };
  INFO("run of " << best_length << " frames from " << best_start << "; spread across "
                 << spread(across) << " px, down " << spread(down) << " px");
  CHECK(spread(across) <= 2);
  CHECK(spread(down) <= 2);
}

TEST_CASE("WebP: frame count, millisecond timing and the take in every frame",
          "[render][animation][data]") {
  // A walk and its corrupted copy (the repair benchmark's input), which walks the same way.
  const Take walk = golden_take("dataset-2_walk_normal_013.bvh");
  const std::vector<Take> takes = {walk, {"corrupted", corrupt(walk.doc, {})}};
  AnimationOptions options;
  options.fps = 40;
  options.range = {0, 2};
  options.profiles_dir = kProfiles;
  options.overlay = true;
  const auto path = scratch("overlay.webp");
  render_animation(takes, options, path.string());
  CHECK(read_all(path).substr(8, 4) == "WEBP");
  const Animation a = decode_webp(path);
  REQUIRE(a.frames.size() == 80);
  int total = 0;
  for (int d : a.durations_ms) {
    CHECK(d == 25);
    total += d;
  }
  CHECK(total == 2000);
  std::vector<FigureTrack> tracks;
  for (const auto& t : takes) tracks.push_back(make_track(t, kProfiles));
  const AnimationLayout layout = animation_layout(tracks, options);
  REQUIRE(layout.cells.size() == 1);
  // Both play all along, in one panel.
  for (std::size_t k = 0; k < a.frames.size(); ++k)
    for (std::size_t take = 0; take < 2; ++take) {
      INFO("frame " << k << ", take " << take);
      CHECK(pixels_showing(a.frames[k], layout.cells[0], default_color(take)) >= 300);
    }

  // 120 fps: delays of 8 or 9 ms adding up to the time range.
  options.fps = 120;
  options.range = {0, 0.5};
  render_animation({takes[0]}, options, path.string());
  const Animation fast = decode_webp(path);
  REQUIRE(fast.frames.size() == 60);
  total = 0;
  for (int d : fast.durations_ms) {
    CHECK((d == 8 || d == 9));
    total += d;
  }
  CHECK(total == 500);
}

TEST_CASE("a failed animation leaves the old file and no temporary", "[render][animation][data]") {
  const std::vector<Take> takes = {golden_take("dataset-2_run_normal_001.bvh")};
  const auto path = scratch("kept/kept.gif");
  write_file_atomic(path.string(), "old");
  AnimationOptions options;
  options.fps = 60;  // too fast for GIF delays
  CHECK_THROWS_WITH(render_animation(takes, options, path.string()),
                    Catch::Contains("use at most 50 frames per second for .gif"));
  options.fps = 0;
  CHECK_THROWS_AS(render_animation(takes, options, (path.parent_path() / "x.png").string()),
                  OptionError);
  CHECK_THROWS_WITH(
      render_animation(takes, options, (path.parent_path() / "no" / "x.gif").string()),
      Catch::Contains("x.gif: cannot create a temporary file"));
  CHECK(read_all(path) == "old");
  for (const auto& e : fs::directory_iterator(path.parent_path()))
    CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
  // A still picture refuses an animation's extension rather than writing something else.
  CHECK_THROWS_AS(render_filmstrip(takes, {}, path.string()), OptionError);
  CHECK(read_all(path) == "old");
}
