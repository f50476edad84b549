#include "canvas.h"

#include "strider/common/text.h"

#include <cairo-svg.h>

#include <string>

#include <stdexcept>

namespace strider::render {

namespace {

// cairo's stream callback: append what it writes to a std::string.
cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

// `s` with every byte that is not part of valid UTF-8 replaced by '?': cairo refuses invalid
// UTF-8, and a file name is not always valid.
std::string valid_utf8(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const std::size_t n = c < 0x80           ? 1
                          : (c >> 5) == 0x6  ? 2
                          : (c >> 4) == 0xE  ? 3
                          : (c >> 3) == 0x1E ? 4
                                             : 0;
    bool ok = n > 0 && i + n <= s.size() && !(n == 2 && c < 0xC2);
    for (std::size_t k = 1; ok && k < n; ++k)
      ok = (static_cast<unsigned char>(s[i + k]) >> 6) == 0x2;
    if (ok) {
      out.append(s, i, n);
      i += n;
    } else {
      out += '?';
      ++i;
    }
  }
  return out;
}

void check(cairo_status_t status, const char* what) {
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(std::string("cairo cannot ") + what + ": " +
                             cairo_status_to_string(status));
}

// Puts <title> and a <desc> listing every label right after the opening <svg ...> tag, so the
// picture says what it shows to search tools and screen readers.
std::string with_svg_text(const std::string& svg, const std::string& title,
                          const std::vector<std::string>& labels) {
  const auto open = svg.find("<svg");
  const auto end = open == std::string::npos ? open : svg.find('>', open);
  if (end == std::string::npos)
    throw std::runtime_error("cairo wrote an SVG without an <svg> element");
  std::string meta = "\n<title>" + xml_escape(title) + "</title>\n<desc>";
  for (std::size_t i = 0; i < labels.size(); ++i) {
    // Appended piecewise: GCC 12 warns falsely (-Wrestrict, bug 105329) on "\n" + std::string.
    if (i > 0) meta += '\n';
    meta += xml_escape(labels[i]);
  }
  meta += "</desc>";
  return svg.substr(0, end + 1) + meta + svg.substr(end + 1);
}

}  // namespace

Canvas::Canvas(ImageFormat format, int width, int height)
    : format_(format), width_(width), height_(height) {
  // Every picture is drawn whole in memory (4 bytes a pixel): 1e8 pixels is 400 MB.
  constexpr double kMaxPixels = 1e8;
  if (!(width > 0 && height > 0) || double(width) * double(height) > kMaxPixels)
    throw OptionError("a " + std::to_string(width) + " x " + std::to_string(height) +
                      " picture is too large (at most 1e8 pixels): lower --width or --height, "
                      "or draw fewer --times");
  if (format != ImageFormat::svg) {
    surface_ = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  } else {
    surface_ = cairo_svg_surface_create_for_stream(append_to_string, &svg_, width, height);
    if (cairo_surface_status(surface_) == CAIRO_STATUS_SUCCESS)
      cairo_svg_surface_set_document_unit(surface_, CAIRO_SVG_UNIT_PX);
  }
  const cairo_status_t status = cairo_surface_status(surface_);
  if (status != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surface_);
    check(status, "create the picture");
  }
  cr_ = cairo_create(surface_);
  cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  fill_rect({0, 0, double(width), double(height)}, kPage);
}

Canvas::~Canvas() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}

void Canvas::fill_rect(const Rect& r, Rgb colour, double alpha) {
  set_colour(colour, alpha);
  cairo_rectangle(cr_, r.x, r.y, r.w, r.h);
  cairo_fill(cr_);
}

void Canvas::set_colour(Rgb colour, double alpha) {
  cairo_set_source_rgba(cr_, colour.r, colour.g, colour.b, alpha);
}

void Canvas::set_dash(Dash dash, double line_width) {
  cairo_set_line_width(cr_, line_width);
  const double dashed[] = {6 * line_width, 4 * line_width};
  const double dotted[] = {0, 2.5 * line_width};  // zero-length dashes with round caps are dots
  switch (dash) {
    case Dash::solid:
      cairo_set_dash(cr_, nullptr, 0, 0);
      break;
    case Dash::dashed:
      cairo_set_dash(cr_, dashed, 2, 0);
      break;
    case Dash::dotted:
      cairo_set_dash(cr_, dotted, 2, 0);
      break;
  }
}

void Canvas::text(double x, double y, const std::string& raw, double size, Rgb colour, Align align,
                  bool bold) {
  const std::string s = valid_utf8(raw);
  const double w = text_width(s, size, bold);
  const double left = align == Align::left ? x : align == Align::centre ? x - w / 2 : x - w;
  set_colour(colour);
  cairo_move_to(cr_, left, y);
  cairo_show_text(cr_, s.c_str());
  cairo_new_path(cr_);
  if (format_ == ImageFormat::svg) labels_.push_back(s);
}

double Canvas::text_width(const std::string& raw, double size, bool bold) {
  const std::string s = valid_utf8(raw);
  cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr_, s.c_str(), &e);
  return e.x_advance;
}

const std::uint32_t* Canvas::pixels() {
  if (format_ == ImageFormat::svg) throw std::runtime_error("an SVG canvas has no pixels");
  check(cairo_status(cr_), "draw the picture");
  cairo_surface_flush(surface_);
  return reinterpret_cast<const std::uint32_t*>(cairo_image_surface_get_data(surface_));
}

int Canvas::stride() const { return cairo_image_surface_get_stride(surface_); }

std::string Canvas::finish(const std::string& title) {
  check(cairo_status(cr_), "draw the picture");
  if (format_ != ImageFormat::svg) {
    std::string png;
    cairo_surface_flush(surface_);
    check(cairo_surface_write_to_png_stream(surface_, append_to_string, &png), "encode the PNG");
    return png;
  }
  cairo_surface_finish(surface_);  // completes the SVG stream
  check(cairo_surface_status(surface_), "write the SVG");
  return with_svg_text(svg_, title, labels_);
}

std::string xml_escape(const std::string& s) { return escape_markup(s, Markup::xml); }

std::string base_name(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace strider::render
