#pragma once
// What motion-synth does once its command line is parsed: the model, the checks across its
// options and paths, the synthesis and its summary line. It logs through spdlog's default logger,
// which the tools set up (apps/cli/cli.h), so the tool itself is only its options.
#include <string>

#include <nlohmann/json.hpp>

#include "strider/synth/synth.h"

namespace strider::synth {

// motion-synth's command line after parsing.
struct SynthRequest {
  std::string model;         // the model file
  SynthFiles files;          // content or style, path, skeleton, output, fps
  SynthOptions options;      // the resolved settings
  std::string config_path;   // --config, "" for the built-in defaults
  std::string report;        // --report: "" none, "-" stdout, else a file
  std::string profiles_dir;  // configs/skeletons
  int threads = 2;           // threads for the network
  bool force = false;        // write over an existing file of another kind
};

// The styles of the model at `model`, one a line as style_line writes them, each ending in a
// newline. Throws what load_model throws.
std::string style_list(const std::string& model, const std::string& profiles_dir);

// Loads the model, checks the request (content or style, a path and an output; a content kind
// only with a style; not both the output and the report on stdout: strider::UsageError) and the
// output paths against the inputs (check_output_path, check_report_path), synthesises the take
// (synthesize_files), logs its summary (path error, style distance and the classifier's verdict,
// milliseconds) and returns the report (to_json of the SynthReport). Throws what load_model and
// synthesize_files throw.
nlohmann::ordered_json synth_command(const SynthRequest& request);

}  // namespace strider::synth
