// motion-synth: a new take with the style of a content clip (or a named style of the model)
// following the path of another clip or of a path spec.
#include <unistd.h>

#include <iostream>

#include <spdlog/spdlog.h>

#include "cli.h"
#include "strider/common/fileio.h"
#include "strider/motion/edit.h"
#include "strider/synth/synth.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Synthesise motion: the style of a content clip (--content) or of a named style of the model "
      "(--style) along the path of a clip or of a path spec (--path), on the content's skeleton, "
      "the "
      "model's, or --skeleton. Written at the model's frame rate (60 fps) unless --fps.",
      "motion-synth"};
  std::string model_path = strider::cli::default_model(), content, style, path, output, skeleton,
              report, config;
  // Defaults from configs/synth.json when it is there, so --help shows the settings in force.
  const std::string default_config = strider::cli::config_dir() + "/synth.json";
  strider::synth::SynthOptions options;
  try {
    if (access(default_config.c_str(), R_OK) == 0)
      options = strider::synth::load_synth_options(default_config);
  } catch (const std::exception& e) {
    strider::cli::print_error(e.what());
    return strider::cli::kFailed;
  }
  int iterations = -1, threads = 2;
  double fps = 0;
  bool list_styles = false, print_config = false, force = false;
  app.add_option("--model", model_path, "Model written by motion-train")->capture_default_str();
  app.add_option("--content", content, "BVH clip whose style to keep");
  app.add_option("--style", style,
                 "A style of the model's style bank instead of --content (see --list-styles)");
  app.add_option("--path", path,
                 "BVH clip whose trajectory and foot contacts to follow, or a path spec FILE.json "
                 "(samples/paths/README.md)");
  app.add_option("-o,--output", output, "BVH to write ('-' writes stdout)");
  app.add_option("--skeleton", skeleton,
                 "BVH whose skeleton to write (default: the content's, else the model's)");
  app.add_option("--fps", fps, "Frame rate to write (default: the model's, 60)")
      ->check(CLI::PositiveNumber);
  app.add_option("--method", options.method,
                 "seed (regressor, then style descent) or holden (noise, more steps)")
      ->check(CLI::IsMember({"seed", "holden"}))
      ->capture_default_str();
  app.add_option("--iterations", iterations, "Adam steps of the constraint pass (default 100)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--style-iterations", options.style_iterations,
                 "Adam steps of the style descent (default: 50 seed, 250 holden)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--alpha", options.alpha, "Weight of the style (Gram) loss")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--beta", options.beta, "Weight of the content loss")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--style-learning-rate", options.style_learning_rate,
                 "Adam step size of the style descent")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("!--style-on-hidden", options.style_through_decoder,
               "Gram of H itself in the style loss (default: of encode(decode(H)))");
  app.add_option("--constraint-style-share", options.constraint_style_share,
                 "Weight of the style loss in the constraint pass, as a share of --alpha")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--seed", options.seed, "Seed of Holden's starting noise")->capture_default_str();
  app.add_option("--threads", threads, "Threads for the network")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--report", report,
                 "Write a JSON report (times per stage, losses, scores); '-' for stdout");
  app.add_flag("--list-styles", list_styles, "Print the model's style names and exit");
  app.add_option(
      "--config", config,
      "Synthesis settings (default: configs/synth.json); options given here override it");
  app.add_flag("--print-config", print_config, "Print the settings in force as JSON and exit");
  app.add_flag("--force", force, "Write the output even over an existing file of another kind");
  strider::cli::add_common(
      app, "motion-synth --style elderly --path samples/paths/circle.json -o out.bvh");
  // Options given on the command line win over --config's values.
  const auto given = options;
  return strider::cli::run(app, argc, argv, [&] {
    namespace synth = strider::synth;
    if (!config.empty()) {
      const auto file = synth::load_synth_options(config);
      auto keep = [&](auto member) {
        if (options.*member == given.*member) options.*member = file.*member;
      };
      keep(&synth::SynthOptions::method);
      keep(&synth::SynthOptions::style_iterations);
      keep(&synth::SynthOptions::style_learning_rate);
      keep(&synth::SynthOptions::alpha);
      keep(&synth::SynthOptions::beta);
      keep(&synth::SynthOptions::style_through_decoder);
      keep(&synth::SynthOptions::constraint_style_share);
      keep(&synth::SynthOptions::seed);
      options.constraints = file.constraints;
    }
    if (iterations >= 0) options.constraints.iterations = iterations;
    if (print_config) {
      std::cout << synth::to_json(options).dump(2) << '\n';
      return strider::cli::kOk;
    }
    strider::nn::set_threads(threads);
    auto model = synth::load_model(model_path, strider::cli::config_dir() + "/skeletons");
    if (list_styles) {
      for (const auto& [name, gram] : model->styles) std::cout << name << '\n';
      return strider::cli::kOk;
    }
    if (content.empty() == style.empty() || path.empty() || output.empty()) {
      strider::cli::print_error(
          "give --content or --style, --path and --output (see motion-synth --help)");
      return strider::cli::kUsage;
    }
    if (output == "-" && report == "-") {
      strider::cli::print_error("--output and --report cannot both be stdout");
      return strider::cli::kUsage;
    }
    const std::vector<std::string> inputs = {model_path, content, path, skeleton, config};
    strider::check_output_path(output, inputs, strider::FileKind::bvh, force);
    if (!report.empty() && report != "-") {
      auto read = inputs;
      read.push_back(output);
      strider::check_output_path(report, read, strider::FileKind::json, force);
    }
    const std::string profiles = strider::cli::config_dir() + "/skeletons";
    auto profile_of = [&](const strider::motion::BvhDocument& doc, const std::string& file) {
      return synth::profile_for_take(*model, doc, file, "", profiles);
    };
    const bool spec = path.size() > 5 && path.compare(path.size() - 5, 5, ".json") == 0;
    const synth::PathInput route =
        spec ? synth::path_from_spec(*model, synth::load_path_spec(path), path) : [&] {
          const auto clip = strider::motion::read_bvh_file(path);
          return synth::path_from_clip(*model, clip, profile_of(clip, path), path);
        }();
    std::optional<strider::motion::BvhDocument> content_clip;
    if (!content.empty()) content_clip = strider::motion::read_bvh_file(content);
    const auto target = content_clip ? synth::style_of_clip(*model, *content_clip,
                                                            profile_of(*content_clip, content))
                                     : synth::style_of_name(*model, style);
    strider::motion::BvhDocument out_skeleton;
    std::string skeleton_name;
    if (!skeleton.empty())
      out_skeleton = strider::motion::read_bvh_file(skeleton), skeleton_name = skeleton;
    else if (content_clip)
      out_skeleton = *content_clip, skeleton_name = content;
    else if (!model->skeleton.empty())
      out_skeleton = strider::motion::parse_bvh(model->skeleton, model_path + " (skeleton)"),
      skeleton_name = "the model's";
    else
      throw std::runtime_error(model_path + ": holds no skeleton; give --skeleton FILE.bvh");
    const auto result = synth::synthesize(*model, route, target, out_skeleton,
                                          profile_of(out_skeleton, skeleton_name), options);
    strider::motion::write_bvh_file(
        fps > 0 ? strider::motion::resample(result.motion, fps) : result.motion, output);
    const auto& r = result.report;
    spdlog::info("{} frames ({} method): style distance {:.3f}, path error {:.3f} m, {:.0f} ms",
                 r["frames"].get<int>(), options.method,
                 r["scores"]["style_distance"].get<double>(),
                 r["scores"]["path_error_m"].get<double>(), r["ms"]["total"].get<double>());
    if (report == "-")
      std::cout << r.dump(2) << '\n';
    else if (!report.empty())
      strider::write_file_atomic(report, r.dump(2) + "\n");
    return strider::cli::kOk;
  });
}
