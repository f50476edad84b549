// motion-prep: BVH takes -> clips.bin (240-frame windows of features, labels, statistics).
#include <cstdio>

#include "cli.h"
#include "strider/synth/prep_command.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Prepare BVH takes for training: resample, features, contacts, windows (and mirrored "
      "windows), labels from file names, normalisation statistics.",
      "motion-prep"};
  strider::synth::PrepRequest r;
  r.profiles_dir = strider::cli::config_dir() + "/skeletons";
  app.add_option("INPUT", r.inputs,
                 "BVH files or directories (searched recursively); with --merge, the shards");
  app.add_option("-o,--output", r.output, "Clip set to write (clips.bin)");
  strider::cli::LayeredSettings settings(app, strider::motion::prep_settings(),
                                         "Prep settings (defaults: configs/prep.json)");
  app.add_option("--skeleton", r.skeleton,
                 "Skeleton profile NAME (configs/skeletons/NAME.json), profile FILE.json, or a "
                 "humanoid mapping FILE.json (bvh-info --json's \"humanoid\") for every take "
                 "(default: each take's own, detected)");
  auto* export_bvh = app.add_option("--export-bvh", r.export_dir,
                                    "Also write every window as a BVH into this directory");
  app.add_flag("--stats", r.stats, "Print per-channel statistics and contact shares");
  app.add_flag("--json", r.json,
               "Print a JSON summary (takes, windows, padding share, profile, output) on stdout");
  app.add_option("--shard", r.shard,
                 "Prepare only shard K of N of the takes (in file-name order), for --merge")
      ->type_name("K/N")
      ->check(strider::cli::accepted_by(strider::motion::parse_shard));
  app.add_flag("--merge", r.merge,
               "Merge the shards given as INPUT into the clip set of all their takes (the same "
               "file as one run over all of them)")
      ->excludes("--shard");
  app.add_flag("--force", r.force, "Write the output even over an existing file of another kind");
  strider::cli::add_common(app,
                           "motion-prep -o clips.bin ../shared/data/bandai-locomotion --stats  "
                           "(in N processes: mpirun -np N motion-prep ...)");
  return strider::cli::run(app, argc, argv, [&] {
    r.config = settings.resolve();
    if (settings.print_config(r.config)) return strider::cli::kOk;
    r.config_path = settings.config_path();
    r.export_bvh = export_bvh->count() > 0;
    std::fputs(strider::synth::prep_command(r).c_str(), stdout);
    return strider::cli::kOk;
  });
}
