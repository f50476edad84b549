#include "strider/synth/prep_command.h"

#include <unistd.h>

#include <cstdio>
#include <functional>
#include <optional>

#include <spdlog/spdlog.h>

#include "strider/common/fileio.h"
#include "strider/common/parallel.h"
#include "strider/motion/dataset.h"

namespace strider::synth {

namespace {

void merge(const PrepRequest& r) {
  check_output_path(r.output, r.inputs, FileKind::clip_set, r.force);
  std::vector<motion::ClipSet> shards;
  for (const auto& in : r.inputs) shards.push_back(motion::load_clips(in));
  const auto clips = motion::merge_shards(std::move(shards), r.inputs);
  motion::save_clips(clips, r.output);
  spdlog::info("merged {} shards: {} windows to {}", r.inputs.size(), clips.windows.size(),
               r.output);
}

// Each rank prepares its shard; rank 0 merges them all. Empty on the other ranks.
std::optional<motion::ClipSet> prepare_on_ranks(const std::vector<std::string>& files,
                                                const motion::SkeletonChoice& profile,
                                                const motion::PrepConfig& config,
                                                const std::function<void(int, int)>& progress) {
  const int rank = parallel::rank(), ranks = parallel::size();
  const auto mine = motion::prepare_shard(files, profile, config, {rank, ranks}, progress);
  const auto all = parallel::gather(motion::serialize_clips(mine));
  if (rank > 0) return std::nullopt;
  std::vector<motion::ClipSet> shards;
  std::vector<std::string> names;
  for (std::size_t k = 0; k < all.size(); ++k) {
    names.push_back("the shard of rank " + std::to_string(k));
    shards.push_back(motion::parse_clips(all[k], names.back()));
  }
  return motion::merge_shards(std::move(shards), names);
}

std::string summary(const PrepRequest& r, const motion::ClipSet& clips, std::size_t takes) {
  std::string out;
  if (r.stats) out += motion::clip_statistics(clips);
  if (r.json) {
    const nlohmann::ordered_json j = {{"output", r.output},
                                      {"takes", takes},
                                      {"windows", clips.windows.size()},
                                      {"padding_share", motion::padding_share(clips)},
                                      {"profile", clips.profile},
                                      {"fps", clips.fps},
                                      {"window", clips.window},
                                      {"channels", clips.channels}};
    out += json_text(j, 2) + "\n";
  }
  return out;
}

}  // namespace

std::string prep_command(const PrepRequest& r) {
  if (r.inputs.empty() || r.output.empty())
    throw UsageError("INPUT and --output are required (see motion-prep --help)");
  const int ranks = parallel::size();
  if (ranks > 1 && (r.merge || !r.shard.empty()))
    throw UsageError(
        "--merge and --shard run in one process: under mpirun each rank prepares its own shard "
        "(see motion-prep --help)");
  if (r.merge) {
    merge(r);
    return "";
  }
  const auto files = motion::collect_bvh_files(r.inputs);
  if (files.empty()) throw std::runtime_error("no .bvh files in the inputs");
  auto read = files;
  read.push_back(r.config_path);
  check_output_path(r.output, read, FileKind::clip_set, r.force);
  if (r.export_bvh) check_output_directory(r.export_dir);
  const motion::SkeletonChoice profile{r.skeleton, r.profiles_dir};
  spdlog::info("{} takes{}", files.size(),
               ranks > 1 ? ", on " + std::to_string(ranks) + " ranks" : "");
  const bool bar = isatty(STDERR_FILENO) && spdlog::get_level() <= spdlog::level::info;
  const auto progress = [&](int done, int total) {
    if (bar) std::fprintf(stderr, "\rmotion-prep: %d/%d takes", done, total);
  };
  motion::ClipSet clips;
  if (!r.shard.empty()) {
    clips = motion::prepare_shard(files, profile, r.config, motion::parse_shard(r.shard), progress);
  } else if (ranks > 1) {
    auto merged = prepare_on_ranks(files, profile, r.config, progress);
    if (!merged) return "";
    clips = std::move(*merged);
  } else {
    clips = motion::prepare_clips(files, profile, r.config, progress);
  }
  if (bar) std::fputc('\n', stderr);
  motion::save_clips(clips, r.output);
  spdlog::info("wrote {} windows to {}", clips.windows.size(), r.output);
  if (r.export_bvh)
    spdlog::info("wrote {} BVH files to {}", motion::export_window_bvh(clips, r.export_dir),
                 r.export_dir);
  return summary(r, clips, files.size());
}

}  // namespace strider::synth
