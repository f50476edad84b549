// motion-render: pictures of BVH takes (a filmstrip of stick figures, an animation of them, or
// one joint's curves over time) and of training runs (loss against epoch), as PNG, SVG, GIF or
// WebP.
#include <algorithm>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <spdlog/spdlog.h>

#include "cli.h"
#include "strider/common/fileio.h"
#include "strider/render/render.h"

namespace {
strider::FileKind output_kind(strider::render::ImageFormat format) {
  using strider::render::ImageFormat;
  switch (format) {
    case ImageFormat::png:
      return strider::FileKind::png;
    case ImageFormat::svg:
      return strider::FileKind::svg;
    case ImageFormat::gif:
      return strider::FileKind::gif;
    case ImageFormat::webp:
      return strider::FileKind::webp;
  }
  return strider::FileKind::other;
}
}  // namespace

int main(int argc, char** argv) {
#if defined(__GLIBC__)
  // libwebp's animation encoder allocates and frees frame-sized buffers for every frame, which
  // glibc hands back to the kernel and faults in afresh each time: half the CPU time of a WebP
  // preview (8.7 s against 4.2 s for 10 s of three takes). Keep freed memory in the process.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
  namespace render = strider::render;
  CLI::App app{
      "Draw BVH takes as a filmstrip of stick figures (one row per file, one column per time, "
      "ground grid, path on the floor, planted feet marked, or all in one row with --overlay; PNG "
      "or SVG), as an animation of them "
      "(side by side; GIF or WebP), or one joint's curves over time (--curves), or "
      "training and validation loss against epoch (--loss). The format is the output's "
      "extension.",
      "motion-render"};
  const std::string profiles = strider::cli::config_dir() + "/skeletons";
  std::vector<std::string> files, losses, colours;
  std::string output, view = "side", joint, fps, seconds;
  int times = 6, width = 0, height = 0, threads = 0;
  bool overlay = false, force = false;
  app.add_option("FILE", files, "BVH files ('-' reads stdin)");
  app.add_option("-o,--output", output,
                 "Picture to write: PATH.png or PATH.svg (a filmstrip), PATH.gif or PATH.webp (an "
                 "animation)")
      ->required()
      ->type_name("PATH")
      ->check(strider::cli::accepted_by(render::format_for_path));
  auto* times_option = app.add_option("--times", times,
                                      "Figures per file, at evenly spaced times over the longest "
                                      "take (default 6)")
                           ->type_name("N")
                           ->check(CLI::Range(1, 100));
  app.add_option("--colors", colours,
                 "Colours per file, comma-separated: #rrggbb or green, yellow, white, orange, "
                 "cyan, magenta, red, blue, grey (default green,yellow,white,...)")
      ->delimiter(',')
      ->type_name("COLOUR")
      ->check(strider::cli::accepted_by(render::parse_color));
  auto* view_option = app.add_option("--view", view,
                                     "side (looking along +X, +Z to the right), front (looking "
                                     "along -Z), top, or an azimuth in degrees (90 = side, "
                                     "180 = front); seen from 15 degrees above (default side)")
                          ->type_name("side|front|top|DEG")
                          ->check(strider::cli::accepted_by(render::parse_view));
  app.add_option("--width", width, "Picture width in pixels (default: from the content)")
      ->type_name("W")
      ->check(CLI::Range(16, 16384));
  app.add_option("--height", height,
                 "Picture height in pixels (default: from the content; an animation 480)")
      ->type_name("H")
      ->check(CLI::Range(16, 16384));
  auto* fps_option = app.add_option("--fps", fps,
                                    "Animation frames per second, above 0, at most 120 (50 for "
                                    "GIF) (default 30, or the fastest take's rate if lower)")
                         ->type_name("F")
                         ->check(strider::cli::accepted_by(render::parse_fps));
  auto* seconds_option =
      app.add_option("--seconds", seconds,
                     "Animation time range in seconds, A:B, A: or :B (default the whole of the "
                     "longest take)")
          ->type_name("A:B")
          ->check(strider::cli::accepted_by(render::parse_seconds));
  auto* overlay_option = app.add_flag(
      "--overlay", overlay,
      "All files in one panel (one row of a filmstrip), following the first file, instead of "
      "side by side");
  auto* threads_option = app.add_option("--threads", threads,
                                        "Animation: threads drawing frames (default one per core)")
                             ->type_name("N")
                             ->check(CLI::Range(1, 64));
  auto* curves_option = app.add_option("--curves", joint,
                                       "Instead of a filmstrip, chart JOINT's world position "
                                       "and rotation channels over time, one colour per file")
                            ->type_name("JOINT");
  auto* loss_option = app.add_option("--loss", losses,
                                     "Instead of BVH files, chart training and validation loss "
                                     "from these CSV files (as motion-train writes them)")
                          ->type_name("CSV");
  loss_option->excludes(curves_option);
  for (auto* filmstrip_only :
       {times_option, view_option, fps_option, seconds_option, overlay_option, threads_option})
    filmstrip_only->excludes(curves_option)->excludes(loss_option);
  app.add_flag("--force", force, "Write the picture even over an existing file of another kind");
  strider::cli::add_common(
      app,
      "motion-render ../shared/data/golden/dataset-2_walk_normal_013.bvh "
      "../shared/data/golden/dataset-2_walk_elderly_001.bvh -o strip.png --times 8\n  "
      "motion-render ../shared/data/golden/dataset-2_walk_normal_013.bvh -o walk.gif --fps 15");
  return strider::cli::run(app, argc, argv, [&] {
    if (!losses.empty() && !files.empty()) {
      strider::cli::print_error(
          "--loss reads CSV files; give no BVH FILE with it (see motion-render --help)");
      return strider::cli::kUsage;
    }
    if (losses.empty() && files.empty()) {
      strider::cli::print_error("FILE is required, or --loss CSV (see motion-render --help)");
      return strider::cli::kUsage;
    }
    if (std::count(files.begin(), files.end(), "-") > 1) {
      strider::cli::print_error("'-' (stdin) can be given only once");
      return strider::cli::kUsage;
    }
    const bool animation = render::is_animation(render::format_for_path(output));
    if (animation && (times_option->count() > 0 || !joint.empty() || !losses.empty())) {
      strider::cli::print_error("an animation (" + output +
                                ") plays BVH files: --times, --curves and --loss draw still "
                                "pictures (.png or .svg)");
      return strider::cli::kUsage;
    }
    if (!animation) {
      for (auto* animation_only : {fps_option, seconds_option, threads_option})
        if (animation_only->count() > 0) {
          strider::cli::print_error(animation_only->get_name() +
                                    " is for animations: write .gif or .webp");
          return strider::cli::kUsage;
        }
    }
    auto inputs = files;
    inputs.insert(inputs.end(), losses.begin(), losses.end());
    strider::check_output_path(output, inputs, output_kind(render::format_for_path(output)), force);
    std::vector<render::Rgb> palette;
    for (const auto& c : colours) palette.push_back(render::parse_color(c));
    try {
      if (!losses.empty()) {
        std::vector<render::LossCurve> curves;
        for (const auto& csv : losses) curves.push_back(render::read_loss_csv(csv));
        render::render_loss(curves, {palette, width, height, ""}, output);
        return strider::cli::kOk;
      }
      std::vector<render::Take> takes;
      for (const auto& file : files)
        takes.push_back({strider::cli::label_of(file), strider::motion::read_bvh_file(file)});
      if (!joint.empty()) {
        render::render_curves(takes, joint, {palette, width, height, profiles}, output);
        return strider::cli::kOk;
      }
      if (animation) {
        render::AnimationOptions options;
        options.fps = fps.empty() ? 0 : render::parse_fps(fps);
        if (!seconds.empty()) options.range = render::parse_seconds(seconds);
        options.view = render::parse_view(view);
        options.colors = palette;
        options.width = width;
        options.height = height;
        options.overlay = overlay;
        options.profiles_dir = profiles;
        options.threads = threads;
        for (const auto& warning : render::render_animation(takes, options, output))
          spdlog::warn("{}", warning);
        return strider::cli::kOk;
      }
      const render::FilmstripOptions options{
          times, render::parse_view(view), overlay, palette, width, height, profiles, {}};
      for (const auto& warning : render::render_filmstrip(takes, options, output))
        spdlog::warn("{}", warning);
      return strider::cli::kOk;
    } catch (const render::OptionError& e) {
      strider::cli::print_error(std::string(e.what()) + " (see motion-render --help)");
      return strider::cli::kUsage;
    }
  });
}
