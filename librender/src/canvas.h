#pragma once
// A cairo drawing surface that becomes PNG or SVG bytes (or hands its pixels to an animation), and
// the drawing helpers the pictures share (text, lines, dashes). Private to strider_render.
#include <cairo.h>

#include <cstdint>
#include <string>
#include <vector>

#include "strider/render/render.h"

namespace strider::render {

// The dark theme of every picture: the default colours (green, yellow, white) need a dark ground.
inline constexpr Rgb kPage{0.082, 0.086, 0.106};
inline constexpr Rgb kPanel{0.118, 0.122, 0.149};
inline constexpr Rgb kGrid{0.215, 0.220, 0.255};
inline constexpr Rgb kText{0.86, 0.87, 0.90};
inline constexpr Rgb kDimText{0.58, 0.60, 0.65};
inline constexpr Rgb kPath{0.33, 0.58, 0.80};  // steel blue: apart from every default figure colour
inline constexpr Rgb kPlanted{1.00, 0.33, 0.22};  // red-orange foot markers

enum class Align { left, centre, right };
enum class Dash { solid, dashed, dotted };

class Canvas {
 public:
  // An SVG surface for ImageFormat::svg, else a raster (RGB24) one. Throws std::runtime_error if
  // cairo cannot make the surface (e.g. out of memory).
  Canvas(ImageFormat format, int width, int height);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  cairo_t* cr() { return cr_; }
  int width() const { return width_; }
  int height() const { return height_; }

  void fill_rect(const Rect& r, Rgb colour, double alpha = 1);
  void set_colour(Rgb colour, double alpha = 1);
  void set_dash(Dash dash, double line_width);
  // Draws one line of text with its baseline at y. Every label is also kept, so that the SVG
  // can carry its labels as searchable text (cairo draws SVG glyphs as outlines).
  void text(double x, double y, const std::string& s, double size, Rgb colour,
            Align align = Align::left, bool bold = false);
  double text_width(const std::string& s, double size, bool bold = false);

  // The pixels of a raster canvas after drawing so far: rows `stride()` bytes apart, each pixel
  // a native-endian 0x00RRGGBB word. Throws std::runtime_error for an SVG canvas or a cairo error.
  const std::uint32_t* pixels();
  int stride() const;

  // Finishes drawing and returns the encoded file. Throws std::runtime_error on a cairo error.
  std::string finish(const std::string& title);

 private:
  ImageFormat format_;
  int width_, height_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
  std::string svg_;                  // the SVG stream, as cairo writes it
  std::vector<std::string> labels_;  // SVG: every text drawn, in order
};

// Renders into a canvas of the output's format (PNG or SVG: OptionError for an animation format)
// and writes the result atomically to `output`. `draw` does the drawing; nothing is written if
// it throws.
template <class Draw>
void render_to_file(const std::string& output, int width, int height, const std::string& title,
                    Draw&& draw);

// Escapes &, <, >, " and ' for XML text and attribute values.
std::string xml_escape(const std::string& s);

// Multiplies the colour by `factor` (darker below 1).
inline Rgb scaled(Rgb c, double factor) { return {c.r * factor, c.g * factor, c.b * factor}; }

// The file name of a path, without directories.
std::string base_name(const std::string& path);

}  // namespace strider::render

#include "strider/common/fileio.h"

template <class Draw>
void strider::render::render_to_file(const std::string& output, int width, int height,
                                     const std::string& title, Draw&& draw) {
  const ImageFormat format = format_for_path(output);
  if (is_animation(format))
    throw OptionError("a chart is a still picture: write '" + output + "' as .png or .svg");
  Canvas canvas(format, width, height);
  draw(canvas);
  write_file_atomic(output, canvas.finish(title));
}
