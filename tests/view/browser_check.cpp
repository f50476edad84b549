// The motion-view page in a real browser: writes a page with motion-view, opens it in headless
// Chromium (software WebGL) through the page's test hook, and checks what the page shows
// against our forward kinematics, computed here independently of the page's generator:
// - the page loads with no error (the page's own record of errors and uncaught exceptions);
// - per take the frame count, frame time, joint and node counts;
// - scrubbing the slider to frame k of take 0 shows frame k (and the matching frame of the
//   other takes), with every joint and End Site mesh where forward kinematics puts it, within
//   1 mm; the arrow keys step one frame;
// - hovering a joint shows its name, world position and the file's channels;
// - a screenshot shows each take's figure in its colour, and hiding a take removes its colour.
//
// Usage: view_browser_check CHROMIUM MOTION_VIEW WORK_DIR A.bvh B.bvh ...
// Prints one line per check; exit code 0 when all pass, 1 otherwise.
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "strider/common/fileio.h"
#include "strider/motion/bvh.h"
#include "strider/motion/edit.h"
#include "strider/motion/info.h"
#include "strider/motion/kinematics.h"
#include "strider/render/render.h"
#include "strider/view/view.h"

namespace {

namespace motion = strider::motion;

int failures = 0;

void check(bool ok, const std::string& what) {
  std::cout << (ok ? "ok   " : "FAIL ") << what << "\n";
  if (!ok) ++failures;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// Runs Chromium headless on `url` with the flags that draw WebGL in software here; `mode` is
// "--dump-dom" (stdout to `out`) or "--screenshot=PATH".
int chromium(const std::string& browser, const std::string& work, const std::string& url,
             const std::string& mode, const std::string& out, const std::string& err) {
  static int run = 0;
  const std::string profile = work + "/chromium-profile-" + std::to_string(run++);
  const std::string command =
      "timeout 120 " + quoted(browser) +
      " --headless --no-sandbox --use-gl=angle --use-angle=swiftshader "
      "--enable-unsafe-swiftshader --window-size=900,600 --virtual-time-budget=5000 "
      "--enable-logging=stderr --v=0 --user-data-dir=" +
      quoted(profile) + " " + mode + " " + quoted(url) + " >" + quoted(out) + " 2>" + quoted(err);
  const int status = std::system(command.c_str());
  std::filesystem::remove_all(profile);
  return status;
}

// The hook's JSON from the dumped DOM: the text of <pre id="strider-test" hidden="">.
nlohmann::json hook_result(const std::string& dom) {
  const std::string open = "<pre id=\"strider-test\" hidden=\"\">";
  const std::size_t a = dom.find(open);
  if (a == std::string::npos) return nullptr;
  const std::size_t b = dom.find("</pre>", a);
  std::string text = dom.substr(a + open.size(), b - a - open.size());
  for (auto [from, to] : {std::pair{"&lt;", "<"}, {"&gt;", ">"}, {"&amp;", "&"}}) {
    for (std::size_t at; (at = text.find(from)) != std::string::npos;)
      text.replace(at, std::string(from).size(), to);
  }
  if (text.empty()) return nullptr;
  return nlohmann::json::parse(text, nullptr, false);
}

struct Expected {
  std::string label;
  motion::BvhDocument doc;
  motion::WorldMotion world;
  double metres = 1;  // metres per file unit
  strider::render::Rgb color;
};

// Pixels of the picture within 40 (of 255, per component, summed) of the colour.
long count_colour(cairo_surface_t* image, const strider::render::Rgb& c) {
  const int w = cairo_image_surface_get_width(image), h = cairo_image_surface_get_height(image);
  const int stride = cairo_image_surface_get_stride(image);
  const unsigned char* data = cairo_image_surface_get_data(image);
  long count = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint32_t px;
      std::copy_n(data + y * stride + 4 * x, 4, reinterpret_cast<unsigned char*>(&px));
      const int r = int(px >> 16 & 255), g = int(px >> 8 & 255), b = int(px & 255);
      const int d = std::abs(r - int(std::lround(c.r * 255))) +
                    std::abs(g - int(std::lround(c.g * 255))) +
                    std::abs(b - int(std::lround(c.b * 255)));
      if (d <= 40) ++count;
    }
  return count;
}

// Worst distance (m) between the page's node positions and forward kinematics at `frame`.
double worst_error(const nlohmann::json& nodes, const Expected& e, int frame) {
  double worst = 0;
  if (!nodes.is_array() || int(nodes.size()) != e.world.nodes) return INFINITY;
  for (int n = 0; n < e.world.nodes; ++n) {
    const motion::vec3 p = e.world.positions_at(frame)[n] * e.metres;
    const auto& q = nodes[std::size_t(n)];
    worst = std::max(worst, std::hypot(q[0].get<double>() - p.x, q[1].get<double>() - p.y,
                                       q[2].get<double>() - p.z));
  }
  return worst;
}

}  // namespace

int run(int argc, char** argv);

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cout << "FAIL " << e.what() << "\n";
    return 1;
  }
}

int run(int argc, char** argv) {
  if (argc < 5) {
    std::cerr << "usage: view_browser_check CHROMIUM MOTION_VIEW WORK_DIR A.bvh [B.bvh ...]\n";
    return 2;
  }
  const std::string browser = argv[1], tool = argv[2], work = argv[3];
  std::filesystem::create_directories(work);
  std::vector<std::string> files(argv + 4, argv + argc);
  const std::string page = work + "/view.html";

  // Our own forward kinematics, in metres by the unit guessed from the standing height.
  std::vector<Expected> expected;
  for (std::size_t k = 0; k < files.size(); ++k) {
    Expected e;
    e.label = files[k].substr(files[k].find_last_of('/') + 1);
    e.doc = motion::read_bvh_file(files[k]);
    e.world = motion::forward_kinematics(e.doc);
    e.metres = motion::summarize(e.doc, files[k]).metres_per_unit;
    e.color = strider::render::default_color(k);
    expected.push_back(std::move(e));
  }

  std::string command = quoted(tool);
  for (const auto& f : files) command += " " + quoted(f);
  command += " -o " + quoted(page);
  check(std::system(command.c_str()) == 0, "motion-view writes " + page);

  // The hook: scrub to frames 0, 37 and the last of take 0, step with the arrow keys, hover
  // the head (or the first joint) of take 0.
  const int last = expected[0].doc.frame_count - 1;
  const int head = std::max(0, expected[0].doc.find_joint("Head"));
  const std::string url =
      "file://" + std::filesystem::absolute(page).string() + "#test&frames=0,37," +
      std::to_string(last) +
      ",20&keys=ArrowRight,ArrowRight,ArrowLeft&pick=0:" + std::to_string(head) +
      "&play=500&speed=2";
  const std::string dom = work + "/dom.html", log = work + "/chromium.log";
  check(chromium(browser, work, url, "--dump-dom", dom, log) == 0, "chromium --dump-dom runs");
  const nlohmann::json r = hook_result(strider::read_text_file(dom));
  check(r.is_object(), "the page's test hook reports (element #strider-test)");
  if (!r.is_object()) {
    std::cout << "chromium's log: " << log << "\n";
    return 1;
  }
  check(r.contains("errors") && r["errors"].empty(),
        "no errors in the page: " + (r.contains("errors") ? r["errors"].dump() : "none reported"));
  const std::string console = strider::read_text_file(log);
  check(console.find("Uncaught") == std::string::npos, "no uncaught exception in the console");
  check(r["takes"].size() == expected.size(), "one take per file");

  for (std::size_t k = 0; k < expected.size() && k < r["takes"].size(); ++k) {
    const auto& t = r["takes"][k];
    const Expected& e = expected[k];
    check(t["frames"] == e.doc.frame_count && t["joints"] == e.doc.joint_count() &&
              t["nodes"] == int(e.doc.joints.size()) &&
              std::abs(t["frame_time"].get<double>() - e.doc.frame_time) < 1e-12,
          e.label + ": " + std::to_string(e.doc.frame_count) + " frames, frame time " +
              std::to_string(e.doc.frame_time) + " s, " + std::to_string(e.doc.joint_count()) +
              " joints, " + std::to_string(e.doc.joints.size()) + " nodes (page: " + t.dump() +
              ")");
  }

  // Scrubbing: take 0 shows the frame asked for; every take matches forward kinematics.
  const std::vector<int> asked = {0, 37, last, 20};
  const auto& states = r["states"];
  check(states.size() == asked.size() + 2,
        "one state per scrub, one after the keys, one after playing");
  auto frame_at = [&](const Expected& e, double time) {
    return std::min(e.doc.frame_count - 1,
                    int(std::floor(time / motion::source_frame_time(e.doc) + 1e-6)));
  };
  for (std::size_t s = 0; s < states.size(); ++s) {
    const auto& st = states[s];
    const double time = s < asked.size() ? asked[s] * motion::source_frame_time(expected[0].doc)
                                         : st["time"].get<double>();
    if (s < asked.size())
      check(st["shown"][0] == asked[s], "scrub to frame " + std::to_string(asked[s]) +
                                            " of take 0 shows frame " + st["shown"][0].dump());
    for (std::size_t k = 0; k < expected.size(); ++k) {
      const int frame = st["shown"][k].get<int>();
      check(frame == frame_at(expected[k], time),
            expected[k].label + " shows frame " + std::to_string(frame_at(expected[k], time)) +
                " at " + std::to_string(time) + " s (page: " + std::to_string(frame) + ")");
      const double err = worst_error(st["takes"][k]["nodes"], expected[k], frame);
      check(err <= 1e-3, expected[k].label + " frame " + std::to_string(frame) +
                             ": every node within 1 mm of forward kinematics (worst " +
                             std::to_string(err * 1000) + " mm)");
    }
  }
  if (states.size() == asked.size() + 2) {
    // Playing 500 ms at speed 2 moves the clock by 1 s (a frame of the display either way).
    const double from = r["played"]["from"].get<double>(), to = states.back()["time"].get<double>();
    check(r["played"]["speed"] == 2 && std::abs(to - from - 1.0) < 0.1,
          "playing 500 ms at speed 2 moves from " + std::to_string(from) + " s to " +
              std::to_string(to) + " s");
    // From frame 20 of take 0: right, right, left = one step of the finest clock.
    const int before = states[asked.size() - 1]["shown"][expected.size() - 1].get<int>();
    const int after = states[asked.size()]["shown"][expected.size() - 1].get<int>();
    const double step = std::min(motion::source_frame_time(expected.back().doc),
                                 motion::source_frame_time(expected[0].doc));
    const int want =
        frame_at(expected.back(),
                 (std::round(20 * motion::source_frame_time(expected[0].doc) / step) + 1) * step);
    check((after == want && after != before) || expected.back().doc.frame_count == 1,
          "arrow keys step the last take from frame " + std::to_string(before) + " to " +
              std::to_string(want) + " (page: " + std::to_string(after) + ")");
  }

  // Hover picking: the tooltip names the joint and gives its channels and position.
  const auto& pick = r["pick"];
  const motion::BvhJoint& joint = expected[0].doc.joints[std::size_t(head)];
  std::string channels;
  for (auto c : joint.channels) {
    if (!channels.empty()) channels += ' ';
    channels += to_string(c);
  }
  const std::string tooltip = pick.is_object() && pick["tooltip"].is_string()
                                  ? pick["tooltip"].get<std::string>()
                                  : std::string();
  check(tooltip.rfind(joint.name + "\n", 0) == 0 &&
            tooltip.find("channels: " + channels) != std::string::npos &&
            tooltip.find(" m\n") != std::string::npos,
        "hovering " + joint.name + " shows its name, position and channels (page: " +
            nlohmann::json(tooltip).dump() + ")");

  // The loop toggle: playing 1 s of the clock from 3 frames before the end of take 0 wraps
  // round with loop on, and stops on the last frames with loop off.
  for (const int loop : {1, 0}) {
    const std::string loop_url = "file://" + std::filesystem::absolute(page).string() +
                                 "#test&frames=" + std::to_string(last - 3) +
                                 "&play=500&speed=2&loop=" + std::to_string(loop);
    const std::string loop_dom = work + "/loop.html";
    chromium(browser, work, loop_url, "--dump-dom", loop_dom, work + "/loop.log");
    const nlohmann::json l = hook_result(strider::read_text_file(loop_dom));
    if (!l.is_object() || !l.contains("played") || l["states"].size() != 2) {
      check(false, "the test hook reports a play with loop=" + std::to_string(loop));
      continue;
    }
    const double from = l["played"]["from"], duration = l["played"]["duration"];
    const double to = l["states"][1]["time"];
    if (loop)
      check(l["played"]["playing"] == true && std::abs(to - (from + 1.0 - duration)) < 0.1,
            "loop on: from " + std::to_string(from) + " s, 1 s of play wraps to " +
                std::to_string(to) + " s of " + std::to_string(duration) + " s");
    else {
      bool at_end = l["played"]["playing"] == false && to == duration;
      for (std::size_t k = 0; k < expected.size(); ++k)
        at_end = at_end && l["states"][1]["shown"][k] == expected[k].doc.frame_count - 1;
      check(at_end, "loop off: playing stops at the end (" + std::to_string(to) + " s, frames " +
                        l["states"][1]["shown"].dump() + ")");
    }
  }

  // Screenshots: every take's colour at frame 37; hiding the second take removes its colour.
  const std::string base = "file://" + std::filesystem::absolute(page).string() + "#test&frames=37";
  for (int hide = -1; hide < int(std::min<std::size_t>(expected.size(), 2)); hide += 2) {
    const std::string shot = work + (hide < 0 ? "/shot.png" : "/shot-hidden.png");
    std::filesystem::remove(shot);
    const std::string hash = hide < 0 ? "" : "&hide=" + std::to_string(hide);
    chromium(browser, work, base + hash, "--screenshot=" + shot, work + "/shot.out",
             work + "/shot.log");
    cairo_surface_t* image = cairo_image_surface_create_from_png(shot.c_str());
    const bool read = cairo_surface_status(image) == CAIRO_STATUS_SUCCESS;
    check(read, "chromium writes the screenshot " + shot);
    if (read) {
      for (std::size_t k = 0; k < expected.size(); ++k) {
        const long n = count_colour(image, expected[k].color);
        const bool hidden = int(k) == hide;
        // A figure covers thousands of pixels; the legend's swatch 100 (dimmed when hidden).
        check(hidden ? n < 150 : n > 1000,
              expected[k].label + (hidden ? " hidden: " : ": ") + std::to_string(n) +
                  " pixels of " + strider::view::hex_color(expected[k].color) + " in " + shot);
      }
    }
    cairo_surface_destroy(image);
  }

  std::cout << (failures == 0 ? "all checks pass" : std::to_string(failures) + " checks fail")
            << "\n";
  return failures == 0 ? 0 : 1;
}
