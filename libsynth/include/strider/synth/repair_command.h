#pragma once
// What motion-repair does once its command line is parsed: the checks across its options and
// paths, the model, the repair and its summary line. It logs through spdlog's default logger,
// which the tools set up (apps/cli/cli.h), so the tool itself is only its options.
#include <string>

#include <nlohmann/json.hpp>

#include "strider/synth/repair.h"

namespace strider::synth {

// motion-repair's command line after parsing.
struct RepairRequest {
  std::string model;          // the model file
  std::string input, output;  // BVH files, '-' for stdin, stdout
  std::string skeleton;       // the input's profile NAME or FILE.json, "" to detect it
  RepairOptions options;      // the resolved settings
  std::string config_path;    // --config, "" for the built-in defaults
  std::string report;         // --report: "" none, "-" stdout, else a file
  std::string profiles_dir;   // configs/skeletons
  int threads = 2;            // threads for the network
  bool force = false;         // write over an existing file of another kind
};

// Checks the request (an input and an output, not both the output and the report on stdout:
// strider::UsageError) and the output paths against the inputs (check_output_path,
// check_report_path) before loading the model, repairs the take (repair_file), logs its summary
// (iterations, costs and bone-length error before and after, milliseconds) and returns the
// report (to_json of the RepairReport). Throws what load_model and repair_file throw.
nlohmann::ordered_json repair_command(const RepairRequest& request);

}  // namespace strider::synth
