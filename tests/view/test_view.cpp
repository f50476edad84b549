// strider_view: the page's data decode to our forward kinematics in metres, the planted flags
// and path are make_track's, the page is one self-contained file, and bad input fails cleanly.
#include <zlib.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "strider/common/fileio.h"
#include "strider/motion/info.h"
#include "strider/motion/kinematics.h"
#include "strider/view/view.h"
#include "support/render_helpers.h"

using namespace strider;
namespace fs = std::filesystem;

namespace {

const std::string& kProfiles = test::kProfilesDir;
using test::golden_take;

std::string unbase64(const std::string& text) {
  static const std::string table =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::uint32_t bits = 0;
  int count = 0;
  for (char c : text) {
    if (c == '=') break;
    bits = bits << 6 | std::uint32_t(table.find(c));
    if ((count += 6) >= 8) {
      count -= 8;
      out += char((bits >> count) & 0xff);
    }
  }
  return out;
}

std::vector<float> floats(const std::string& b64) {
  const std::string bytes = unbase64(b64);
  std::vector<float> out(bytes.size() / 4);
  std::memcpy(out.data(), bytes.data(), out.size() * 4);
  return out;
}

std::string gunzip(const std::string& bytes) {
  z_stream z{};
  REQUIRE(inflateInit2(&z, 15 + 16) == Z_OK);
  std::string out;
  char buffer[65536];
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  z.avail_in = uInt(bytes.size());
  int status = Z_OK;
  while (status == Z_OK) {
    z.next_out = reinterpret_cast<Bytef*>(buffer);
    z.avail_out = sizeof buffer;
    status = inflate(&z, Z_NO_FLUSH);
    out.append(buffer, sizeof buffer - z.avail_out);
  }
  inflateEnd(&z);
  CHECK(status == Z_STREAM_END);
  return out;
}

// The JSON in the page's <script type="application/json" id="ID"> element.
nlohmann::json script_json(const std::string& page, const std::string& id) {
  const std::string open = "<script type=\"application/json\" id=\"" + id + "\">";
  const std::size_t a = page.find(open);
  REQUIRE(a != std::string::npos);
  const std::size_t b = page.find("</script>", a);
  return nlohmann::json::parse(page.substr(a + open.size(), b - a - open.size()));
}

}  // namespace

TEST_CASE("base64 matches RFC 4648's test vectors", "[view]") {
  CHECK(view::base64("") == "");
  CHECK(view::base64("f") == "Zg==");
  CHECK(view::base64("fo") == "Zm8=");
  CHECK(view::base64("foo") == "Zm9v");
  CHECK(view::base64("foob") == "Zm9vYg==");
  CHECK(view::base64("fooba") == "Zm9vYmE=");
  CHECK(view::base64("foobar") == "Zm9vYmFy");
  CHECK(unbase64(view::base64(std::string("\0\xff\x80x", 4))) == std::string("\0\xff\x80x", 4));
}

TEST_CASE("the output must be an .html page", "[view]") {
  CHECK_NOTHROW(view::check_output_path("out/view.html"));
  CHECK_NOTHROW(view::check_output_path("VIEW.HTM"));
  CHECK_THROWS_AS(view::check_output_path("view.png"), view::OptionError);
  CHECK_THROWS_AS(view::check_output_path("dir/.html"), view::OptionError);
  CHECK_THROWS_WITH(view::check_output_path("a.bvh"),
                    "the output 'a.bvh' must end in .html or .htm");
  CHECK(view::hex_color(render::default_color(0)) == "#5cd96b");
  CHECK(view::hex_color({1, 0, 0.5}) == "#ff0080");
}

TEST_CASE("a take's data: forward kinematics in metres, make_track's feet and path",
          "[view][data]") {
  for (const std::string name : {"dataset-2_walk_elderly_001.bvh", "cmu_131_01.bvh"}) {
    INFO(name);
    const render::Take take = golden_take(name);
    const render::FigureTrack track = render::make_track(take, kProfiles);
    const auto data = view::take_data(track, take.doc, render::default_color(1));
    CHECK(data["frames"] == take.doc.frame_count);
    CHECK(data["nodes"] == int(take.doc.joints.size()));
    CHECK(data["joints"] == take.doc.joint_count());
    CHECK(data["color"] == "#fad440");
    CHECK(data["names"][0] == take.doc.joints[0].name);
    std::string root_channels;
    for (motion::Channel c : take.doc.joints[0].channels) {
      if (!root_channels.empty()) root_channels += ' ';
      root_channels += to_string(c);
    }
    CHECK(root_channels.rfind("Xposition Yposition Zposition", 0) == 0);
    CHECK(data["channels"][0] == root_channels);
    CHECK(data["channels"][take.doc.joints.size() - 1] == "");  // the last node is an End Site
    CHECK(data["feet"].size() == 4);

    // Independently: FK times the unit guessed from the height (info.h), within 1 mm.
    const motion::WorldMotion world = motion::forward_kinematics(take.doc);
    const double metres = motion::summarize(take.doc, name).metres_per_unit;
    const std::vector<float> p = floats(data["positions"]);
    REQUIRE(p.size() == world.positions.size() * 3);
    double worst = 0;
    for (std::size_t i = 0; i < world.positions.size(); ++i) {
      const motion::vec3 q = world.positions[i] * metres;
      worst = std::max(worst, std::hypot(p[3 * i] - q.x, p[3 * i + 1] - q.y, p[3 * i + 2] - q.z));
    }
    CHECK(worst < 1e-3);

    const std::string planted = data["planted"];
    REQUIRE(planted.size() == std::size_t(track.frames) * 4);
    int down = 0;
    for (int f = 0; f < track.frames; ++f)
      for (std::size_t k = 0; k < 4; ++k) {
        CHECK((planted[std::size_t(f) * 4 + k] == '1') == track.is_planted(f, k));
        down += track.is_planted(f, k);
      }
    CHECK(down > track.frames);  // walking: feet are planted most of the time
    const std::vector<float> path = floats(data["path"]);
    REQUIRE(path.size() == std::size_t(track.frames) * 3);
    CHECK(path[3 * 100] == float(track.at(100)[track.path_node].x));
    CHECK(path[3 * 100 + 1] == 0.0f);
  }
}

TEST_CASE("the page is one file with three.js and the data embedded", "[view][data]") {
  if (!view::player_available()) {
    WARN("built without three.js (run scripts/dev/setup.sh): the page cannot be made");
    CHECK_THROWS_WITH(view::make_page({golden_take("cmu_131_01.bvh")}, {}),
                      Catch::Contains("run scripts/dev/setup.sh"));
    return;
  }
  const std::vector<render::Take> takes = {golden_take("dataset-2_walk_elderly_001.bvh"),
                                           golden_take("cmu_131_01.bvh")};
  view::ViewOptions options;
  options.profiles_dir = kProfiles;
  const std::string page = view::make_page(takes, options);
  CHECK(page.find("<!--STRIDER_") == std::string::npos);
  CHECK(page.find("/*STRIDER_") == std::string::npos);
  CHECK(page.find("dataset-2_walk_elderly_001.bvh, cmu_131_01.bvh - motion-view") !=
        std::string::npos);
  // three.js and its addon inflate to the files of libview/web-deps/node_modules, byte for byte.
  const auto sources = script_json(page, "strider-sources");
  const std::string three =
      std::string(STRIDER_SOURCE_DIR) + "/libview/web-deps/node_modules/three/";
  CHECK(gunzip(unbase64(sources["core"])) == read_text_file(three + "build/three.core.js"));
  CHECK(gunzip(unbase64(sources["module"])) == read_text_file(three + "build/three.module.js"));
  CHECK(gunzip(unbase64(sources["orbit"])) ==
        read_text_file(three + "examples/jsm/controls/OrbitControls.js"));
  const auto data = script_json(page, "strider-data");
  CHECK(data["three"] == view::three_version());
  REQUIRE(data["takes"].size() == 2);
  CHECK(data["takes"][1]["label"] == "cmu_131_01.bvh");
  CHECK(data["takes"][1]["color"] == "#fad440");
  // Only the page's own scripts close: none inside the embedded text; no address to fetch.
  std::size_t closes = 0;
  for (std::size_t at = 0; (at = page.find("</script", at)) != std::string::npos; ++at) ++closes;
  CHECK(closes == 4);
  CHECK(page.find("https://cdn") == std::string::npos);
  CHECK(page.find("unpkg.com") == std::string::npos);

  const auto dir = fs::temp_directory_path() / "strider-view-test";
  fs::create_directories(dir);
  CHECK_THROWS_AS(view::write_view(takes, options, (dir / "view.png").string()), view::OptionError);
  CHECK_FALSE(fs::exists(dir / "view.png"));
  const auto warnings = view::write_view(takes, options, (dir / "view.html").string());
  CHECK(warnings.empty());
  CHECK(read_text_file((dir / "view.html").string()) == page);
  // Any humanoid gets its feet from its mapping, with or without profiles; a skeleton that is
  // not a humanoid gets a warning and no feet.
  view::ViewOptions no_profiles;
  no_profiles.profiles_dir = dir.string();
  CHECK(view::write_view({takes[1]}, no_profiles, (dir / "one.html").string()).empty());
  const render::Take stick{
      "stick.bvh",
      motion::parse_bvh("HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition "
                        "Zposition\n End Site\n {\n  OFFSET 0 100 0\n }\n}\nMOTION\nFrames: "
                        "2\nFrame Time: 0.5\n0 0 0\n1 0 0\n",
                        "stick.bvh")};
  const auto stick_warnings = view::write_view({stick}, options, (dir / "two.html").string());
  REQUIRE(stick_warnings.size() == 1);
  CHECK_THAT(stick_warnings[0], Catch::Contains("stick.bvh: not a humanoid"));
  CHECK_THROWS_AS(view::make_page({}, options), std::invalid_argument);
}
