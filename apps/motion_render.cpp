// motion-render: pictures of BVH takes (a filmstrip of stick figures, or one joint's curves over
// time) and of training runs (loss against epoch), as PNG or SVG.
#include <algorithm>

#include <spdlog/spdlog.h>

#include "cli.h"
#include "strider/common/fileio.h"
#include "strider/render/render.h"

namespace {

// A CLI11 check that accepts what `parse` accepts and reports its message otherwise, so that a
// bad value is a usage error (exit code 2) with the library's own words.
template <class Parse>
CLI::Validator accepted_by(Parse parse) {
  return CLI::Validator(
      [parse](std::string& value) {
        try {
          parse(value);
          return std::string();
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
      },
      "");
}

std::string label_of(const std::string& file) {
  return file == "-" ? "<stdin>" : file.substr(file.find_last_of('/') + 1);
}

}  // namespace

int main(int argc, char** argv) {
  namespace render = strider::render;
  CLI::App app{
      "Draw BVH takes as a filmstrip of stick figures (one row per file, one column per time, "
      "ground "
      "grid, path on the floor, planted feet marked), or one joint's curves over time (--curves), "
      "or "
      "training and validation loss against epoch (--loss). PNG or SVG, by the output's extension.",
      "motion-render"};
  const std::string profiles = strider::cli::config_dir() + "/skeletons";
  std::vector<std::string> files, losses, colours;
  std::string output, view = "side", joint;
  int times = 6, width = 0, height = 0;
  bool force = false;
  app.add_option("FILE", files, "BVH files ('-' reads stdin)");
  app.add_option("-o,--output", output, "Picture to write, PATH.png or PATH.svg")
      ->required()
      ->type_name("PATH")
      ->check(accepted_by(render::format_for_path));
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
      ->check(accepted_by(render::parse_color));
  auto* view_option = app.add_option("--view", view,
                                     "side (looking along +X, +Z to the right), front (looking "
                                     "along -Z), top, or an azimuth in degrees (90 = side, "
                                     "180 = front); seen from 15 degrees above (default side)")
                          ->type_name("side|front|top|DEG")
                          ->check(accepted_by(render::parse_view));
  app.add_option("--width", width, "Picture width in pixels (default: from the content)")
      ->type_name("W")
      ->check(CLI::Range(16, 16384));
  app.add_option("--height", height, "Picture height in pixels (default: from the content)")
      ->type_name("H")
      ->check(CLI::Range(16, 16384));
  auto* curves_option = app.add_option("--curves", joint,
                                       "Instead of a filmstrip, chart JOINT's world position "
                                       "and rotation channels over time, one colour per file")
                            ->type_name("JOINT");
  auto* loss_option = app.add_option("--loss", losses,
                                     "Instead of BVH files, chart training and validation loss "
                                     "from these CSV files (as motion-train writes them)")
                          ->type_name("CSV");
  loss_option->excludes(curves_option);
  for (auto* filmstrip_only : {times_option, view_option})
    filmstrip_only->excludes(curves_option)->excludes(loss_option);
  app.add_flag("--force", force, "Write the picture even over an existing file of another kind");
  strider::cli::add_common(
      app,
      "motion-render ../shared/data/golden/dataset-2_walk_normal_013.bvh "
      "../shared/data/golden/dataset-2_walk_elderly_001.bvh -o strip.png --times 8");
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
    auto inputs = files;
    inputs.insert(inputs.end(), losses.begin(), losses.end());
    strider::check_output_path(output, inputs,
                               render::format_for_path(output) == render::ImageFormat::svg
                                   ? strider::FileKind::svg
                                   : strider::FileKind::png,
                               force);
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
        takes.push_back({label_of(file), strider::motion::read_bvh_file(file)});
      if (!joint.empty()) {
        render::render_curves(takes, joint, {palette, width, height, profiles}, output);
        return strider::cli::kOk;
      }
      const render::FilmstripOptions options{
          times, render::parse_view(view), palette, width, height, profiles, {}};
      for (const auto& warning : render::render_filmstrip(takes, options, output))
        spdlog::warn("{}", warning);
      return strider::cli::kOk;
    } catch (const render::OptionError& e) {
      strider::cli::print_error(std::string(e.what()) + " (see motion-render --help)");
      return strider::cli::kUsage;
    }
  });
}
