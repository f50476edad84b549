// motion-prep: BVH takes -> clips.bin (240-frame windows of features, labels, statistics).
#include <unistd.h>

#include <cstdio>
#include <iostream>

#include <spdlog/spdlog.h>

#include "cli.h"
#include "strider/common/fileio.h"
#include "strider/motion/prep.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Prepare BVH takes for training: resample, features, contacts, windows (and mirrored "
      "windows), labels from file names, normalisation statistics.",
      "motion-prep"};
  const std::string configs = strider::cli::config_dir();
  std::string output, skeleton, export_dir;
  std::vector<std::string> inputs;
  bool stats = false, json = false, force = false;
  app.add_option("INPUT", inputs, "BVH files or directories (searched recursively)");
  app.add_option("-o,--output", output, "Clip set to write (clips.bin)");
  strider::cli::LayeredSettings settings(app, strider::motion::prep_settings(),
                                         "Prep settings (defaults: configs/prep.json)");
  app.add_option("--skeleton", skeleton,
                 "Skeleton profile NAME (configs/skeletons/NAME.json), profile FILE.json, or a "
                 "humanoid mapping FILE.json (bvh-info --json's \"humanoid\") for every take "
                 "(default: each take's own, detected)");
  app.add_option("--export-bvh", export_dir,
                 "Also write every window as a BVH into this directory");
  app.add_flag("--stats", stats, "Print per-channel statistics and contact shares");
  app.add_flag("--json", json,
               "Print a JSON summary (takes, windows, padding share, profile, output) on stdout");
  app.add_flag("--force", force, "Write the output even over an existing file of another kind");
  strider::cli::add_common(app,
                           "motion-prep -o clips.bin ../shared/data/bandai-locomotion --stats");
  return strider::cli::run(app, argc, argv, [&] {
    const auto config = settings.resolve();
    if (settings.print_config()) {
      std::printf("%s\n", settings.to_json(config).dump(2).c_str());
      return strider::cli::kOk;
    }
    if (inputs.empty() || output.empty()) {
      strider::cli::print_error("INPUT and --output are required (see motion-prep --help)");
      return strider::cli::kUsage;
    }
    const auto files = strider::motion::collect_bvh_files(inputs);
    if (files.empty()) throw std::runtime_error("no .bvh files in the inputs");
    auto read = files;
    read.push_back(settings.config_path());
    strider::check_output_path(output, read, strider::FileKind::clip_set, force);
    if (app.count("--export-bvh")) strider::check_output_directory(export_dir);
    spdlog::info("{} takes", files.size());
    const bool bar = isatty(STDERR_FILENO) && spdlog::get_level() <= spdlog::level::info;
    const auto clips = strider::motion::prepare_clips(
        files, {skeleton, configs + "/skeletons"}, config, [&](int done, int total) {
          if (bar) std::fprintf(stderr, "\rmotion-prep: %d/%d takes", done, total);
        });
    if (bar) std::fputc('\n', stderr);
    strider::motion::save_clips(clips, output);
    spdlog::info("wrote {} windows to {}", clips.windows.size(), output);
    if (app.count("--export-bvh"))
      spdlog::info("wrote {} BVH files to {}",
                   strider::motion::export_window_bvh(clips, export_dir), export_dir);
    if (stats) std::fputs(strider::motion::clip_statistics(clips).c_str(), stdout);
    if (json) {
      const nlohmann::ordered_json r = {{"output", output},
                                        {"takes", files.size()},
                                        {"windows", clips.windows.size()},
                                        {"padding_share", strider::motion::padding_share(clips)},
                                        {"profile", clips.profile},
                                        {"fps", clips.fps},
                                        {"window", clips.window},
                                        {"channels", clips.channels}};
      std::cout << r.dump(2) << '\n';
    }
    return strider::cli::kOk;
  });
}
