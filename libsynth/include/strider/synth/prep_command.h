#pragma once
// What motion-prep does once its command line is parsed: one process over all takes, one shard
// of them (--shard K/N), the merge of shards (--merge), or under mpirun a shard per rank gathered
// and merged on rank 0. It sits in strider_synth's offline part, not in libmotion beside
// prepare_clips, because the ranks' gather needs strider_parallel, which strider_synth links for
// training and libmotion does not; preparing clips is the first step of training. It logs
// through spdlog's default logger, which the tools set up (apps/cli/cli.h).
#include <string>
#include <vector>

#include "strider/motion/prep.h"

namespace strider::synth {

// motion-prep's command line after parsing.
struct PrepRequest {
  motion::PrepConfig config;
  std::string config_path;          // --config, "" for the built-in defaults
  std::vector<std::string> inputs;  // BVH files or directories; with merge, the shards
  std::string output;               // the clip set to write
  std::string skeleton;             // --skeleton for every take, "" to detect each take's own
  std::string profiles_dir;         // configs/skeletons
  std::string export_dir;           // --export-bvh: also every window as a BVH here
  bool export_bvh = false;          // --export-bvh was given
  std::string shard;                // --shard "K/N", "" for all takes
  bool merge = false;               // the inputs are shards to merge
  bool stats = false;               // print per-channel statistics and contact shares
  bool json = false;                // print a JSON summary
  bool force = false;               // write over an existing file of another kind
};

// Prepares (or merges) the clip set `request` asks for and writes it atomically, after checking
// the output against the inputs (check_output_path) and the export directory. Under mpirun each
// rank prepares its shard and rank 0 merges them and writes the files. Returns what goes to
// stdout: the statistics (--stats) and the JSON summary (--json: output, takes, windows,
// padding_share, profile, fps, window, channels), "" on the other ranks. Throws
// strider::UsageError for missing inputs or output and for --merge or --shard under mpirun;
// std::runtime_error for inputs without .bvh files and for bad data, naming the file.
std::string prep_command(const PrepRequest& request);

}  // namespace strider::synth
