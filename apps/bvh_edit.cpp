// bvh-edit: trim, resample, mirror and rescale a BVH file.
#include "cli.h"
#include "strider/common/fileio.h"
#include "strider/motion/edit.h"
#include "strider/motion/humanoid.h"
#include "strider/motion/info.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Edit a BVH file: trim (in source frames), then resample, mirror, rescale, turn to another "
      "up "
      "axis and unit, corrupt. With no option the file is rewritten unchanged in meaning.",
      "bvh-edit"};
  std::string input, output, frames, up, units;
  double fps = 0, scale = 0;
  bool mirror = false, force = false;
  strider::motion::Corruption corruption;
  app.add_option("IN", input, "Input BVH ('-' reads stdin)")->required();
  app.add_option("-o,--output", output, "Output BVH ('-' writes stdout)")->required();
  app.add_option("--frames", frames,
                 "Keep frames A:B of the input (zero-based, B excluded; "
                 "negative counts from the end)")
      ->check(CLI::Validator(
          [](std::string& v) {
            const auto colon = v.find(':');
            const bool ok = colon != std::string::npos &&
                            v.find_first_not_of("-0123456789:") == std::string::npos &&
                            v.find(':', colon + 1) == std::string::npos;
            return ok ? std::string()
                      : "'" + v + "' is not of the form A:B (e.g. 0:120, 30:, -60:)";
          },
          "A:B"));
  app.add_option("--fps", fps, "Resample to this frame rate")
      ->check(strider::cli::number_in(1e-3, 1000));
  app.add_flag("--mirror", mirror, "Mirror left/right (x -> -x, Left/Right joints swapped)");
  app.add_option("--scale", scale, "Multiply all lengths by this factor")
      ->check(strider::cli::number_in(1e-9, 1e9));
  app.add_option("--up", up,
                 "Turn the take so that this axis is up (y, z, x, -y, ...), from the up axis "
                 "the humanoid mapping finds")
      ->check(CLI::Validator(
          [](std::string& v) {
            try {
              strider::motion::signed_axis_from_string(v);
              return std::string();
            } catch (const std::invalid_argument& e) {
              return std::string(e.what());
            }
          },
          "AXIS"));
  app.add_option("--units", units,
                 "Convert lengths to this unit (m, cm, mm, in, ft, cmu), from the unit the "
                 "humanoid mapping finds")
      ->check(CLI::IsMember({"m", "cm", "mm", "in", "ft", "cmu"}));
  auto* seed =
      app.add_option(
             "--corrupt", corruption.seed,
             "Corrupt the motion with this seed, last (the repair benchmark): Gaussian noise of "
             "--noise degrees on every rotation channel of every non-root joint in every frame, "
             "then "
             "in a --spikes share of the frames one random non-root joint gets +-spike degrees on "
             "each of its rotation channels; position channels untouched")
          ->check(strider::cli::unsigned_integer());
  app.add_option("--noise", corruption.noise_degrees, "With --corrupt: noise sigma in degrees")
      ->check(strider::cli::number_in(0, 1e6))
      ->capture_default_str()
      ->needs(seed);
  app.add_option("--spikes", corruption.spike_share, "With --corrupt: share of frames with a spike")
      ->check(strider::cli::number_in(0, 1))
      ->capture_default_str()
      ->needs(seed);
  app.add_option("--spike-degrees", corruption.spike_degrees,
                 "With --corrupt: size of a spike in degrees")
      ->check(strider::cli::number_in(0, 1e6))
      ->capture_default_str()
      ->needs(seed);
  app.add_flag("--corrupt-root", corruption.root,
               "With --corrupt: corrupt the root joint's rotation channels too")
      ->needs(seed);
  app.add_flag("--force", force, "Write the output even over an existing file of another kind");
  strider::cli::add_common(app,
                           "bvh-edit walk.bvh --frames 0:120 --fps 60 --mirror -o - | bvh-info -\n"
                           "  bvh-edit walk.bvh --mirror -o mirrored.bvh && motion-view walk.bvh "
                           "mirrored.bvh -o view.html   # watch them in a browser");
  return strider::cli::run(app, argc, argv, [&] {
    strider::check_output_path(output, {input}, strider::FileKind::bvh, force);
    strider::motion::BvhDocument doc = strider::motion::read_bvh_file(input);
    const std::string name = strider::input_name(input);
    try {
      if (!frames.empty()) {
        const auto r = strider::motion::parse_frame_range(frames, doc.frame_count);
        doc = strider::motion::trim(doc, r.begin, r.end);
      }
      if (fps > 0) doc = strider::motion::resample(doc, fps);
      if (mirror) doc = strider::motion::mirror(doc);
      if (scale > 0) strider::motion::scale_lengths(doc, scale);
      if (!up.empty() || !units.empty())
        doc = strider::motion::convert_up_and_units(
            doc, name,
            up.empty() ? std::nullopt : std::optional(strider::motion::signed_axis_from_string(up)),
            units.empty() ? std::nullopt
                          : std::optional(strider::motion::length_unit_named(units)->metres));
      if (*seed) doc = strider::motion::corrupt(doc, corruption);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(name + ": " + e.what());
    }
    strider::motion::write_bvh_file(doc, output);
    return strider::cli::kOk;
  });
}
