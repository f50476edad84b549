// motion-repair: a take projected onto the motion manifold and repaired there (foot contacts,
// floor, bone lengths, trajectory), written back onto its own skeleton.
#include "cli.h"
#include "strider/synth/repair_command.h"

int main(int argc, char** argv) {
  namespace synth = strider::synth;
  CLI::App app{
      "Repair a BVH take on the learned motion manifold: encode, minimise foot-skate, floor, "
      "bone-length and trajectory costs over the hidden units, decode, keep what is right in "
      "the input (method robust: its difference from the manifold where that is neither a spike "
      "nor noise; method projection: nothing), and fit the take's own skeleton to the result "
      "(IK). Output keeps the input's skeleton, channels and frame rate.",
      "motion-repair"};
  synth::RepairRequest r;
  r.model = strider::cli::default_model();
  r.profiles_dir = strider::cli::config_dir() + "/skeletons";
  app.add_option("INPUT", r.input, "BVH take ('-' reads stdin)");
  app.add_option("-o,--output", r.output, "BVH to write ('-' writes stdout)");
  app.add_option("--model", r.model, "Model written by motion-train")->capture_default_str();
  app.add_option("--skeleton", r.skeleton,
                 "Skeleton profile NAME or FILE.json, or humanoid mapping FILE.json, of the "
                 "input (default: the model's if it fits, else detected)");
  strider::cli::LayeredSettings settings(app, synth::repair_settings(),
                                         "Repair settings (defaults: configs/repair.json)");
  settings.option("--method", "method");
  settings.option("--iterations", "iterations");
  settings.option("--learning-rate", "learning_rate");
  settings.option("--smoothing", "smoothing");
  app.add_option(
      "--report", r.report,
      "Write a JSON report (costs before/after, iterations, ms per stage); '-' for stdout");
  app.add_option("--threads", r.threads, "Threads for the network")
      ->check(strider::cli::number_in(1, 1024))
      ->capture_default_str();
  app.add_flag("--force", r.force, "Write the output even over an existing file of another kind");
  strider::cli::add_common(app,
                           "motion-repair noisy.bvh -o clean.bvh --report report.json\n"
                           "  motion-view noisy.bvh clean.bvh -o view.html   # watch both");
  return strider::cli::run(app, argc, argv, [&] {
    r.options = settings.resolve();
    if (settings.print_config(r.options)) return strider::cli::kOk;
    r.config_path = settings.config_path();
    strider::cli::write_report(r.report, synth::repair_command(r));
    return strider::cli::kOk;
  });
}
