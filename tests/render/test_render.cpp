// strider_render: the pictures decode, have the asked size, show a figure in every cell, change
// with the data, are well-formed SVG, and fail cleanly; the real golden takes and loss CSV.
#include <cairo.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "strider/common/fileio.h"
#include "strider/motion/edit.h"
#include "strider/render/render.h"
#include "support/render_helpers.h"

using namespace strider;
using namespace strider::motion;
using namespace strider::render;
namespace fs = std::filesystem;

namespace {

const std::string& kProfiles = test::kProfilesDir;
using test::golden_take;
using test::read_all;
using test::shows;

fs::path scratch(const std::string& name) { return test::scratch_in("strider-render-test", name); }

// A decoded PNG (cairo reads it back, as a viewer would).
class Image {
 public:
  explicit Image(const fs::path& path)
      : surface_(cairo_image_surface_create_from_png(path.c_str())) {}
  ~Image() { cairo_surface_destroy(surface_); }
  Image(const Image&) = delete;
  Image& operator=(const Image&) = delete;
  bool ok() const { return cairo_surface_status(surface_) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(surface_); }
  int height() const { return cairo_image_surface_get_height(surface_); }
  std::uint32_t raw(int x, int y) const {
    const unsigned char* row = cairo_image_surface_get_data(surface_) +
                               std::ptrdiff_t(y) * cairo_image_surface_get_stride(surface_);
    return reinterpret_cast<const std::uint32_t*>(row)[x];
  }
  Rgb pixel(int x, int y) const { return test::rgb_of(raw(x, y)); }

 private:
  cairo_surface_t* surface_;
};

int pixels_showing(const Image& image, const Rect& r, Rgb colour) {
  int n = 0;
  for (int y = int(r.y); y < int(r.y + r.h) && y < image.height(); ++y)
    for (int x = int(r.x); x < int(r.x + r.w) && x < image.width(); ++x)
      n += shows(image.pixel(x, y), colour);
  return n;
}

int pixels_differing(const Image& a, const Image& b, const Rect& r) {
  int n = 0;
  for (int y = int(r.y); y < int(r.y + r.h); ++y)
    for (int x = int(r.x); x < int(r.x + r.w); ++x)
      n += (a.raw(x, y) & 0xFFFFFF) != (b.raw(x, y) & 0xFFFFFF);
  return n;
}

// A minimal well-formedness check (a tag stack, no external XML library): "" if `xml` has one
// root element, every tag closed in order, quoted attributes without '<', and only the five
// predefined or numeric entities; otherwise what is wrong. `root` gets the root's name.
std::string xml_problem(const std::string& xml, std::string* root = nullptr) {
  std::vector<std::string> open;
  int roots = 0;
  std::size_t i = 0;
  const auto name_char = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == ':' || c == '_' || c == '-' ||
           c == '.';
  };
  const auto read_name = [&]() {
    const std::size_t start = i;
    while (i < xml.size() && name_char(xml[i])) ++i;
    return xml.substr(start, i - start);
  };
  const auto skip_space = [&]() {
    while (i < xml.size() && std::isspace(static_cast<unsigned char>(xml[i]))) ++i;
  };
  const auto entity_ok = [&](std::size_t at) {
    const auto semi = xml.find(';', at);
    if (semi == std::string::npos || semi - at > 10) return false;
    const std::string e = xml.substr(at + 1, semi - at - 1);
    if (e == "amp" || e == "lt" || e == "gt" || e == "quot" || e == "apos") return true;
    if (e.size() > 1 && e[0] == '#')
      return e.find_first_not_of(e[1] == 'x' ? "0123456789abcdefABCDEF" : "0123456789",
                                 e[1] == 'x' ? 2 : 1) == std::string::npos &&
             e.size() > (e[1] == 'x' ? 2u : 1u);
    return false;
  };
  const auto skip_past = [&](const std::string& end) {
    const auto at = xml.find(end, i);
    if (at == std::string::npos) return false;
    i = at + end.size();
    return true;
  };
  while (i < xml.size()) {
    const char c = xml[i];
    if (c == '&') {
      if (!entity_ok(i)) return "a bare '&' at byte " + std::to_string(i);
      ++i;
    } else if (c != '<') {
      if (open.empty() && !std::isspace(static_cast<unsigned char>(c)))
        return "text outside the root at byte " + std::to_string(i);
      ++i;
    } else if (xml.compare(i, 4, "<!--") == 0) {
      if (!skip_past("-->")) return "an unclosed comment";
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      if (open.empty() || !skip_past("]]>")) return "a misplaced or unclosed CDATA section";
    } else if (xml.compare(i, 2, "<?") == 0 || xml.compare(i, 2, "<!") == 0) {
      if (roots > 0 || !skip_past(">")) return "a declaration after the root or unclosed";
    } else if (xml.compare(i, 2, "</") == 0) {
      i += 2;
      const std::string name = read_name();
      skip_space();
      if (i >= xml.size() || xml[i] != '>') return "a malformed end tag </" + name;
      if (open.empty() || open.back() != name)
        return "</" + name + "> closes " +
               (open.empty() ? std::string("nothing") : "<" + open.back() + ">");
      open.pop_back();
      ++i;
    } else {
      ++i;
      const std::string name = read_name();
      if (name.empty()) return "a '<' without a tag name at byte " + std::to_string(i);
      if (open.empty() && roots++ > 0) return "a second root element <" + name + ">";
      if (open.empty() && root) *root = name;
      std::vector<std::string> attributes;
      for (;;) {
        skip_space();
        if (i >= xml.size()) return "an unclosed tag <" + name;
        if (xml[i] == '>' || xml.compare(i, 2, "/>") == 0) break;
        const std::string attribute = read_name();
        skip_space();
        if (attribute.empty() || i >= xml.size() || xml[i] != '=')
          return "a malformed attribute in <" + name;
        ++i;
        skip_space();
        if (i >= xml.size() || (xml[i] != '"' && xml[i] != '\''))
          return "an unquoted attribute " + attribute;
        const char quote = xml[i++];
        const auto end = xml.find(quote, i);
        if (end == std::string::npos) return "an unclosed attribute value " + attribute;
        for (std::size_t k = i; k < end; ++k) {
          if (xml[k] == '<') return "a '<' in attribute " + attribute;
          if (xml[k] == '&' && !entity_ok(k)) return "a bare '&' in attribute " + attribute;
        }
        if (std::find(attributes.begin(), attributes.end(), attribute) != attributes.end())
          return "a repeated attribute " + attribute + " in <" + name + ">";
        attributes.push_back(attribute);
        i = end + 1;
      }
      if (xml[i] == '>') {
        open.push_back(name);
        ++i;
      } else {
        i += 2;
      }
    }
  }
  if (!open.empty()) return "<" + open.back() + "> is never closed";
  if (roots == 0) return "no root element";
  return "";
}

}  // namespace

TEST_CASE("option values: colours, output formats, views", "[render]") {
  const Rgb orange = parse_color("#ff8000");
  CHECK(orange.r == 1.0);
  CHECK(orange.g == Approx(128 / 255.0));
  CHECK(orange.b == 0.0);
  CHECK(parse_color("GREEN").g > 0.8);
  CHECK_THROWS_AS(parse_color("#ff80"), OptionError);
  CHECK_THROWS_WITH(parse_color("purple-ish"), Catch::Contains("unknown colour 'purple-ish'"));
  CHECK(format_for_path("a/b.PNG") == ImageFormat::png);
  CHECK(format_for_path("b.svg") == ImageFormat::svg);
  CHECK_THROWS_WITH(format_for_path("b.jpg"),
                    Catch::Contains("must end in .png, .svg, .gif or .webp"));
  CHECK_THROWS_AS(format_for_path(".png"), OptionError);
  CHECK(parse_view("side").azimuth_deg == 90);
  CHECK(parse_view("front").azimuth_deg == 180);
  CHECK(parse_view("top").elevation_deg == 90);
  CHECK(parse_view("-30.5").azimuth_deg == -30.5);
  CHECK_THROWS_AS(parse_view("sideways"), OptionError);
  CHECK(parse_view("-360").azimuth_deg == -360);
  CHECK_THROWS_WITH(parse_view("1e308"), "azimuth 1e308 is not in [-360, 360] degrees");
}

TEST_CASE("tracks: units, the path node, bones and planted feet of the golden takes",
          "[render][data]") {
  const FigureTrack walk = make_track(golden_take("dataset-2_walk_normal_013.bvh"), kProfiles);
  const auto doc = read_bvh_file(test::golden("dataset-2_walk_normal_013.bvh").string());
  CHECK(walk.profile == "bandai");
  CHECK(walk.metres_per_unit == 0.01);
  CHECK(walk.height_m > 1.2);
  CHECK(walk.height_m < 1.9);
  CHECK(walk.frames == 210);
  CHECK(walk.path_node == doc.find_joint("Hips"));
  // The static ROOT to the walking hips is a translation, not a bone; the legs are bones.
  CHECK(walk.bone[std::size_t(doc.find_joint("Hips"))] == 0);
  CHECK(walk.bone[std::size_t(doc.find_joint("LowerLeg_L"))] == 1);
  REQUIRE(walk.feet.size() == 4);
  for (std::size_t k = 0; k < 4; ++k) {
    int planted = 0;
    for (int f = 0; f < walk.frames; ++f) {
      if (!walk.is_planted(f, k)) continue;
      ++planted;
      CHECK(walk.at(f)[walk.feet[k]].y < (k % 2 == 0 ? 0.18 : 0.10));
    }
    // A walk keeps each foot down for part of every stride, never all of it.
    CHECK(planted > walk.frames / 8);
    CHECK(planted < walk.frames * 7 / 8);
  }

  const FigureTrack cmu = make_track(golden_take("cmu_131_01.bvh"), kProfiles);
  CHECK(cmu.profile == "cmu");
  CHECK(cmu.metres_per_unit == Approx(0.056444));
  CHECK(cmu.feet.size() == 4);

  // Without profiles: units guessed from the height (cm here), no feet, the path still on the hips.
  const FigureTrack guessed = make_track(golden_take("dataset-2_walk_normal_013.bvh"), "");
  CHECK(guessed.profile.empty());
  CHECK(guessed.metres_per_unit == 0.01);
  CHECK(guessed.feet.empty());
  CHECK(guessed.path_node == doc.find_joint("Hips"));
}

TEST_CASE("filmstrip PNG: decodes at the asked size with a figure in every cell",
          "[render][data]") {
  const std::vector<Take> takes = {golden_take("dataset-2_walk_normal_013.bvh"),
                                   golden_take("dataset-2_walk_elderly_001.bvh")};
  FilmstripOptions options;
  options.times = 5;
  options.width = 1100;
  options.height = 760;
  options.profiles_dir = kProfiles;
  const auto path = scratch("strip.png");
  fs::remove(path);
  CHECK(render_filmstrip(takes, options, path.string()).empty());

  const Image image(path);
  REQUIRE(image.ok());
  CHECK(image.width() == 1100);
  CHECK(image.height() == 760);

  std::vector<FigureTrack> tracks;
  for (const auto& t : takes) tracks.push_back(make_track(t, kProfiles));
  const FilmstripLayout layout = filmstrip_layout(tracks, options);
  REQUIRE(layout.times.size() == 5);
  CHECK(layout.times.back() == Approx(413 / 30.0).epsilon(1e-4));
  // The 7 s take has ended by the last two times of the 13.8 s one.
  CHECK(std::vector<int>(layout.ended.begin(), layout.ended.begin() + 5) ==
        std::vector<int>{0, 0, 0, 1, 1});
  for (std::size_t column = 0; column < 5; ++column) {
    int in_column = 0;
    for (std::size_t row = 0; row < takes.size(); ++row) {
      const std::size_t i = layout.index(row, column);
      if (layout.ended[i]) continue;
      const int n = pixels_showing(image, layout.cells[i], default_color(row));
      INFO("take " << row << ", time " << layout.times[column] << " s: " << n << " figure pixels");
      CHECK(n >= 300);
      in_column += n;
    }
    CHECK(in_column >= 600);
  }
}

TEST_CASE("the figure-pixel check fails on a blank picture and on the wrong colour", "[render]") {
  const auto path = scratch("blank.png");
  {
    cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, 200, 100);
    cairo_t* cr = cairo_create(s);
    cairo_set_source_rgb(cr, 0.118, 0.122, 0.149);
    cairo_paint(cr);
    cairo_destroy(cr);
    REQUIRE(cairo_surface_write_to_png(s, path.c_str()) == CAIRO_STATUS_SUCCESS);
    cairo_surface_destroy(s);
  }
  const Image blank(path);
  REQUIRE(blank.ok());
  for (std::size_t k = 0; k < 3; ++k)
    CHECK(pixels_showing(blank, {0, 0, 200, 100}, default_color(k)) == 0);

  // A figure drawn in cyan shows no green anywhere, and cyan in every cell.
  FilmstripOptions options;
  options.times = 3;
  options.colors = {parse_color("cyan")};
  const Take walk = golden_take("dataset-2_walk_normal_013.bvh");
  const auto cyan = scratch("cyan.png");
  render_filmstrip({walk}, options, cyan.string());
  const Image image(cyan);
  REQUIRE(image.ok());
  CHECK(pixels_showing(image, {0, 0, double(image.width()), double(image.height())},
                       default_color(0)) < 20);
  const auto layout = filmstrip_layout({make_track(walk, "")}, options);
  for (const Rect& cell : layout.cells)
    CHECK(pixels_showing(image, cell, options.colors[0]) >= 300);
}

TEST_CASE("the filmstrip of two different takes differs from the same take twice",
          "[render][data]") {
  FilmstripOptions options;
  options.times = 4;
  options.profiles_dir = kProfiles;
  const Take walk = golden_take("dataset-2_walk_normal_013.bvh");
  const Take turn = golden_take("dataset-2_walk-turn-left_normal_001.bvh");
  const auto same = scratch("same.png"), different = scratch("different.png"),
             one = scratch("one.png");
  render_filmstrip({walk, walk}, options, same.string());
  render_filmstrip({walk, turn}, options, different.string());
  render_filmstrip({walk}, options, one.string());
  const Image a(same), b(different), single(one);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  REQUIRE(single.ok());
  REQUIRE(a.width() == b.width());
  REQUIRE(a.height() == b.height());
  CHECK(single.height() < a.height());  // one row fewer

  const auto layout =
      filmstrip_layout({make_track(walk, kProfiles), make_track(turn, kProfiles)}, options);
  for (std::size_t column = 0; column < 4; ++column) {
    // The first row (the walk in both) is drawn identically; the second shows another take.
    CHECK(pixels_differing(a, b, layout.cells[layout.index(0, column)]) == 0);
    CHECK(pixels_differing(a, b, layout.cells[layout.index(1, column)]) > 500);
  }
  // The one-take strip has no second (yellow) figure anywhere.
  CHECK(pixels_showing(single, {0, 0, double(single.width()), double(single.height())},
                       default_color(1)) < 20);
}

TEST_CASE("the XML check catches what is not well-formed", "[render]") {
  std::string root;
  CHECK(
      xml_problem("<?xml version=\"1.0\"?>\n<svg a=\"1\"><g/><text>x &amp; y</text></svg>\n", &root)
          .empty());
  CHECK(root == "svg");
  CHECK(xml_problem("<svg><g></svg>") != "");
  CHECK(xml_problem("<svg><g/>") != "");
  CHECK(xml_problem("<svg>a & b</svg>") != "");
  CHECK(xml_problem("<svg a=\"<\"/>") != "");
  CHECK(xml_problem("<svg/><svg/>") != "");
  CHECK(xml_problem("<svg a=1/>") != "");
}

TEST_CASE("filmstrip SVG: well-formed XML that names the files", "[render][data]") {
  Take odd = golden_take("dataset-2_run_normal_001.bvh");
  odd.label = "run <fast> & \"light\".bvh";  // must be escaped in the SVG
  const std::vector<Take> takes = {odd, golden_take("cmu_131_01.bvh")};
  FilmstripOptions options;
  options.times = 3;
  options.profiles_dir = kProfiles;
  const auto path = scratch("strip.svg");
  render_filmstrip(takes, options, path.string());
  const std::string svg = read_all(path);
  std::string root;
  CHECK(xml_problem(svg, &root) == "");
  CHECK(root == "svg");
  CHECK(svg.find("run &lt;fast&gt; &amp; &quot;light&quot;.bvh") != std::string::npos);
  CHECK(svg.find("cmu_131_01.bvh") != std::string::npos);
  CHECK(svg.find("t = 0.00 s") != std::string::npos);
}

TEST_CASE("curves chart: a foot joint of two golden takes on one chart", "[render][data]") {
  const std::vector<Take> takes = {golden_take("dataset-2_walk_normal_013.bvh"),
                                   golden_take("dataset-2_walk_elderly_001.bvh")};
  ChartOptions options;
  options.profiles_dir = kProfiles;
  const auto path = scratch("curves.png");
  render_curves(takes, "Foot_L", options, path.string());
  const Image image(path);
  REQUIRE(image.ok());
  CHECK(image.width() == 1200);
  CHECK(image.height() == 800);
  const Rect all{0, 0, 1200, 800};
  CHECK(pixels_showing(image, all, default_color(0)) > 1500);
  CHECK(pixels_showing(image, all, default_color(1)) > 1500);

  const auto svg = scratch("curves.svg");
  render_curves(takes, "Foot_L", options, svg.string());
  const std::string text = read_all(svg);
  CHECK(xml_problem(text) == "");
  CHECK(text.find("dataset-2_walk_elderly_001.bvh") != std::string::npos);
  CHECK(text.find("time (s)") != std::string::npos);
}

TEST_CASE("curves of an unknown joint fails naming it, and leaves the old picture",
          "[render][data]") {
  const auto path = scratch("kept/kept.png");  // its own directory: no other test writes there
  write_file_atomic(path.string(), "old");
  CHECK_THROWS_WITH(render_curves({golden_take("cmu_131_01.bvh")}, "Foot_L", {}, path.string()),
                    Catch::Contains("cmu_131_01.bvh: no joint 'Foot_L' (joints: Hips, "));
  CHECK(read_all(path) == "old");
  for (const auto& e : fs::directory_iterator(path.parent_path()))
    CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
  CHECK_THROWS_WITH(
      render_loss({read_loss_csv(std::string(STRIDER_SOURCE_DIR) +
                                 "/samples/models/bandai-locomotion.autoencoder-loss.csv")},
                  {}, (path.parent_path() / "missing" / "x.png").string()),
      Catch::Contains("x.png: cannot create a temporary file"));
}

TEST_CASE("loss chart: the committed autoencoder loss, a log axis for a wide span",
          "[render][data]") {
  const auto curve = read_loss_csv(std::string(STRIDER_SOURCE_DIR) +
                                   "/samples/models/bandai-locomotion.autoencoder-loss.csv");
  CHECK(curve.label == "bandai-locomotion.autoencoder-loss.csv");
  REQUIRE(curve.epoch.size() == 28);
  CHECK(curve.epoch[0] == 1);
  CHECK(curve.train[0] == Approx(0.104076359));
  CHECK(curve.validation[27] == Approx(0.00340231565));
  // 0.104 down to 0.0034: a factor of 31, over the 10 a log axis needs.
  CHECK(loss_uses_log_scale({curve}));
  CHECK(loss_uses_log_scale({{"wide", {1, 2, 3}, {0.5, 0.05, 0.004}, {0.3, NAN, 0.01}}}));
  CHECK_FALSE(loss_uses_log_scale({{"flat", {1, 2}, {0.5, 0.2}, {0.3, NAN}}}));

  const auto path = scratch("loss.png");
  render_loss({curve}, {}, path.string());
  const Image image(path);
  REQUIRE(image.ok());
  CHECK(image.width() == 1000);
  CHECK(image.height() == 600);
  CHECK(pixels_showing(image, {0, 0, 1000, 600}, default_color(0)) > 1500);
}

TEST_CASE("malformed loss CSVs fail with the file and line", "[render]") {
  const auto path = scratch("bad.csv").string();
  write_file_atomic(path,
                    "epoch,train_loss,validation_loss,seconds\n1,0.5,0.4,1.0\n2,abc,0.3,1.0\n");
  CHECK_THROWS_WITH(read_loss_csv(path),
                    Catch::Contains("bad.csv:3: expected a number for train_loss, found 'abc'"));
  write_file_atomic(path, "epoch,train_loss,validation_loss,seconds\n1,0.5,0.4\n");
  CHECK_THROWS_WITH(read_loss_csv(path),
                    Catch::Contains("bad.csv:2: expected 4 comma-separated values, found 3"));
  write_file_atomic(path, "step,loss\n1,0.5\n");
  CHECK_THROWS_WITH(
      read_loss_csv(path),
      Catch::Contains("bad.csv:1: expected a header naming the columns epoch and train_loss"));
  write_file_atomic(path, "epoch,train_loss\n\n");
  CHECK_THROWS_WITH(read_loss_csv(path), Catch::Contains("bad.csv: no loss rows"));
  // An empty validation field is a missing value, not an error.
  write_file_atomic(path, "epoch,train_loss,validation_loss\r\n1,0.5,\r\n2,0.25,nan\r\n");
  const auto ok = read_loss_csv(path);
  CHECK(ok.train == std::vector<double>{0.5, 0.25});
  CHECK(std::isnan(ok.validation[0]));
}

TEST_CASE("bad filmstrip options are option errors", "[render][data]") {
  const std::vector<FigureTrack> tracks = {
      make_track(golden_take("dataset-2_run_normal_001.bvh"), kProfiles)};
  FilmstripOptions options;
  options.times = 0;
  CHECK_THROWS_AS(filmstrip_layout(tracks, options), OptionError);
  options.times = 20;
  options.width = 300;
  CHECK_THROWS_WITH(filmstrip_layout(tracks, options), Catch::Contains("too little room"));
}

TEST_CASE("overlaid filmstrip: one row with every take in every cell", "[render][data]") {
  const Take walk = golden_take("dataset-2_walk_normal_013.bvh");
  const std::vector<Take> takes = {walk, {"corrupted", corrupt(walk.doc, {})}};
  FilmstripOptions options;
  options.times = 4;
  options.overlay = true;
  options.profiles_dir = kProfiles;
  const auto path = scratch("overlay.png");
  render_filmstrip(takes, options, path.string());
  const Image image(path);
  REQUIRE(image.ok());
  std::vector<FigureTrack> tracks;
  for (const auto& t : takes) tracks.push_back(make_track(t, kProfiles));
  const FilmstripLayout layout = filmstrip_layout(tracks, options);
  REQUIRE(layout.cells.size() == 4);  // one row
  CHECK(image.height() == layout.height);
  options.overlay = false;
  CHECK(filmstrip_layout(tracks, options).height > layout.height);  // two rows side by side
  for (std::size_t column = 0; column < 4; ++column) {
    CHECK(&layout.cell(1, column) == &layout.cell(0, column));
    for (std::size_t take = 0; take < 2; ++take) {
      INFO("time " << layout.times[column] << ", take " << take);
      CHECK(pixels_showing(image, layout.cell(take, column), default_color(take)) >= 300);
    }
  }
}
