#include "strider/synth/synth_command.h"

#include <spdlog/spdlog.h>

#include "strider/common/fileio.h"

namespace strider::synth {

namespace {

void check_request(const SynthRequest& r) {
  const SynthFiles& files = r.files;
  if (files.content.empty() == files.style.empty() || files.path.empty() || files.output.empty())
    throw UsageError("give --content or --style, --path and --output (see motion-synth --help)");
  if (!files.content_kind.empty() && files.style.empty())
    throw UsageError("a content kind goes with a named style (--style), not --content");
  if (files.output == "-" && r.report == "-")
    throw UsageError("--output and --report cannot both be stdout");
  const std::vector<std::string> inputs = {r.model, files.content, files.path, files.skeleton,
                                           r.config_path};
  check_output_path(files.output, inputs, FileKind::bvh, r.force);
  check_report_path(r.report, inputs, {files.output}, r.force);
}

void log_summary(const SynthReport& r) {
  const auto& sc = r.scores;
  const std::string verdict = sc.wanted_style_probability
                                  ? fmt::format("; reads as {} (p({}) {:.2f})", sc.classified_style,
                                                sc.wanted_style, *sc.wanted_style_probability)
                                  : "";
  spdlog::info(
      "{} frames ({} method{}): path error {:.3f} m mean, {:.3f} m max (written take against "
      "the path); style distance {:.3f}{}; {:.0f} ms",
      r.frames, to_string(r.method),
      r.style.empty() ? "" : ", style " + r.style + " " + r.content_kind, sc.written_path_error_m,
      sc.written_path_error_max_m, sc.style_distance, verdict, r.ms.total());
}

}  // namespace

std::string style_list(const std::string& model_path, const std::string& profiles_dir) {
  const auto model = load_model(model_path, profiles_dir);
  std::string out;
  for (const auto& [name, gram] : model->styles) out += style_line(*model, name) + "\n";
  return out;
}

nlohmann::ordered_json synth_command(const SynthRequest& r) {
  nn::set_threads(r.threads);
  const auto model = load_model(r.model, r.profiles_dir);
  check_request(r);
  Workspace ws(*model);
  const auto result = synthesize_files(ws, r.files, r.options, r.profiles_dir);
  log_summary(result.report);
  return to_json(result.report);
}

}  // namespace strider::synth
