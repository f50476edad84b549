#include "strider/synth/train_command.h"

#include <unistd.h>

#include <cstdio>

#include <spdlog/spdlog.h>

#include "strider/common/fileio.h"
#include "strider/common/parallel.h"
#include "strider/common/timing.h"

namespace strider::synth {

namespace {

// Every output checked before the first epoch: none may be an input, and each directory must
// be writable. The classifier stage may rewrite its model in place.
void check_outputs(const TrainRequest& request) {
  const TrainConfig& config = request.config;
  const bool classifier = config.stage == TrainStage::classifier;
  std::vector<std::string> inputs = {request.config_path, config.data};
  if (!classifier || config.autoencoder != config.output) inputs.push_back(config.autoencoder);
  check_output_path(config.output, inputs, FileKind::checkpoint, request.force);
  if (!classifier) check_output_path(config.output + ".csv", inputs, FileKind::csv, request.force);
  check_report_path(request.report, inputs, {config.output, config.output + ".csv"}, request.force);
}

void refit(const TrainConfig& config) {
  const auto summary = refit_model(config);
  if (!summary.classifier_missing.empty())
    spdlog::warn("{}: no classifier ({})", config.output, summary.classifier_missing);
  spdlog::info("{}: refitted the style bank, gait model and classifier from {}", config.output,
               config.data);
}

}  // namespace

nlohmann::ordered_json to_json(const EpochReport& r) {
  return {{"epoch", r.epoch},
          {"train_loss", r.train_loss},
          {"validation_loss", r.validation_loss ? nlohmann::ordered_json(*r.validation_loss)
                                                : nlohmann::ordered_json()},
          {"seconds", r.seconds},
          {"steps", r.steps},
          {"allreduce_ms_per_step", 1e3 * r.allreduce_seconds / r.steps},
          {"gradient_norm_median", r.gradient_norm_median},
          {"gradient_norm_max", r.gradient_norm_max},
          {"clipped_steps", r.clipped_steps},
          {"learning_rate", r.learning_rate}};
}

std::optional<nlohmann::ordered_json> train_command(const TrainRequest& request) {
  const TrainConfig& config = request.config;
  check_outputs(request);
  if (request.refit) {
    refit(config);
    return std::nullopt;
  }
  const int ranks = parallel::size();
  const std::string layout = parallel::layout(ranks, config.threads);
  spdlog::info("training the {} stage on {}", to_string(config.stage), layout);
  const bool bar = isatty(STDERR_FILENO) && spdlog::get_level() <= spdlog::level::info;
  const Stopwatch watch;
  long long batches_run = 0;
  nlohmann::ordered_json epochs = nlohmann::ordered_json::array();
  const auto on_batch = [&](int epoch, int b, int batches, double loss) {
    if (!bar) return;
    // ETA from this run's pace: batches left in all remaining epochs times seconds per batch.
    ++batches_run;
    const double elapsed = watch.elapsed_s();
    const double left = double(config.epochs - epoch) * batches + (batches - b);
    const int eta = int(left * elapsed / double(batches_run));
    std::fprintf(stderr, "\repoch %d/%d  batch %d/%d  loss %.5f  ETA %d:%02d   ", epoch,
                 config.epochs, b, batches, loss, eta / 60, eta % 60);
  };
  const auto on_epoch = [&](const EpochReport& r) {
    if (bar) std::fputc('\r', stderr);
    // This epoch's checkpoint stays even if a later step fails: --resume continues from it.
    keep_committed_outputs();
    epochs.push_back(to_json(r));
    spdlog::info(
        "epoch {}/{}: train {:.5f}  validation {}  {:.1f} s  (elapsed {:.0f} s)  gradient "
        "norm {:.3g} median, {:.3g} max, {} clipped  lr {:.3g}",
        r.epoch, r.epochs, r.train_loss,
        r.validation_loss ? fmt::format("{:.5f}", *r.validation_loss) : "n/a", r.seconds,
        watch.elapsed_s(), r.gradient_norm_median, r.gradient_norm_max, r.clipped_steps,
        r.learning_rate);
  };
  const auto summary =
      train(config, request.resume, request.stop_after, on_batch, on_epoch, request.allow_changes);
  if (config.stage == TrainStage::regressor && summary.complete && !summary.has_gait)
    spdlog::warn("{}: no gait model ({}); synthesis from a path spec will refuse this model",
                 config.output, summary.gait_missing);
  if (parallel::rank() > 0) return std::nullopt;
  if (!summary.classifier_missing.empty())
    spdlog::warn("{}: no classifier ({})", config.output, summary.classifier_missing);
  if (config.stage == TrainStage::classifier && spdlog::get_level() <= spdlog::level::info)
    spdlog::info("{}: classifier added", config.output);
  return nlohmann::ordered_json{{"config", train_settings().to_json(config)},
                                {"resumed", request.resume},
                                {"ranks", ranks},
                                {"threads_per_rank", config.threads},
                                {"layout", layout},
                                {"output", config.output},
                                {"epochs", epochs}};
}

}  // namespace strider::synth
