// bvh-info: summarise BVH files (joints, channels, frames, timing, height, bounding box).
#include <cstdio>
#include <iostream>

#include "cli.h"
#include "strider/common/fileio.h"
#include "strider/motion/info.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Summarise BVH files: joints, end sites, channels, frames, frame rate, duration, "
      "standing height in metres and bounding box.",
      "bvh-info"};
  std::vector<std::string> files;
  bool json = false;
  double scale = 0;
  app.add_option("FILE", files, "BVH files ('-' reads stdin)")->required();
  app.add_flag("--json", json, "JSON output: one object for one file, an array for several");
  app.add_option("--scale", scale, "Metres per file unit (default: guessed from the height)")
      ->check(strider::cli::number_in(1e-9, 1e9));
  strider::cli::add_common(app, "bvh-info --json take.bvh | jq .height_m");
  return strider::cli::run(app, argc, argv, [&] {
    int status = strider::cli::kOk;
    nlohmann::ordered_json all = nlohmann::ordered_json::array();
    for (const auto& r : strider::motion::summarize_files(
             files, scale > 0 ? std::optional<double>(scale) : std::nullopt)) {
      if (!r.summary) {
        strider::cli::print_error(r.error);
        status = strider::cli::kFailed;
      } else if (json) {
        all.push_back(strider::motion::to_json(*r.summary));
      } else {
        std::fputs(strider::motion::to_text(*r.summary).c_str(), stdout);
      }
    }
    if (json)
      std::cout << strider::json_text(files.size() == 1 && all.size() == 1 ? all[0] : all, 2)
                << '\n';
    return status;
  });
}
