// motion-view: one self-contained HTML page that plays BVH takes in a browser (three.js, offline).
#include <spdlog/spdlog.h>

#include "cli.h"
#include "strider/common/fileio.h"
#include "strider/render/command.h"
#include "strider/view/view.h"

int main(int argc, char** argv) {
  namespace view = strider::view;
  namespace render = strider::render;
  CLI::App app{
      "Write one self-contained HTML page that plays BVH takes in a browser, offline: play, "
      "pause, scrub, speed, loop, arrow keys step frames; orbit and zoom a camera that follows "
      "the figures; one colour per take with a show/hide box; hover a joint for its name, world "
      "position (m) and channels; planted feet, root paths and the ground grid drawn.",
      "motion-view"};
  std::vector<std::string> files, colours;
  std::string output, title;
  bool force = false;
  app.add_option("FILE", files, "BVH files ('-' reads stdin)")->required();
  app.add_option("-o,--output", output, "Page to write, PATH.html")
      ->required()
      ->type_name("PATH")
      ->check(strider::cli::accepted_by(view::check_output_path));
  app.add_option("--colors", colours,
                 "Colours per file, comma-separated: #rrggbb or green, yellow, white, orange, "
                 "cyan, magenta, red, blue, grey (default green,yellow,white,...)")
      ->delimiter(',')
      ->type_name("COLOUR")
      ->check(strider::cli::accepted_by(render::parse_color));
  app.add_option("--title", title, "The page title (default: the file names)");
  app.add_flag("--force", force, "Write the page even over an existing file of another kind");
  strider::cli::add_common(app,
                           "motion-view ../shared/data/golden/dataset-2_walk_elderly_001.bvh "
                           "../shared/data/golden/cmu_131_01.bvh -o view.html");
  return strider::cli::run(app, argc, argv, [&] {
    render::check_one_stdin(files);
    // Before any work: not one of the takes, a writable directory, no file of another kind.
    strider::check_output_path(output, files, strider::FileKind::other, force);
    view::ViewOptions options;
    options.profiles_dir = strider::cli::config_dir() + "/skeletons";
    options.title = title;
    for (const auto& c : colours) options.colors.push_back(render::parse_color(c));
    for (const auto& warning : view::write_view(render::read_takes(files), options, output))
      spdlog::warn("{}", warning);
    spdlog::info("wrote {}", output);
    return strider::cli::kOk;
  });
}
