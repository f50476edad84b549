// fk_positions FILE.bvh FRAME...: world positions of every joint (End Sites excluded) at the
// given frames, from strider::forward_kinematics_frame, as JSON on stdout. The reference side of
// the Blender import check (tests/blender/check_import.py). A FRAME is a zero-based index,
// negative from the end (-1 = last), or "middle" (frame_count / 2). Errors: stderr, exit 1.
#include <charconv>
#include <cstdio>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "strider/motion/bvh.h"
#include "strider/motion/kinematics.h"

namespace {

int parse_frame(const std::string& text, int frame_count) {
  int frame = 0;
  if (text == "middle") {
    frame = frame_count / 2;
  } else {
    const char* end = text.data() + text.size();
    auto [ptr, ec] = std::from_chars(text.data(), end, frame);
    if (ec != std::errc() || ptr != end) throw std::invalid_argument("bad FRAME '" + text + "'");
    if (frame < 0) frame += frame_count;
  }
  if (frame < 0 || frame >= frame_count)
    throw std::invalid_argument("FRAME '" + text + "' outside 0.." +
                                std::to_string(frame_count - 1));
  return frame;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: fk_positions FILE.bvh FRAME...  (FRAME: index, -1 = last, or middle)\n");
    return 1;
  }
  try {
    const strider::motion::BvhDocument doc = strider::motion::read_bvh_file(argv[1]);
    nlohmann::json out;
    out["file"] = argv[1];
    out["frame_count"] = doc.frame_count;
    out["frame_time"] = doc.frame_time;
    out["joint_count"] = doc.joint_count();
    nlohmann::json names = nlohmann::json::array();
    for (const auto& j : doc.joints)
      if (!j.end_site) names.push_back(j.name);
    out["joints"] = names;  // file order

    std::vector<strider::motion::quat> rotations(doc.joints.size());
    std::vector<strider::motion::vec3> positions(doc.joints.size());
    nlohmann::json frames = nlohmann::json::array();
    for (int a = 2; a < argc; ++a) {
      const int f = parse_frame(argv[a], doc.frame_count);
      strider::motion::forward_kinematics_frame(doc, f, rotations.data(), positions.data());
      nlohmann::json by_name = nlohmann::json::object();
      for (std::size_t n = 0; n < doc.joints.size(); ++n)
        if (!doc.joints[n].end_site)
          by_name[doc.joints[n].name] = {positions[n].x, positions[n].y, positions[n].z};
      frames.push_back({{"frame", f}, {"positions", by_name}});
    }
    out["frames"] = frames;
    std::cout << out.dump() << '\n';
    return std::cout.good() ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
