#include "strider/bench/synth.h"

#include "strider/common/timing.h"
#include "strider/motion/metrics.h"
#include "strider/synth/synth.h"

namespace strider::bench {

using namespace strider::synth;

nlohmann::ordered_json bench_synth(const SynthBenchOptions& o) {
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

  nlohmann::ordered_json r;
  r["content"] = o.content;
  r["path"] = o.path;
  r["threads"] = o.threads;
  r["repeats"] = o.repeats;
  r["methods"] = nlohmann::ordered_json::object();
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
    r["methods"][to_string(method)] = {
        {"style_ms", median(style_ms)},
        {"content_ms", median(content_ms)},
        {"constraints_ms", median(constraints_ms)},
        {"total_ms", median(total_ms)},
        {"style_iterations", last.report.style_iterations},
        {"constraint_iterations", last.report.constraint_iterations},
        {"style_distance", last.report.scores.style_distance},
        {"path_clip_style_distance", last.report.scores.path_clip_style_distance.value_or(0)},
        {"root_path_error_m", m["root_path_error_m"]},
        {"heading_error_median_deg", m["heading_error_median_deg"]},
        {"foot_skate_cm_s", m["take"]["foot_skate_cm_s"]},
        {"path_clip_foot_skate_cm_s", m["reference"]["foot_skate_cm_s"]}};
  }
  r["seed_to_holden_total"] = r["methods"]["seed"]["total_ms"].get<double>() /
                              r["methods"]["holden"]["total_ms"].get<double>();
  return r;
}

}  // namespace strider::bench
