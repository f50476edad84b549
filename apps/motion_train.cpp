// motion-train: train the autoencoder or the regressor stage from a JSON config.
#include <unistd.h>

#include <cstdio>

#include <spdlog/spdlog.h>

#include "cli.h"
#include "strider/common/fileio.h"
#include "strider/common/parallel.h"
#include "strider/common/timing.h"
#include "strider/synth/train.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Train the motion manifold (autoencoder stage), the trajectory regressor through the "
      "frozen decoder (regressor stage), or the style and content classifier of a finished model "
      "(classifier stage), from a JSON config.",
      "motion-train"};
  std::string report;
  bool resume = false, force = false, refit = false;
  int stop_after = 0;
  strider::cli::LayeredSettings settings(
      app, strider::synth::train_settings(),
      "Training config (configs/autoencoder.json, configs/regressor.json, "
      "configs/classifier.json)",
      true);
  settings.option("--threads", "threads");
  std::vector<std::string> allow_changes;
  app.add_flag("--resume", resume, "Continue the run whose checkpoint is the config's output");
  app.add_option("--allow-config-change", allow_changes,
                 "With --resume: accept a change of these config keys (e.g. learning_rate)")
      ->needs("--resume");
  app.add_flag("--refit", refit,
               "Regressor stage: refit the finished model's style bank, gait model and classifier "
               "from the config's data (a clip set of the same takes with new labels, say); its "
               "networks stay")
      ->excludes("--resume");
  app.add_option("--stop-after", stop_after,
                 "Stop after this many epochs of this run (to split a long run)")
      ->check(strider::cli::number_in(1, 100000));
  app.add_option(
      "--report", report,
      "Write a JSON report (the epochs of this run with their losses and seconds); '-' for stdout");
  app.add_flag("--force", force, "Write the output even over an existing file of another kind");
  strider::cli::add_common(app,
                           "motion-train --config configs/autoencoder.json && motion-train "
                           "--config configs/regressor.json  (on N nodes: mpirun -np N "
                           "motion-train --config ... --threads T)");
  return strider::cli::run(app, argc, argv, [&] {
    const auto config = settings.resolve();
    if (settings.print_config()) {
      std::printf("%s\n", settings.to_json(config).dump(2).c_str());
      return strider::cli::kOk;
    }
    // Every output checked before the first epoch: none may be an input, and each directory
    // must be writable.
    // The classifier stage may rewrite its model in place.
    const bool classifier = config.stage == strider::synth::TrainStage::classifier;
    std::vector<std::string> inputs = {settings.config_path(), config.data};
    if (!classifier || config.autoencoder != config.output) inputs.push_back(config.autoencoder);
    strider::check_output_path(config.output, inputs, strider::FileKind::checkpoint, force);
    if (!classifier)
      strider::check_output_path(config.output + ".csv", inputs, strider::FileKind::csv, force);
    strider::check_report_path(report, inputs, {config.output, config.output + ".csv"}, force);
    if (refit) {
      const auto summary = strider::synth::refit_model(config);
      if (!summary.classifier_missing.empty())
        spdlog::warn("{}: no classifier ({})", config.output, summary.classifier_missing);
      spdlog::info("{}: refitted the style bank, gait model and classifier from {}", config.output,
                   config.data);
      return strider::cli::kOk;
    }
    // Under mpirun every rank trains; rank 0 alone shows progress and writes the files.
    const int ranks = strider::parallel::size();
    const std::string layout = strider::parallel::layout(ranks, config.threads);
    spdlog::info("training the {} stage on {}", to_string(config.stage), layout);
    const bool bar = isatty(STDERR_FILENO) && spdlog::get_level() <= spdlog::level::info;
    const strider::Stopwatch watch;
    long long batches_run = 0;
    nlohmann::ordered_json epochs = nlohmann::ordered_json::array();
    const auto summary = strider::synth::train(
        config, resume, stop_after,
        [&](int epoch, int b, int batches, double loss) {
          if (!bar) return;
          // ETA from this run's pace: batches left in all remaining epochs times seconds per batch.
          ++batches_run;
          const double elapsed = watch.elapsed_s();
          const double left = double(config.epochs - epoch) * batches + (batches - b);
          const int eta = int(left * elapsed / double(batches_run));
          std::fprintf(stderr, "\repoch %d/%d  batch %d/%d  loss %.5f  ETA %d:%02d   ", epoch,
                       config.epochs, b, batches, loss, eta / 60, eta % 60);
        },
        [&](const strider::synth::EpochReport& r) {
          if (bar) std::fputc('\r', stderr);
          // This epoch's checkpoint stays even if a later step fails: --resume continues from it.
          strider::keep_committed_outputs();
          epochs.push_back(
              {{"epoch", r.epoch},
               {"train_loss", r.train_loss},
               {"validation_loss", r.validation_loss ? nlohmann::ordered_json(*r.validation_loss)
                                                     : nlohmann::ordered_json()},
               {"seconds", r.seconds},
               {"steps", r.steps},
               {"allreduce_ms_per_step", 1e3 * r.allreduce_seconds / r.steps},
               {"gradient_norm_median", r.gradient_norm_median},
               {"gradient_norm_max", r.gradient_norm_max},
               {"clipped_steps", r.clipped_steps},
               {"learning_rate", r.learning_rate}});
          const double elapsed = watch.elapsed_s();
          spdlog::info(
              "epoch {}/{}: train {:.5f}  validation {}  {:.1f} s  (elapsed {:.0f} s)  gradient "
              "norm {:.3g} median, {:.3g} max, {} clipped  lr {:.3g}",
              r.epoch, r.epochs, r.train_loss,
              r.validation_loss ? fmt::format("{:.5f}", *r.validation_loss) : "n/a", r.seconds,
              elapsed, r.gradient_norm_median, r.gradient_norm_max, r.clipped_steps,
              r.learning_rate);
        },
        allow_changes);
    if (config.stage == strider::synth::TrainStage::regressor && summary.complete &&
        !summary.has_gait)
      spdlog::warn("{}: no gait model ({}); synthesis from a path spec will refuse this model",
                   config.output, summary.gait_missing);
    if (strider::parallel::rank() > 0) return strider::cli::kOk;
    if (!summary.classifier_missing.empty())
      spdlog::warn("{}: no classifier ({})", config.output, summary.classifier_missing);
    if (classifier && spdlog::get_level() <= spdlog::level::info)
      spdlog::info("{}: classifier added", config.output);
    strider::cli::write_report(report, {{"config", settings.to_json(config)},
                                        {"resumed", resume},
                                        {"ranks", ranks},
                                        {"threads_per_rank", config.threads},
                                        {"layout", layout},
                                        {"output", config.output},
                                        {"epochs", epochs}});
    return strider::cli::kOk;
  });
}
