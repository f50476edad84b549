// GIF animations through giflib: a fixed palette, frames stored as changed rectangles.
#include <gif_lib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "canvas.h"
#include "encode.h"

namespace strider::render {

namespace {

std::array<std::uint8_t, 3> bytes_of(Rgb c) {
  const auto b = [](double v) { return std::uint8_t(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
  return {b(c.r), b(c.g), b(c.b)};
}

Rgb blend(Rgb ink, Rgb ground, double coverage) {
  return {ground.r + (ink.r - ground.r) * coverage, ground.g + (ink.g - ground.g) * coverage,
          ground.b + (ink.b - ground.b) * coverage};
}

// Weighted squared distance (green counts most, blue least, as the eye sees them).
int distance(const std::array<std::uint8_t, 3>& a, int r, int g, int b) {
  const int dr = a[0] - r, dg = a[1] - g, db = a[2] - b;
  return 3 * dr * dr + 4 * dg * dg + 2 * db * db;
}

int write_to_string(GifFileType* gif, const GifByteType* data, int length) {
  static_cast<std::string*>(gif->UserData)
      ->append(reinterpret_cast<const char*>(data), std::size_t(length));
  return length;
}

}  // namespace

Palette::Palette(const std::vector<Rgb>& take_colours)
    : cache_(new std::atomic<std::uint8_t>[std::size_t(1) << 24]) {
  for (std::size_t i = 0; i < (std::size_t(1) << 24); ++i)
    cache_[i].store(kTransparent, std::memory_order_relaxed);
  std::vector<Rgb> candidates = {kPage, kPanel, kGrid, kText, kDimText};
  std::vector<Rgb> inks = {kText, kDimText, kGrid, kPath, kPlanted};
  for (const Rgb& c : take_colours)
    for (double shade : {1.0, 0.8, 0.65, 0.5}) inks.push_back(scaled(c, shade));
  for (const Rgb& ink : inks)
    for (double coverage : {1.0, 0.7, 0.45, 0.25, 0.12})
      candidates.push_back(blend(ink, kPanel, coverage));
  // Text and titles on the page, the path's two strengths.
  for (const Rgb& ink : std::vector<Rgb>{kText, kDimText})
    for (double coverage : {0.7, 0.45, 0.2}) candidates.push_back(blend(ink, kPage, coverage));
  candidates.push_back(blend(kPath, kPanel, 0.35));
  candidates.push_back(blend(kPath, kPanel, 0.9));
  for (int r = 0; r < 5; ++r)
    for (int g = 0; g < 5; ++g)
      for (int b = 0; b < 5; ++b) candidates.push_back({r / 4.0, g / 4.0, b / 4.0});
  for (const Rgb& c : candidates) {
    if (entries_.size() == kTransparent) break;
    const auto e = bytes_of(c);
    const bool near = std::any_of(entries_.begin(), entries_.end(), [&](const auto& x) {
      return distance(x, e[0], e[1], e[2]) < 3 * 9;
    });
    if (!near) entries_.push_back(e);
  }
}

std::uint8_t Palette::index_of(std::uint32_t rgb) const {
  rgb &= 0xFFFFFF;
  const std::uint8_t cached = cache_[rgb].load(std::memory_order_relaxed);
  if (cached != kTransparent) return cached;
  const int r = int(rgb >> 16), g = int((rgb >> 8) & 0xFF), b = int(rgb & 0xFF);
  std::size_t best = 0;
  int best_d = distance(entries_[0], r, g, b);
  for (std::size_t i = 1; i < entries_.size(); ++i) {
    const int d = distance(entries_[i], r, g, b);
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  cache_[rgb].store(std::uint8_t(best), std::memory_order_relaxed);
  return std::uint8_t(best);
}

void Palette::quantise(const std::uint32_t* pixels, std::size_t stride, std::size_t width,
                       std::size_t height, std::uint8_t* indices) const {
  for (std::size_t y = 0; y < height; ++y) {
    const std::uint32_t* row = pixels + y * stride;
    std::uint8_t* out = indices + y * width;
    std::uint32_t last = ~0u;  // no pixel: the top byte of a pixel is ignored, not all ones
    std::uint8_t last_index = 0;
    for (std::size_t x = 0; x < width; ++x) {
      const std::uint32_t p = row[x] & 0xFFFFFF;
      if (p != last) last = p, last_index = index_of(p);  // runs of one colour are most pixels
      out[x] = last_index;
    }
  }
}

GifEncoder::GifEncoder(int width, int height, const Palette& palette)
    : width_(width), height_(height) {
  int error = 0;
  GifFileType* gif = EGifOpen(&bytes_, write_to_string, &error);
  if (!gif)
    throw std::runtime_error(std::string("giflib cannot start a GIF: ") + GifErrorString(error));
  gif_ = gif;
  try {
    start(palette);
  } catch (...) {
    EGifCloseFile(gif, &error);
    gif_ = nullptr;
    throw;
  }
}

void GifEncoder::start(const Palette& palette) {
  auto* gif = static_cast<GifFileType*>(gif_);
  GifColorType colours[256] = {};
  const auto& entries = palette.entries();
  for (std::size_t i = 0; i < 256; ++i) {
    const auto& e = entries[std::min(i, entries.size() - 1)];
    colours[i] = {e[0], e[1], e[2]};
  }
  ColorMapObject* map = GifMakeMapObject(256, colours);
  if (!map) throw std::runtime_error("giflib cannot make the GIF palette");
  EGifSetGifVersion(gif, true);
  const int status = EGifPutScreenDesc(gif, width_, height_, 8, 0, map);
  GifFreeMapObject(map);
  check(status, "write the GIF screen descriptor");
  // NETSCAPE2.0: loop forever.
  static const GifByteType loop[3] = {1, 0, 0};
  check(EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE), "start the loop extension");
  check(EGifPutExtensionBlock(gif, 11, "NETSCAPE2.0"), "write the loop extension");
  check(EGifPutExtensionBlock(gif, 3, loop), "write the loop extension");
  check(EGifPutExtensionTrailer(gif), "end the loop extension");
}

GifEncoder::~GifEncoder() {
  if (gif_) {
    int error = 0;
    EGifCloseFile(static_cast<GifFileType*>(gif_), &error);
  }
}

void GifEncoder::check(int status, const char* what) {
  if (status != GIF_OK)
    throw std::runtime_error(std::string("giflib cannot ") + what + ": " +
                             GifErrorString(static_cast<GifFileType*>(gif_)->Error));
}

void GifEncoder::add(const std::uint8_t* indices, int delay_cs) {
  auto* gif = static_cast<GifFileType*>(gif_);
  const std::size_t w = std::size_t(width_), h = std::size_t(height_);
  // The rectangle that changed since the previous frame (all of the first).
  std::size_t x0 = 0, y0 = 0, x1 = w, y1 = h;
  if (!first_) {
    x0 = w, y0 = h, x1 = 0, y1 = 0;
    for (std::size_t y = 0; y < h; ++y) {
      const std::uint8_t *a = indices + y * w, *b = previous_.data() + y * w;
      if (std::memcmp(a, b, w) == 0) continue;
      std::size_t l = 0, r = w;
      while (a[l] == b[l]) ++l;
      while (a[r - 1] == b[r - 1]) --r;
      x0 = std::min(x0, l), x1 = std::max(x1, r), y0 = std::min(y0, y), y1 = y + 1;
    }
    if (x1 <= x0) x0 = 0, y0 = 0, x1 = 1, y1 = 1;  // nothing changed: one transparent pixel
  }
  GraphicsControlBlock gcb{};
  gcb.DisposalMode = DISPOSE_DO_NOT;
  gcb.UserInputFlag = false;
  gcb.DelayTime = delay_cs;
  gcb.TransparentColor = first_ ? NO_TRANSPARENT_COLOR : Palette::kTransparent;
  GifByteType extension[4];
  EGifGCBToExtension(&gcb, extension);
  check(EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, 4, extension), "write a frame delay");
  check(EGifPutImageDesc(gif, int(x0), int(y0), int(x1 - x0), int(y1 - y0), false, nullptr),
        "start a frame");
  rect_.resize(x1 - x0);
  for (std::size_t y = y0; y < y1; ++y) {
    const std::uint8_t* row = indices + y * w;
    if (first_) {
      std::copy(row + x0, row + x1, rect_.begin());
    } else {
      const std::uint8_t* before = previous_.data() + y * w;
      for (std::size_t x = x0; x < x1; ++x)
        rect_[x - x0] = row[x] == before[x] ? Palette::kTransparent : row[x];
    }
    check(EGifPutLine(gif, rect_.data(), int(rect_.size())), "write a frame");
  }
  previous_.assign(indices, indices + w * h);
  first_ = false;
}

std::string GifEncoder::finish() {
  int error = 0;
  auto* gif = static_cast<GifFileType*>(gif_);
  gif_ = nullptr;
  if (EGifCloseFile(gif, &error) != GIF_OK)
    throw std::runtime_error(std::string("giflib cannot end the GIF: ") + GifErrorString(error));
  return std::move(bytes_);
}

}  // namespace strider::render
