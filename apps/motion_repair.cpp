// motion-repair: a take projected onto the motion manifold and repaired there (foot contacts,
// floor, bone lengths, trajectory), written back onto its own skeleton.
#include <unistd.h>

#include <iostream>

#include <spdlog/spdlog.h>

#include "cli.h"
#include "strider/common/fileio.h"
#include "strider/synth/repair.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Repair a BVH take on the learned motion manifold: encode, minimise foot-skate, floor, "
      "bone-length and trajectory costs over the hidden units, decode, and fit the take's own "
      "skeleton to the result (IK). Output keeps the input's skeleton, channels and frame rate.",
      "motion-repair"};
  std::string model_path = strider::cli::default_model(), input, output, report, config, skeleton;
  int iterations = -1;
  double learning_rate = 0, smoothing = -1;
  bool print_config = false, force = false;
  int threads = 2;
  app.add_option("INPUT", input, "BVH take ('-' reads stdin)");
  app.add_option("-o,--output", output, "BVH to write ('-' writes stdout)");
  app.add_option("--model", model_path, "Model written by motion-train")->capture_default_str();
  app.add_option("--skeleton", skeleton,
                 "Skeleton profile NAME or FILE.json of the input (default: the model's if it "
                 "fits, else detected)");
  app.add_option("--config", config, "Repair settings (default: configs/repair.json)");
  app.add_option("--iterations", iterations, "Adam steps on the hidden units (0: plain projection)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--learning-rate", learning_rate, "Adam step size")->check(CLI::PositiveNumber);
  app.add_option("--smoothing", smoothing,
                 "Gaussian smoothing (frames at the model's rate) of the input's joint "
                 "positions before encoding; for noisy input")
      ->check(CLI::NonNegativeNumber);
  app.add_option(
      "--report", report,
      "Write a JSON report (costs before/after, iterations, ms per stage); '-' for stdout");
  app.add_option("--threads", threads, "Threads for the network")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--print-config", print_config, "Print the settings in force as JSON and exit");
  app.add_flag("--force", force, "Write the output even over an existing file of another kind");
  strider::cli::add_common(app, "motion-repair noisy.bvh -o clean.bvh --report report.json");
  return strider::cli::run(app, argc, argv, [&] {
    const std::string default_config = strider::cli::config_dir() + "/repair.json";
    strider::synth::RepairOptions options;
    if (!config.empty())
      options = strider::synth::load_repair_options(config);
    else if (access(default_config.c_str(), R_OK) == 0)
      options = strider::synth::load_repair_options(default_config);
    if (iterations >= 0) options.optimise.iterations = iterations;
    if (learning_rate > 0) options.optimise.learning_rate = learning_rate;
    if (smoothing >= 0) options.smoothing = smoothing;
    if (print_config) {
      std::cout << strider::synth::to_json(options).dump(2) << '\n';
      return strider::cli::kOk;
    }
    if (input.empty() || output.empty()) {
      strider::cli::print_error("INPUT and --output are required (see motion-repair --help)");
      return strider::cli::kUsage;
    }
    if (output == "-" && report == "-") {
      strider::cli::print_error("--output and --report cannot both be stdout");
      return strider::cli::kUsage;
    }
    const std::vector<std::string> inputs = {input, model_path, config, skeleton};
    strider::check_output_path(output, inputs, strider::FileKind::bvh, force);
    if (!report.empty() && report != "-") {
      auto read = inputs;
      read.push_back(output);
      strider::check_output_path(report, read, strider::FileKind::json, force);
    }
    strider::nn::set_threads(threads);
    auto model = strider::synth::load_model(model_path, strider::cli::config_dir() + "/skeletons");
    const auto r = strider::synth::repair_file(*model, input, output, options, skeleton,
                                               strider::cli::config_dir() + "/skeletons");
    spdlog::info(
        "{} iterations; costs {:.4g} -> {:.4g}; bone-length error {:.3g} -> {:.3g} cm; {:.0f} ms",
        r["iterations"].get<int>(), r["costs"]["projected"]["total"].get<double>(),
        r["costs"]["repaired"]["total"].get<double>(),
        r["costs"]["projected"]["bone_length_error_cm"].get<double>(),
        r["costs"]["repaired"]["bone_length_error_cm"].get<double>(),
        r["ms"]["total"].get<double>());
    if (report == "-")
      std::cout << r.dump(2) << '\n';
    else if (!report.empty())
      strider::write_file_atomic(report, r.dump(2) + "\n");
    return strider::cli::kOk;
  });
}
