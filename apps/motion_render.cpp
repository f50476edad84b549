// motion-render: pictures of BVH takes (a filmstrip of stick figures, an animation of them, one
// joint's curves) and of training runs (loss against epoch), as PNG, SVG, GIF or WebP.
#include <spdlog/spdlog.h>

#include "cli.h"
#include "strider/render/command.h"

int main(int argc, char** argv) {
  namespace render = strider::render;
  using strider::cli::accepted_by;
  CLI::App app{
      "Draw BVH takes as a filmstrip of stick figures (one row per file, one column per time, "
      "ground grid, path on the floor, planted feet marked, or all in one row with --overlay; PNG "
      "or SVG), as an animation of them (side by side; GIF or WebP), or one joint's curves over "
      "time (--curves), or training and validation loss against epoch (--loss). The format is "
      "the output's extension.",
      "motion-render"};
  render::RenderRequest r;
  r.profiles_dir = strider::cli::config_dir() + "/skeletons";
  app.add_option("FILE", r.files, "BVH files ('-' reads stdin)");
  app.add_option("-o,--output", r.output,
                 "Picture to write: PATH.png or PATH.svg (a filmstrip), PATH.gif or PATH.webp (an "
                 "animation)")
      ->required()
      ->type_name("PATH")
      ->check(accepted_by(render::format_for_path));
  auto* times = app.add_option("--times", r.times,
                               "Figures per file, at evenly spaced times over the longest take "
                               "(default 6)")
                    ->type_name("N")
                    ->check(CLI::Range(1, 100));
  app.add_option("--colors", r.colours,
                 "Colours per file, comma-separated: #rrggbb or green, yellow, white, orange, "
                 "cyan, magenta, red, blue, grey (default green,yellow,white,...)")
      ->delimiter(',')
      ->type_name("COLOUR")
      ->check(accepted_by(render::parse_color));
  auto* view = app.add_option("--view", r.view,
                              "side (looking along +X, +Z to the right), front (looking along "
                              "-Z), top, or an azimuth in degrees (90 = side, 180 = front); seen "
                              "from 15 degrees above (default side)")
                   ->type_name("side|front|top|DEG")
                   ->check(accepted_by(render::parse_view));
  app.add_option("--width", r.width, "Picture width in pixels (default: from the content)")
      ->type_name("W")
      ->check(CLI::Range(16, 16384));
  app.add_option("--height", r.height,
                 "Picture height in pixels (default: from the content; an animation 480)")
      ->type_name("H")
      ->check(CLI::Range(16, 16384));
  auto* fps = app.add_option("--fps", r.fps,
                             "Animation frames per second, above 0, at most 120 (50 for GIF) "
                             "(default 30, or the fastest take's rate if lower)")
                  ->type_name("F")
                  ->check(accepted_by(render::parse_fps));
  auto* seconds = app.add_option("--seconds", r.seconds,
                                 "Animation time range in seconds, A:B, A: or :B (default the "
                                 "whole of the longest take)")
                      ->type_name("A:B")
                      ->check(accepted_by(render::parse_seconds));
  auto* overlay = app.add_flag("--overlay", r.overlay,
                               "All files in one panel (one row of a filmstrip), following the "
                               "first file, instead of side by side");
  auto* threads = app.add_option("--threads", r.threads,
                                 "Animation: threads drawing frames (default one per core)")
                      ->type_name("N")
                      ->check(CLI::Range(1, 64));
  auto* curves = app.add_option("--curves", r.joint,
                                "Instead of a filmstrip, chart JOINT's world position and "
                                "rotation channels over time, one colour per file")
                     ->type_name("JOINT");
  auto* loss = app.add_option("--loss", r.losses,
                              "Instead of BVH files, chart training and validation loss from "
                              "these CSV files (as motion-train writes them)")
                   ->type_name("CSV");
  loss->excludes(curves);
  for (auto* filmstrip_only : {times, view, fps, seconds, overlay, threads})
    filmstrip_only->excludes(curves)->excludes(loss);
  app.add_flag("--force", r.force, "Write the picture even over an existing file of another kind");
  strider::cli::add_common(
      app,
      "motion-render ../shared/data/golden/dataset-2_walk_normal_013.bvh "
      "../shared/data/golden/dataset-2_walk_elderly_001.bvh -o strip.png --times 8\n  "
      "motion-render ../shared/data/golden/dataset-2_walk_normal_013.bvh -o walk.gif --fps 15");
  return strider::cli::run(app, argc, argv, [&] {
    r.times_given = times->count() > 0;
    for (const auto& warning : render::render_command(r)) spdlog::warn("{}", warning);
    return strider::cli::kOk;
  });
}
