// bvh-edit: trim, resample, mirror and rescale a BVH file.
#include "cli.h"
#include "strider/motion/edit_command.h"
#include "strider/motion/humanoid.h"

int main(int argc, char** argv) {
  namespace motion = strider::motion;
  using strider::cli::accepted_by, strider::cli::number_in;
  CLI::App app{
      "Edit a BVH file: trim (in source frames), then resample, mirror, rescale, turn to another "
      "up axis and unit, corrupt. With no option the file is rewritten unchanged in meaning.",
      "bvh-edit"};
  motion::EditRequest r;
  motion::Corruption corruption;
  app.add_option("IN", r.input, "Input BVH ('-' reads stdin)")->required();
  app.add_option("-o,--output", r.output, "Output BVH ('-' writes stdout)")->required();
  app.add_option("--frames", r.frames,
                 "Keep frames A:B of the input (zero-based, B excluded; negative counts from the "
                 "end)")
      ->check(accepted_by(motion::check_frame_range_form).description("A:B"));
  app.add_option("--fps", r.fps, "Resample to this frame rate")->check(number_in(1e-3, 1000));
  app.add_flag("--mirror", r.mirror, "Mirror left/right (x -> -x, Left/Right joints swapped)");
  app.add_option("--scale", r.scale, "Multiply all lengths by this factor")
      ->check(number_in(1e-9, 1e9));
  app.add_option("--up", r.up,
                 "Turn the take so that this axis is up (y, z, x, -y, ...), from the up axis the "
                 "humanoid mapping finds")
      ->check(accepted_by(motion::signed_axis_from_string).description("AXIS"));
  app.add_option("--units", r.units,
                 "Convert lengths to this unit (m, cm, mm, in, ft, cmu), from the unit the "
                 "humanoid mapping finds")
      ->check(CLI::IsMember({"m", "cm", "mm", "in", "ft", "cmu"}));
  auto* seed =
      app.add_option("--corrupt", corruption.seed,
                     "Corrupt the motion with this seed, last (the repair benchmark): Gaussian "
                     "noise of --noise degrees on every rotation channel of every non-root joint "
                     "in every frame, then in a --spikes share of the frames one random non-root "
                     "joint gets +-spike degrees on each of its rotation channels; position "
                     "channels untouched")
          ->check(strider::cli::unsigned_integer());
  app.add_option("--noise", corruption.noise_degrees, "With --corrupt: noise sigma in degrees")
      ->check(number_in(0, 1e6))
      ->capture_default_str()
      ->needs(seed);
  app.add_option("--spikes", corruption.spike_share, "With --corrupt: share of frames with a spike")
      ->check(number_in(0, 1))
      ->capture_default_str()
      ->needs(seed);
  app.add_option("--spike-degrees", corruption.spike_degrees,
                 "With --corrupt: size of a spike in degrees")
      ->check(number_in(0, 1e6))
      ->capture_default_str()
      ->needs(seed);
  app.add_flag("--corrupt-root", corruption.root,
               "With --corrupt: corrupt the root joint's rotation channels too")
      ->needs(seed);
  app.add_flag("--force", r.force, "Write the output even over an existing file of another kind");
  strider::cli::add_common(app,
                           "bvh-edit walk.bvh --frames 0:120 --fps 60 --mirror -o - | bvh-info -\n"
                           "  bvh-edit walk.bvh --mirror -o mirrored.bvh && motion-view walk.bvh "
                           "mirrored.bvh -o view.html   # watch them in a browser");
  return strider::cli::run(app, argc, argv, [&] {
    if (*seed) r.corruption = corruption;
    motion::edit_file(r);
    return strider::cli::kOk;
  });
}
