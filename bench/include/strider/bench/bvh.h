#pragma once
// Throughput benchmarks of the BVH layer, for motion-bench. Single-threaded by design: the
// goals are stated per core.
#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

namespace strider::bench {

struct BvhBenchOptions {
  std::string data_dir;  // holds bandai-locomotion/ and golden/cmu_131_01.bvh
  int repeats = 5;       // each figure is the median over this many runs
};

// One corpus's figures (medians over the repeats).
struct CorpusBench {
  std::size_t files = 0;
  double megabytes = 0;                   // 1e6 bytes of BVH text
  double parse_mb_s = 0;                  // parse into the validated document model
  double from_chars_baseline_mb_s = 0;    // only std::from_chars over the same bytes
  double parse_to_baseline = 0;           // baseline time over parse time
  long long fk_joint_frames = 0;          // joints (End Sites not counted) times frames
  double fk_joint_frames_per_s = 0;       // forward kinematics
  std::size_t humanoid_mapped_files = 0;  // files detect_humanoid maps
  double humanoid_us_per_file = 0;        // detect_humanoid, microseconds
  double parse_us_per_file = 0;           // parsing the same file, microseconds
  double humanoid_to_parse = 0;           // the two times' ratio
};

struct BvhBench {
  int repeats = 0;
  CorpusBench bandai_locomotion;  // every file of data_dir/bandai-locomotion
  CorpusBench cmu_131_01;         // golden/cmu_131_01.bvh, at least 20 repeats
};

// {"benchmark": "bvh", "threads": 1, "repeats", "bandai_locomotion", "cmu_131_01"}, each corpus
// with its fields in declaration order.
nlohmann::ordered_json to_json(const BvhBench& b);
// One line per corpus: files, MB, parse and baseline MB/s, their ratio, FK in M joint-frames/s
// and the humanoid mapping beside parsing in us/file (motion-bench bvh).
std::string to_text(const BvhBench& b);

// Measures, over all of data_dir/bandai-locomotion and over golden/cmu_131_01.bvh: parse
// throughput into the validated document model (MB/s), a baseline that only converts the same
// bytes with std::from_chars (MB/s), their ratio, and forward-kinematics throughput
// (joint-frames per second, End Sites not counted), and the humanoid mapping (detect_humanoid)
// per file in microseconds next to parsing the same file, and their ratio. Throws
// std::runtime_error if data is missing.
BvhBench bench_bvh(const BvhBenchOptions& options);

}  // namespace strider::bench
