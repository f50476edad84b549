#pragma once
// What motion-train does once its command line is parsed: the output checks, the stage (or the
// refit), the progress on stderr and the report. It logs through spdlog's default logger, which
// the tools set up (apps/cli/cli.h), so the tool itself is only its options.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "strider/synth/train.h"

namespace strider::synth {

// One epoch as motion-train's report lists it: its losses, seconds, steps, the milliseconds per
// step spent summing gradients over the ranks, the gradient norms and the learning rate; the
// validation loss is null without validation windows.
nlohmann::ordered_json to_json(const EpochReport& report);

// motion-train's command line after parsing: the resolved config, where it came from, and the
// run's switches.
struct TrainRequest {
  TrainConfig config;
  std::string config_path;                 // the --config file
  std::string report;                      // --report: "" none, "-" stdout, else a file
  bool resume = false;                     // continue the run whose checkpoint is config.output
  bool refit = false;                      // refit_model instead of training
  bool force = false;                      // write over an existing file of another kind
  int stop_after = 0;                      // epochs of this run, 0: until config.epochs
  std::vector<std::string> allow_changes;  // with resume: config keys that may differ
};

// Checks every output before the first epoch (none may be an input, each directory writable:
// check_output_path and check_report_path), then refits or trains as `request` says. Under
// mpirun every rank trains; rank 0 alone shows progress (a bar on a terminal, a line per epoch)
// and writes the files. Each epoch's checkpoint is kept even if a later step fails, so --resume
// continues from it. Returns the report (the config, ranks, layout, output and the epochs of
// this run) on rank 0 after training, nothing after a refit or on another rank. Throws what
// train and refit_model throw, and strider::UsageError for an output that would destroy an input.
std::optional<nlohmann::ordered_json> train_command(const TrainRequest& request);

}  // namespace strider::synth
