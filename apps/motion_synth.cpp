// motion-synth: a new take with the style of a content clip (or a named style of the model)
// following the path of another clip or of a path spec.
#include <cstdio>

#include <spdlog/spdlog.h>

#include "cli.h"
#include "strider/synth/synth.h"

int main(int argc, char** argv) {
  namespace synth = strider::synth;
  CLI::App app{
      "Synthesise motion: the style of a content clip (--content) or of a named style of the "
      "model (--style) along the path of a clip or of a path spec (--path), on the content's "
      "skeleton, the model's, or --skeleton. Written at the model's frame rate (60 fps) unless "
      "--fps.",
      "motion-synth"};
  std::string model_path = strider::cli::default_model(), report;
  synth::SynthFiles files;
  int threads = 2;
  bool list_styles = false, force = false;
  app.add_option("--model", model_path, "Model written by motion-train")->capture_default_str();
  app.add_option("--content", files.content, "BVH clip whose style to keep");
  app.add_option("--style", files.style,
                 "A style of the model's style bank instead of --content (see --list-styles)");
  app.add_option("--content-kind", files.content_kind,
                 "With --style: the content kind of its bank entry (walk, run, ...; default: the "
                 "kind whose typical speed is nearest the path's)");
  app.add_option("--path", files.path,
                 "BVH clip whose trajectory and foot contacts to follow, or a path spec FILE.json "
                 "(samples/paths/README.md)");
  app.add_option("-o,--output", files.output, "BVH to write ('-' writes stdout)");
  app.add_option("--skeleton", files.skeleton,
                 "BVH whose skeleton to write (default: the content's, else the model's)");
  app.add_option("--fps", files.fps, "Frame rate to write (default: the model's, 60)")
      ->check(strider::cli::number_in(1, 1000));
  strider::cli::LayeredSettings settings(app, synth::synth_settings(),
                                         "Synthesis settings (defaults: configs/synth.json); "
                                         "options typed here override it");
  settings.option("--method", "method");
  settings.option("--iterations", "constraints.iterations", "Adam steps of the constraint pass");
  settings.option("--style-iterations", "style_iterations");
  settings.option("--alpha", "alpha");
  settings.option("--beta", "beta");
  settings.option("--style-learning-rate", "style_learning_rate");
  settings.flag("--style-on-hidden", "style_through_decoder", false,
                "Gram of H itself in the style loss (default: of encode(decode(H)))");
  settings.option("--constraint-style-share", "constraint_style_share");
  settings.option("--seed", "seed");
  app.add_option("--threads", threads, "Threads for the network")
      ->check(strider::cli::number_in(1, 1024))
      ->capture_default_str();
  app.add_option("--report", report,
                 "Write a JSON report (times per stage, losses, scores); '-' for stdout");
  app.add_flag("--list-styles", list_styles,
               "Print the model's styles, one a line: name, typical walking speed (m/s) and the "
               "content kinds with their typical speed and cadence; then exit");
  app.add_flag("--force", force, "Write the output even over an existing file of another kind");
  strider::cli::add_common(app,
                           "motion-synth --style elderly --path samples/paths/circle.json -o "
                           "out.bvh\n  motion-view out.bvh -o out.html   # watch it in a browser");
  return strider::cli::run(app, argc, argv, [&] {
    const synth::SynthOptions options = settings.resolve();
    if (settings.print_config()) {
      std::printf("%s\n", settings.to_json(options).dump(2).c_str());
      return strider::cli::kOk;
    }
    strider::nn::set_threads(threads);
    const auto model = synth::load_model(model_path, strider::cli::config_dir() + "/skeletons");
    if (list_styles) {
      for (const auto& [name, gram] : model->styles)
        std::printf("%s\n", synth::style_line(*model, name).c_str());
      return strider::cli::kOk;
    }
    if (files.content.empty() == files.style.empty() || files.path.empty() ||
        files.output.empty()) {
      strider::cli::print_error(
          "give --content or --style, --path and --output (see motion-synth --help)");
      return strider::cli::kUsage;
    }
    if (!files.content_kind.empty() && files.style.empty()) {
      strider::cli::print_error("a content kind goes with a named style (--style), not --content");
      return strider::cli::kUsage;
    }
    if (files.output == "-" && report == "-") {
      strider::cli::print_error("--output and --report cannot both be stdout");
      return strider::cli::kUsage;
    }
    const std::vector<std::string> inputs = {model_path, files.content, files.path, files.skeleton,
                                             settings.config_path()};
    strider::check_output_path(files.output, inputs, strider::FileKind::bvh, force);
    strider::check_report_path(report, inputs, {files.output}, force);
    synth::Workspace ws(*model);
    const auto result =
        synth::synthesize_files(ws, files, options, strider::cli::config_dir() + "/skeletons");
    const synth::SynthReport& r = result.report;
    const auto& sc = r.scores;
    const std::string verdict =
        sc.wanted_style_probability
            ? fmt::format("; reads as {} (p({}) {:.2f})", sc.classified_style, sc.wanted_style,
                          *sc.wanted_style_probability)
            : "";
    spdlog::info(
        "{} frames ({} method{}): path error {:.3f} m mean, {:.3f} m max (written take against "
        "the path); style distance {:.3f}{}; {:.0f} ms",
        r.frames, synth::to_string(r.method),
        r.style.empty() ? "" : ", style " + r.style + " " + r.content_kind, sc.written_path_error_m,
        sc.written_path_error_max_m, sc.style_distance, verdict, r.ms.total());
    strider::cli::write_report(report, synth::to_json(r));
    return strider::cli::kOk;
  });
}
