// motion-synth: a new take with the style of a content clip (or a named style of the model)
// following the path of another clip or of a path spec.
#include <cstdio>

#include "cli.h"
#include "strider/synth/synth_command.h"

int main(int argc, char** argv) {
  namespace synth = strider::synth;
  CLI::App app{
      "Synthesise motion: the style of a content clip (--content) or of a named style of the "
      "model (--style) along the path of a clip or of a path spec (--path), on the content's "
      "skeleton, the model's, or --skeleton. Written at the model's frame rate (60 fps) unless "
      "--fps.",
      "motion-synth"};
  synth::SynthRequest r;
  r.model = strider::cli::default_model();
  r.profiles_dir = strider::cli::config_dir() + "/skeletons";
  bool list_styles = false;
  app.add_option("--model", r.model, "Model written by motion-train")->capture_default_str();
  app.add_option("--content", r.files.content, "BVH clip whose style to keep");
  app.add_option("--style", r.files.style,
                 "A style of the model's style bank instead of --content (see --list-styles)");
  app.add_option("--content-kind", r.files.content_kind,
                 "With --style: the content kind of its bank entry (walk, run, ...; default: the "
                 "kind whose typical speed is nearest the path's)");
  app.add_option("--path", r.files.path,
                 "BVH clip whose trajectory and foot contacts to follow, or a path spec FILE.json "
                 "(samples/paths/README.md)");
  app.add_option("-o,--output", r.files.output, "BVH to write ('-' writes stdout)");
  app.add_option("--skeleton", r.files.skeleton,
                 "BVH whose skeleton to write (default: the content's, else the model's)");
  app.add_option("--fps", r.files.fps, "Frame rate to write (default: the model's, 60)")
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
  app.add_option("--threads", r.threads, "Threads for the network")
      ->check(strider::cli::number_in(1, 1024))
      ->capture_default_str();
  app.add_option("--report", r.report,
                 "Write a JSON report (times per stage, losses, scores); '-' for stdout");
  app.add_flag("--list-styles", list_styles,
               "Print the model's styles, one a line: name, typical walking speed (m/s) and the "
               "content kinds with their typical speed and cadence; then exit");
  app.add_flag("--force", r.force, "Write the output even over an existing file of another kind");
  strider::cli::add_common(app,
                           "motion-synth --style elderly --path samples/paths/circle.json -o "
                           "out.bvh\n  motion-view out.bvh -o out.html   # watch it in a browser");
  return strider::cli::run(app, argc, argv, [&] {
    r.options = settings.resolve();
    if (settings.print_config(r.options)) return strider::cli::kOk;
    if (list_styles) {
      std::fputs(synth::style_list(r.model, r.profiles_dir).c_str(), stdout);
      return strider::cli::kOk;
    }
    r.config_path = settings.config_path();
    strider::cli::write_report(r.report, synth::synth_command(r));
    return strider::cli::kOk;
  });
}
