// Animations: every frame drawn as the filmstrip draws a cell, on several threads, encoded in
// order as GIF or WebP.
#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "encode.h"
#include "scene.h"
#include "strider/common/fileio.h"

namespace strider::render {

namespace {

constexpr double kMargin = 8, kHeader = 28, kTitle = 20, kGap = 3;
constexpr int kDefaultHeight = 480, kMaxSide = 4096;
constexpr double kMaxPixels = 3e9;  // frames x width x height

// Panel width over height when the size is not given: a standing figure and room to move; an
// overlay is wider, for figures that drift apart.
double panel_aspect(bool overlay) { return overlay ? 1.0 : 0.68; }

std::string format_seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f s", s);
  return text;
}

// Runs produce(worker, k, buffer) for k = 0 .. n-1 on `threads` threads, at most 2 x threads
// frames ahead of consume(k, buffer), which runs on the calling thread in the order of k. The
// first exception from either stops the run and is rethrown.
void run_in_order(
    std::size_t n, int threads,
    const std::function<void(int, std::size_t, std::vector<std::uint8_t>&)>& produce,
    const std::function<void(std::size_t, const std::vector<std::uint8_t>&)>& consume) {
  struct Slot {
    std::size_t frame = 0;
    bool ready = false;
    std::vector<std::uint8_t> data;
  };
  const std::size_t window = 2 * std::size_t(threads);
  std::vector<Slot> slots(window);
  std::mutex mutex;
  std::condition_variable changed;
  std::size_t next = 0, consumed = 0;
  bool stop = false;
  std::exception_ptr error;
  const auto fail = [&] {
    std::lock_guard lock(mutex);
    if (!error) error = std::current_exception();
    stop = true;
    changed.notify_all();
  };
  const auto work = [&](int worker) {
    try {
      for (;;) {
        std::size_t k = 0;
        std::vector<std::uint8_t> buffer;
        {
          std::unique_lock lock(mutex);
          changed.wait(lock, [&] { return stop || next >= n || next < consumed + window; });
          if (stop || next >= n) return;
          k = next++;
          buffer = std::move(slots[k % window].data);  // the slot's previous frame is consumed
        }
        produce(worker, k, buffer);
        {
          std::lock_guard lock(mutex);
          Slot& s = slots[k % window];
          s.data = std::move(buffer);
          s.frame = k;
          s.ready = true;
        }
        changed.notify_all();
      }
    } catch (...) {
      fail();
    }
  };
  std::vector<std::thread> pool;
  for (int w = 0; w < threads; ++w) pool.emplace_back(work, w);
  try {
    for (std::size_t k = 0; k < n; ++k) {
      Slot* s = nullptr;
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] {
          return stop || (slots[k % window].ready && slots[k % window].frame == k);
        });
        if (stop) break;
        s = &slots[k % window];
      }
      consume(k, s->data);  // no worker touches this slot before `consumed` passes it
      {
        std::lock_guard lock(mutex);
        s->ready = false;
        consumed = k + 1;
      }
      changed.notify_all();
    }
  } catch (...) {
    fail();
  }
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

void draw_frame(Canvas& c, const AnimationLayout& l, const std::vector<FigureTrack>& tracks,
                const AnimationOptions& options, std::size_t k) {
  c.fill_rect({0, 0, double(l.width), double(l.height)}, kPage);
  const double time = l.times[k];
  std::vector<SceneFigure> figures;
  for (std::size_t i = 0; i < tracks.size(); ++i)
    figures.push_back({&tracks[i], tracks[i].frame_at(time), colour_of(options.colors, i),
                       tracks[i].ended_at(time)});
  if (options.overlay) {
    draw_scene(c, l.cells[0], options.view, l.pixels_per_metre, figures);
  } else {
    for (std::size_t i = 0; i < tracks.size(); ++i)
      draw_scene(c, l.cells[i], options.view, l.pixels_per_metre, {figures[i]});
  }
  // Titles, clipped to their panel: one label per panel, or all of them in a row overlaid.
  for (std::size_t p = 0; p < l.cells.size(); ++p) {
    const Rect& cell = l.cells[p];
    cairo_save(c.cr());
    cairo_rectangle(c.cr(), cell.x, cell.y - kTitle, cell.w, kTitle);
    cairo_clip(c.cr());
    double x = cell.x;
    for (std::size_t i = options.overlay ? 0 : p; i < (options.overlay ? tracks.size() : p + 1);
         ++i) {
      c.text(x, cell.y - 6, tracks[i].label, 12, colour_of(options.colors, i), Align::left, true);
      x += c.text_width(tracks[i].label, 12, true) + 12;
    }
    cairo_restore(c.cr());
  }
  char counter[96];
  std::snprintf(counter, sizeof counter, "t %.2f s  frame %zu/%zu", time, k + 1, l.times.size());
  c.text(kMargin, kHeader - 9, counter, 14, kText);
}

}  // namespace

AnimationLayout animation_layout(const std::vector<FigureTrack>& tracks,
                                 const AnimationOptions& options) {
  if (tracks.empty()) throw std::invalid_argument("an animation needs at least one take");
  AnimationLayout l;
  double longest = 0, tallest = 0, fastest = 0;
  for (const auto& t : tracks) {
    longest = std::max(longest, t.frames * t.frame_time);
    tallest = std::max(tallest, t.height_m);
    if (t.frame_time > 0) fastest = std::max(fastest, 1 / t.frame_time);
  }
  if (options.fps != 0 && !(options.fps > 0 && options.fps <= 120))
    throw OptionError("frames per second must be above 0 and at most 120, not " +
                      std::to_string(options.fps));
  l.fps = options.fps > 0 ? options.fps : std::min(30.0, fastest > 0 ? fastest : 30.0);

  // Frames start + k / fps for every k with that time before the range's end.
  const double start = options.range.start;
  const double end = options.range.end < 0 ? longest : std::min(options.range.end, longest);
  if (!(start >= 0 && start < longest))
    throw OptionError("the time range starts at " + format_seconds(start) +
                      ", not before the end of the longest take (" + format_seconds(longest) + ")");
  if (!(end > start)) throw OptionError("the time range ends before it starts");
  const double n = std::max(1.0, std::ceil((end - start) * l.fps - 1e-6));

  const std::size_t columns = options.overlay ? 1 : tracks.size();
  const double aspect = panel_aspect(options.overlay);
  const double chrome_h = kHeader + kTitle + kMargin;
  int width = options.width, height = options.height;
  if (width <= 0 && height <= 0) height = kDefaultHeight;
  if (width <= 0)
    width =
        int(std::lround(2 * kMargin + double(columns) * (aspect * (height - chrome_h) + 2 * kGap)));
  if (height <= 0)
    height =
        int(std::lround(chrome_h + ((width - 2 * kMargin) / double(columns) - 2 * kGap) / aspect));
  if (width > kMaxSide || height > kMaxSide)
    throw OptionError("a " + std::to_string(width) + " x " + std::to_string(height) +
                      " animation is too large (at most " + std::to_string(kMaxSide) +
                      " pixels a side)");
  l.width = width;
  l.height = height;
  const double cell_w = (width - 2 * kMargin) / double(columns) - 2 * kGap;
  const double cell_h = height - chrome_h;
  if (cell_w < 40 || cell_h < 60)
    throw OptionError("a " + std::to_string(width) + " x " + std::to_string(height) +
                      " animation leaves too little room for " + std::to_string(columns) +
                      " panel(s) (each needs 46 x 108 pixels)");
  if (n * width * height > kMaxPixels)
    throw OptionError("the animation would draw " + std::to_string(std::size_t(n)) + " frames of " +
                      std::to_string(width) + " x " + std::to_string(height) +
                      " pixels, more than 3e9 pixels in all: shorten the time range or lower "
                      "the frame rate or the size");
  for (std::size_t k = 0; k < std::size_t(n); ++k) l.times.push_back(start + double(k) / l.fps);
  for (std::size_t c = 0; c < columns; ++c)
    l.cells.push_back(
        {kMargin + double(c) * (cell_w + 2 * kGap) + kGap, kHeader + kTitle, cell_w, cell_h});
  l.pixels_per_metre = scene_scale(cell_w, cell_h, tallest, options.view);
  return l;
}

std::vector<std::string> render_animation(const std::vector<Take>& takes,
                                          const AnimationOptions& options,
                                          const std::string& output) {
  const ImageFormat format = format_for_path(output);
  if (!is_animation(format))
    throw OptionError("an animation is written as .gif or .webp, not '" + output + "'");
  std::vector<std::string> warnings;
  const std::vector<FigureTrack> tracks =
      make_tracks(takes, options.profiles_dir, options.contact, warnings);
  const AnimationLayout layout = animation_layout(tracks, options);
  if (format == ImageFormat::gif && layout.fps > 50)
    throw OptionError(
        "a GIF stores delays in hundredths of a second and players slow down "
        "delays under 0.02 s: use at most 50 frames per second for .gif, or .webp");
  const int threads = options.threads > 0
                          ? std::min(options.threads, 64)
                          : int(std::max(1u, std::min(16u, std::thread::hardware_concurrency())));
  const std::size_t n = layout.times.size();
  const std::size_t w = std::size_t(layout.width), h = std::size_t(layout.height);
  std::vector<std::unique_ptr<Canvas>> canvases(static_cast<std::size_t>(threads));
  const auto draw = [&](int worker) -> Canvas& {
    auto& canvas = canvases[std::size_t(worker)];
    if (!canvas) canvas = std::make_unique<Canvas>(format, layout.width, layout.height);
    return *canvas;
  };
  // Frame k starts at k / fps; rounding each start keeps the sum of the durations exact.
  const auto start_at = [&](std::size_t k, double unit) {
    return int(std::lround(double(k) * unit / layout.fps));
  };

  // Both formats take the frames quantised to one fixed palette, without dithering: what does
  // not move stays the same from frame to frame and compresses away. For WebP it is also what
  // makes lossless encoding small and fast (a 10 s, three-take preview: 2.2 MB, against 5.1 MB
  // and more time with cairo's full-colour antialiasing).
  std::vector<Rgb> colours;
  for (std::size_t i = 0; i < tracks.size(); ++i) colours.push_back(colour_of(options.colors, i));
  const Palette palette(colours);
  std::string bytes;
  // Workers draw frame k and quantise it to palette indices.
  const auto draw_indices = [&](int worker, std::size_t k, std::vector<std::uint8_t>& indices) {
    Canvas& c = draw(worker);
    draw_frame(c, layout, tracks, options, k);
    indices.resize(w * h);
    palette.quantise(c.pixels(), std::size_t(c.stride()) / 4, w, h, indices.data());
  };
  try {
    if (format == ImageFormat::gif) {
      GifEncoder gif(layout.width, layout.height, palette);
      run_in_order(n, threads, draw_indices,
                   [&](std::size_t k, const std::vector<std::uint8_t>& indices) {
                     gif.add(indices.data(), start_at(k + 1, 100) - start_at(k, 100));
                   });
      bytes = gif.finish();
    } else {
      WebpEncoder webp(layout.width, layout.height, kPage);
      run_in_order(
          n, threads,
          [&](int worker, std::size_t k, std::vector<std::uint8_t>& rgb) {
            std::vector<std::uint8_t> indices;
            draw_indices(worker, k, indices);
            rgb.resize(3 * indices.size());
            for (std::size_t i = 0; i < indices.size(); ++i) {
              const auto& e = palette.entries()[indices[i]];
              std::copy(e.begin(), e.end(), &rgb[3 * i]);
            }
          },
          [&](std::size_t k, const std::vector<std::uint8_t>& rgb) {
            webp.add(rgb.data(), start_at(k, 1000));
          });
      bytes = webp.finish(start_at(n, 1000));
    }
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(output + ": " + e.what());
  }
  write_file_atomic(output, bytes);
  return warnings;
}

}  // namespace strider::render
