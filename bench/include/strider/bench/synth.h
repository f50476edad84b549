#pragma once
// motion-bench synth: the seed's Table 2 on this machine. Both methods synthesise the same
// content clip along the same path clip; per method the median over `repeats` runs of the
// style, content and constraint times and the total, with the style and path scores of the
// result beside them.
#include <string>

#include <nlohmann/json.hpp>

namespace strider::bench {

struct SynthBenchOptions {
  std::string model;         // model file
  std::string profiles_dir;  // configs/skeletons
  std::string content;       // BVH clip whose style to keep
  std::string path;          // BVH clip whose path to follow
  int repeats = 3;
  int threads = 2;
};

// {"content", "path", "threads", "repeats", "methods": {"holden": {...}, "seed": {...}},
//  "seed_to_holden_total"}; per method: style_ms, content_ms, constraints_ms, total_ms (medians),
// style_iterations, constraint_iterations, style_distance, path_clip_style_distance,
// root_path_error_m and heading_error_median_deg (of the written take against the path clip).
nlohmann::ordered_json bench_synth(const SynthBenchOptions& options);

}  // namespace strider::bench
