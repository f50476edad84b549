#include "strider/synth/repair_command.h"

#include <spdlog/spdlog.h>

#include "strider/common/fileio.h"

namespace strider::synth {

nlohmann::ordered_json repair_command(const RepairRequest& r) {
  if (r.input.empty() || r.output.empty())
    throw UsageError("INPUT and --output are required (see motion-repair --help)");
  if (r.output == "-" && r.report == "-")
    throw UsageError("--output and --report cannot both be stdout");
  const std::vector<std::string> inputs = {r.input, r.model, r.config_path, r.skeleton};
  check_output_path(r.output, inputs, FileKind::bvh, r.force);
  check_report_path(r.report, inputs, {r.output}, r.force);
  nn::set_threads(r.threads);
  const auto model = load_model(r.model, r.profiles_dir);
  Workspace ws(*model);
  const RepairReport report =
      repair_file(ws, r.input, r.output, r.options, r.skeleton, r.profiles_dir);
  spdlog::info(
      "{} iterations; costs {:.4g} -> {:.4g}; bone-length error {:.3g} -> {:.3g} cm; {:.0f} ms",
      report.iterations, report.projected.total(), report.repaired.total(),
      report.projected.bone_length_error_cm, report.repaired.bone_length_error_cm,
      report.ms.total());
  return to_json(report);
}

}  // namespace strider::synth
