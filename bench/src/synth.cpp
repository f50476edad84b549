#include "strider/bench/synth.h"

#include "strider/common/timing.h"
#include "strider/motion/metrics.h"
#include "strider/synth/synth.h"
#include "text.h"

namespace strider::bench {

using namespace strider::synth;

SynthBench bench_synth(const SynthBenchOptions& o) {
  if (o.repeats < 1) throw std::invalid_argument("repeats must be positive");
  nn::set_threads(o.threads);
  const auto model = load_model(o.model, o.profiles_dir);
  Workspace ws(*model);
  const auto content = motion::read_bvh_file(o.content);
  const auto path_clip = motion::read_bvh_file(o.path);
  const auto content_profile = profile_for_take(*model, content, o.content, "", o.profiles_dir);
  const auto path_profile = profile_for_take(*model, path_clip, o.path, "", o.profiles_dir);
  const PathInput path = path_from_clip(*model, path_clip, path_profile, o.path);
  const auto style = style_of_clip(ws, content, content_profile);

  SynthBench r;
  r.content = o.content;
  r.path = o.path;
  r.threads = o.threads;
  r.repeats = o.repeats;
  for (const SynthMethod method : {SynthMethod::holden, SynthMethod::seed}) {
    SynthOptions options;
    options.method = method;
    std::vector<double> style_ms, content_ms, constraints_ms, total_ms;
    SynthResult last;
    for (int i = 0; i < o.repeats; ++i) {
      last = synthesize(ws, path, style, content, content_profile, options);
      const StageTimes& ms = last.report.ms;
      style_ms.push_back(ms.of("style"));
      content_ms.push_back(ms.of("content"));
      constraints_ms.push_back(ms.of("constraints"));
      total_ms.push_back(ms.total());
    }
    const auto m = compare_motion(last.motion, content_profile, path_clip, path_profile);
    MethodBench& b = method == SynthMethod::holden ? r.holden : r.seed;
    b.style_ms = median(style_ms);
    b.content_ms = median(content_ms);
    b.constraints_ms = median(constraints_ms);
    b.total_ms = median(total_ms);
    b.style_iterations = last.report.style_iterations;
    b.constraint_iterations = last.report.constraint_iterations;
    b.style_distance = last.report.scores.style_distance;
    b.path_clip_style_distance = last.report.scores.path_clip_style_distance.value_or(0);
    b.root_path_error_m = m.root_path_error_m;
    b.heading_error_median_deg = m.heading_error_median_deg;
    b.foot_skate_cm_s = m.take.foot_skate_cm_s;
    b.path_clip_foot_skate_cm_s = m.reference.foot_skate_cm_s;
  }
  r.seed_to_holden_total = r.seed.total_ms / r.holden.total_ms;
  return r;
}

namespace {

nlohmann::ordered_json to_json(const MethodBench& m) {
  return {{"style_ms", m.style_ms},
          {"content_ms", m.content_ms},
          {"constraints_ms", m.constraints_ms},
          {"total_ms", m.total_ms},
          {"style_iterations", m.style_iterations},
          {"constraint_iterations", m.constraint_iterations},
          {"style_distance", m.style_distance},
          {"path_clip_style_distance", m.path_clip_style_distance},
          {"root_path_error_m", m.root_path_error_m},
          {"heading_error_median_deg", m.heading_error_median_deg},
          {"foot_skate_cm_s", m.foot_skate_cm_s},
          {"path_clip_foot_skate_cm_s", m.path_clip_foot_skate_cm_s}};
}

std::string to_text(const char* name, const MethodBench& x) {
  return printf_text("%-7s %9.1f %11.1f %15.1f %9.1f %11d %10.3f %14.3f %13.3f %10.2f\n", name,
                     x.style_ms, x.content_ms, x.constraints_ms, x.total_ms, x.style_iterations,
                     x.style_distance, x.path_clip_style_distance, x.root_path_error_m,
                     x.heading_error_median_deg);
}

}  // namespace

nlohmann::ordered_json to_json(const SynthBench& b) {
  return {{"content", b.content},
          {"path", b.path},
          {"threads", b.threads},
          {"repeats", b.repeats},
          {"methods", {{"holden", to_json(b.holden)}, {"seed", to_json(b.seed)}}},
          {"seed_to_holden_total", b.seed_to_holden_total}};
}

std::string to_text(const SynthBench& b) {
  return printf_text("%-7s %9s %11s %15s %9s %11s %10s %14s %13s %10s\n", "method", "style ms",
                     "content ms", "constraints ms", "total ms", "style iter", "style dist",
                     "(path clip's)", "root path m", "heading °") +
         to_text("holden", b.holden) + to_text("seed", b.seed) +
         printf_text("seed total / holden total = %.3f (the paper: 16.7 / 29.2 ms = 0.572)\n",
                     b.seed_to_holden_total);
}

}  // namespace strider::bench
