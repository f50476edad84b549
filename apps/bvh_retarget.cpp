// bvh-retarget: one take's motion on another humanoid skeleton.
#include "cli.h"
#include "strider/common/fileio.h"
#include "strider/motion/retarget.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Retarget a BVH take onto another humanoid skeleton: the output has TARGET's hierarchy, "
      "offsets, names, channel layout, unit and up axis and IN's motion. Both skeletons are "
      "mapped automatically (bvh-info --json prints the mappings); --source-map and "
      "--target-map give mappings instead.",
      "bvh-retarget"};
  std::string input, target, output, source_map, target_map;
  app.add_option("IN", input, "Input BVH take ('-' reads stdin)")->required();
  app.add_option("--to", target, "BVH file whose skeleton the output uses")->required();
  app.add_option("-o,--output", output, "Output BVH ('-' writes stdout)")->required();
  app.add_option("--source-map", source_map,
                 "Humanoid mapping of IN (the \"humanoid\" object of bvh-info --json)");
  app.add_option("--target-map", target_map, "Humanoid mapping of the target");
  bool force = false;
  app.add_flag("--force", force, "Write the output even over an existing file of another kind");
  strider::cli::add_common(app,
                           "bvh-retarget walk.bvh --to character.bvh -o character-walk.bvh\n"
                           "  motion-view walk.bvh character-walk.bvh -o view.html   # watch both");
  return strider::cli::run(app, argc, argv, [&] {
    // Checked before any work: the output is none of the inputs and no file of another kind.
    strider::check_output_path(output, {input, target, source_map, target_map},
                               strider::FileKind::bvh, force);
    const auto source = strider::motion::read_bvh_file(input);
    const auto skeleton = strider::motion::read_bvh_file(target);
    auto map = [](const std::string& path) -> std::optional<nlohmann::json> {
      if (path.empty()) return std::nullopt;
      return strider::read_json_object(path, "the humanoid mapping");
    };
    const auto r = strider::motion::retarget(
        source, source_map.empty() ? (input == "-" ? "<stdin>" : input) : source_map, skeleton,
        target_map.empty() ? target : target_map, map(source_map), map(target_map));
    strider::motion::write_bvh_file(r.motion, output);
    return strider::cli::kOk;
  });
}
