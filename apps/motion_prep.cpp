// motion-prep: BVH takes -> clips.bin (240-frame windows of features, labels, statistics).
#include <unistd.h>

#include <cstdio>
#include <iostream>

#include <spdlog/spdlog.h>

#include "cli.h"
#include "strider/common/fileio.h"
#include "strider/common/parallel.h"
#include "strider/motion/prep.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Prepare BVH takes for training: resample, features, contacts, windows (and mirrored "
      "windows), labels from file names, normalisation statistics.",
      "motion-prep"};
  const std::string configs = strider::cli::config_dir();
  std::string output, skeleton, export_dir, shard_text;
  std::vector<std::string> inputs;
  bool stats = false, json = false, force = false, merge = false;
  app.add_option("INPUT", inputs,
                 "BVH files or directories (searched recursively); with --merge, the shards");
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
  app.add_option("--shard", shard_text,
                 "Prepare only shard K of N of the takes (in file-name order), for --merge")
      ->type_name("K/N")
      ->check(strider::cli::accepted_by(strider::motion::parse_shard));
  app.add_flag("--merge", merge,
               "Merge the shards given as INPUT into the clip set of all their takes (the same "
               "file as one run over all of them)")
      ->excludes("--shard");
  app.add_flag("--force", force, "Write the output even over an existing file of another kind");
  strider::cli::add_common(app,
                           "motion-prep -o clips.bin ../shared/data/bandai-locomotion --stats  "
                           "(in N processes: mpirun -np N motion-prep ...)");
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
    namespace motion = strider::motion;
    const int rank = strider::parallel::rank(), ranks = strider::parallel::size();
    if (ranks > 1 && (merge || !shard_text.empty())) {
      strider::cli::print_error(
          "--merge and --shard run in one process: under mpirun each rank "
          "prepares its own shard (see motion-prep --help)");
      return strider::cli::kUsage;
    }
    if (merge) {
      strider::check_output_path(output, inputs, strider::FileKind::clip_set, force);
      std::vector<motion::ClipSet> shards;
      for (const auto& in : inputs) shards.push_back(motion::load_clips(in));
      const auto clips = motion::merge_shards(std::move(shards), inputs);
      motion::save_clips(clips, output);
      spdlog::info("merged {} shards: {} windows to {}", inputs.size(), clips.windows.size(),
                   output);
      return strider::cli::kOk;
    }
    const auto files = motion::collect_bvh_files(inputs);
    if (files.empty()) throw std::runtime_error("no .bvh files in the inputs");
    auto read = files;
    read.push_back(settings.config_path());
    strider::check_output_path(output, read, strider::FileKind::clip_set, force);
    if (app.count("--export-bvh")) strider::check_output_directory(export_dir);
    const motion::SkeletonChoice profile{skeleton, configs + "/skeletons"};
    spdlog::info("{} takes{}", files.size(),
                 ranks > 1 ? ", on " + std::to_string(ranks) + " ranks" : "");
    const bool bar = isatty(STDERR_FILENO) && spdlog::get_level() <= spdlog::level::info;
    const auto progress = [&](int done, int total) {
      if (bar) std::fprintf(stderr, "\rmotion-prep: %d/%d takes", done, total);
    };
    motion::ClipSet clips;
    if (!shard_text.empty()) {
      clips =
          motion::prepare_shard(files, profile, config, motion::parse_shard(shard_text), progress);
    } else if (ranks > 1) {
      // Each rank prepares its shard; rank 0 merges them all and writes the clip set.
      const auto mine = motion::prepare_shard(files, profile, config, {rank, ranks}, progress);
      const auto all = strider::parallel::gather(motion::serialize_clips(mine));
      if (rank > 0) return strider::cli::kOk;
      std::vector<motion::ClipSet> shards;
      std::vector<std::string> names;
      for (std::size_t r = 0; r < all.size(); ++r) {
        names.push_back("the shard of rank " + std::to_string(r));
        shards.push_back(motion::parse_clips(all[r], names.back()));
      }
      clips = motion::merge_shards(std::move(shards), names);
    } else {
      clips = motion::prepare_clips(files, profile, config, progress);
    }
    if (bar) std::fputc('\n', stderr);
    motion::save_clips(clips, output);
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
