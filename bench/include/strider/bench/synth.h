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

// One method's figures: stage times are medians over the repeats (ms), the rest of the last run,
// scored against the path clip.
struct MethodBench {
  double style_ms = 0, content_ms = 0, constraints_ms = 0, total_ms = 0;
  int style_iterations = 0, constraint_iterations = 0;
  double style_distance = 0;            // Gram distance of the result to the content's style
  double path_clip_style_distance = 0;  // the path clip's own (the baseline; 0 if none)
  double root_path_error_m = 0;         // the written take against the path clip
  double heading_error_median_deg = 0;
  double foot_skate_cm_s = 0;            // the written take's, on the path clip's contacts
  double path_clip_foot_skate_cm_s = 0;  // the path clip's own
};

struct SynthBench {
  std::string content, path;
  int threads = 0, repeats = 0;
  MethodBench holden, seed;
  double seed_to_holden_total = 0;  // seed.total_ms / holden.total_ms
};

// {"content", "path", "threads", "repeats", "methods": {"holden": {...}, "seed": {...}},
//  "seed_to_holden_total"}, each method with its fields in declaration order.
nlohmann::ordered_json to_json(const SynthBench& b);
// A table of the two methods and the ratio of their totals beside the paper's (motion-bench
// synth).
std::string to_text(const SynthBench& b);

// Both methods on the same content and path clips, `repeats` runs each. Throws
// std::invalid_argument for repeats < 1 and what load_model and synthesize throw.
SynthBench bench_synth(const SynthBenchOptions& options);

}  // namespace strider::bench
