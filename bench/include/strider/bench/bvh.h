#pragma once
// Throughput benchmarks of the BVH layer, for motion-bench. Single-threaded by design: the
// goals are stated per core.
#include <string>

#include <nlohmann/json.hpp>

namespace strider::bench {

struct BvhBenchOptions {
  std::string data_dir;  // holds bandai-locomotion/ and golden/cmu_131_01.bvh
  int repeats = 5;       // each figure is the median over this many runs
};

// Measures, over all of data_dir/bandai-locomotion and over golden/cmu_131_01.bvh: parse
// throughput into the validated document model (MB/s), a baseline that only converts the same
// bytes with std::from_chars (MB/s), their ratio, and forward-kinematics throughput
// (joint-frames per second, End Sites not counted), and the humanoid mapping (detect_humanoid)
// per file in microseconds next to parsing the same file, and their ratio. Throws
// std::runtime_error if data is missing.
nlohmann::ordered_json bench_bvh(const BvhBenchOptions& options);

}  // namespace strider::bench
