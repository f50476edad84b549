// motion-repair: a take projected onto the motion manifold and repaired there (foot contacts,
// floor, bone lengths, trajectory), written back onto its own skeleton.
#include <spdlog/spdlog.h>

#include "cli.h"
#include "strider/synth/repair.h"

int main(int argc, char** argv) {
  namespace synth = strider::synth;
  CLI::App app{
      "Repair a BVH take on the learned motion manifold: encode, minimise foot-skate, floor, "
      "bone-length and trajectory costs over the hidden units, decode, keep what is right in "
      "the input (method robust: its difference from the manifold where that is neither a spike "
      "nor noise; method projection: nothing), and fit the take's own skeleton to the result "
      "(IK). Output keeps the input's skeleton, channels and frame rate.",
      "motion-repair"};
  std::string model_path = strider::cli::default_model(), input, output, report, skeleton;
  bool force = false;
  int threads = 2;
  app.add_option("INPUT", input, "BVH take ('-' reads stdin)");
  app.add_option("-o,--output", output, "BVH to write ('-' writes stdout)");
  app.add_option("--model", model_path, "Model written by motion-train")->capture_default_str();
  app.add_option("--skeleton", skeleton,
                 "Skeleton profile NAME or FILE.json, or humanoid mapping FILE.json, of the "
                 "input (default: the model's if it fits, else detected)");
  strider::cli::LayeredSettings settings(app, synth::repair_settings(),
                                         "Repair settings (defaults: configs/repair.json)");
  settings.option("--method", "method");
  settings.option("--iterations", "iterations");
  settings.option("--learning-rate", "learning_rate");
  settings.option("--smoothing", "smoothing");
  app.add_option(
      "--report", report,
      "Write a JSON report (costs before/after, iterations, ms per stage); '-' for stdout");
  app.add_option("--threads", threads, "Threads for the network")
      ->check(strider::cli::number_in(1, 1024))
      ->capture_default_str();
  app.add_flag("--force", force, "Write the output even over an existing file of another kind");
  strider::cli::add_common(app,
                           "motion-repair noisy.bvh -o clean.bvh --report report.json\n"
                           "  motion-view noisy.bvh clean.bvh -o view.html   # watch both");
  return strider::cli::run(app, argc, argv, [&] {
    const synth::RepairOptions options = settings.resolve();
    if (settings.print_config(options)) return strider::cli::kOk;
    if (input.empty() || output.empty()) {
      strider::cli::print_error("INPUT and --output are required (see motion-repair --help)");
      return strider::cli::kUsage;
    }
    if (output == "-" && report == "-") {
      strider::cli::print_error("--output and --report cannot both be stdout");
      return strider::cli::kUsage;
    }
    const std::vector<std::string> inputs = {input, model_path, settings.config_path(), skeleton};
    strider::check_output_path(output, inputs, strider::FileKind::bvh, force);
    strider::check_report_path(report, inputs, {output}, force);
    strider::nn::set_threads(threads);
    const auto model = synth::load_model(model_path, strider::cli::config_dir() + "/skeletons");
    synth::Workspace ws(*model);
    const synth::RepairReport r = synth::repair_file(ws, input, output, options, skeleton,
                                                     strider::cli::config_dir() + "/skeletons");
    spdlog::info(
        "{} iterations; costs {:.4g} -> {:.4g}; bone-length error {:.3g} -> {:.3g} cm; {:.0f} ms",
        r.iterations, r.projected.total(), r.repaired.total(), r.projected.bone_length_error_cm,
        r.repaired.bone_length_error_cm, r.ms.total());
    strider::cli::write_report(report, synth::to_json(r));
    return strider::cli::kOk;
  });
}
