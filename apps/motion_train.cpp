// motion-train: train the autoencoder or the regressor stage from a JSON config.
#include "cli.h"
#include "strider/synth/train_command.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Train the motion manifold (autoencoder stage), the trajectory regressor through the "
      "frozen decoder (regressor stage), or the style and content classifier of a finished model "
      "(classifier stage), from a JSON config.",
      "motion-train"};
  strider::synth::TrainRequest r;
  strider::cli::LayeredSettings settings(
      app, strider::synth::train_settings(),
      "Training config (configs/autoencoder.json, configs/regressor.json, "
      "configs/classifier.json)",
      true);
  settings.option("--threads", "threads");
  app.add_flag("--resume", r.resume, "Continue the run whose checkpoint is the config's output");
  app.add_option("--allow-config-change", r.allow_changes,
                 "With --resume: accept a change of these config keys (e.g. learning_rate)")
      ->needs("--resume");
  app.add_flag("--refit", r.refit,
               "Regressor stage: refit the finished model's style bank, gait model and classifier "
               "from the config's data (a clip set of the same takes with new labels, say); its "
               "networks stay")
      ->excludes("--resume");
  app.add_option("--stop-after", r.stop_after,
                 "Stop after this many epochs of this run (to split a long run)")
      ->check(strider::cli::number_in(1, 100000));
  app.add_option(
      "--report", r.report,
      "Write a JSON report (the epochs of this run with their losses and seconds); '-' for stdout");
  app.add_flag("--force", r.force, "Write the output even over an existing file of another kind");
  strider::cli::add_common(app,
                           "motion-train --config configs/autoencoder.json && motion-train "
                           "--config configs/regressor.json  (on N nodes: mpirun -np N "
                           "motion-train --config ... --threads T)");
  return strider::cli::run(app, argc, argv, [&] {
    r.config = settings.resolve();
    if (settings.print_config(r.config)) return strider::cli::kOk;
    r.config_path = settings.config_path();
    if (const auto report = strider::synth::train_command(r))
      strider::cli::write_report(r.report, *report);
    return strider::cli::kOk;
  });
}
