#pragma once
// Animation encoders: GIF through giflib, animated WebP through libwebp's WebPAnimEncoder
// (lossless), both fed frames quantised to one fixed palette. Each takes whole frames in order
// and returns the file's bytes.
// Private to strider_render.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "strider/render/render.h"

namespace strider::render {

// The animations' palette of at most 255 colours (index 255 is kept for GIF transparency): the
// page, panel, grid, text, path and foot-marker colours, each take colour with its depth shades,
// all blended over the panel at several coverages (the antialiased edges), then a coarse colour
// cube.
// Mapping a colour to its nearest entry is cached per 24-bit colour; safe from several threads.
class Palette {
 public:
  static constexpr std::uint8_t kTransparent = 255;
  explicit Palette(const std::vector<Rgb>& take_colours);
  // The entries, as 8-bit red, green, blue.
  const std::vector<std::array<std::uint8_t, 3>>& entries() const { return entries_; }
  // The index of the entry nearest (weighted RGB distance) to a 0x00RRGGBB colour.
  std::uint8_t index_of(std::uint32_t rgb) const;
  // Maps width x height pixels (0x00RRGGBB, rows `stride` pixels apart) to `indices` (row-major,
  // width x height).
  void quantise(const std::uint32_t* pixels, std::size_t stride, std::size_t width,
                std::size_t height, std::uint8_t* indices) const;

 private:
  std::vector<std::array<std::uint8_t, 3>> entries_;
  std::unique_ptr<std::atomic<std::uint8_t>[]> cache_;  // 2^24 entries, kTransparent = unknown
};

// Writes a looping GIF89a of width x height frames of palette indices.
class GifEncoder {
 public:
  // Throws std::runtime_error if giflib cannot start the file.
  GifEncoder(int width, int height, const Palette& palette);
  ~GifEncoder();
  GifEncoder(const GifEncoder&) = delete;
  GifEncoder& operator=(const GifEncoder&) = delete;
  // Adds a frame of width x height indices (row-major) shown for delay_cs hundredths of a
  // second. After the first, a frame is stored as the rectangle that changed since the previous
  // one, unchanged pixels transparent. Throws std::runtime_error on a giflib error.
  void add(const std::uint8_t* indices, int delay_cs);
  // Ends the file and returns its bytes. Throws std::runtime_error on a giflib error.
  std::string finish();

 private:
  void start(const Palette& palette);
  void check(int status, const char* what);
  int width_, height_;
  void* gif_ = nullptr;  // GifFileType
  std::string bytes_;
  std::vector<std::uint8_t> previous_, rect_;
  bool first_ = true;
};

// Writes a looping lossless animated WebP of width x height RGB frames (lossless preset 1 of 9).
class WebpEncoder {
 public:
  // Throws std::runtime_error if libwebp cannot start the animation.
  WebpEncoder(int width, int height, Rgb background);
  ~WebpEncoder();
  WebpEncoder(const WebpEncoder&) = delete;
  WebpEncoder& operator=(const WebpEncoder&) = delete;
  // Adds a frame of width x height x 3 bytes (R, G, B, row-major) starting at timestamp_ms.
  // Throws std::runtime_error on a libwebp error.
  void add(const std::uint8_t* rgb, int timestamp_ms);
  // Ends the last frame at end_ms and returns the file's bytes. Throws std::runtime_error.
  std::string finish(int end_ms);

 private:
  int width_, height_;
  void* encoder_ = nullptr;  // WebPAnimEncoder
};

}  // namespace strider::render
