// motion-eval: quality metrics as JSON, of a trained model on a clip set or of a BVH take
// (alone or against a reference take).
#include <iostream>

#include "cli.h"
#include "strider/synth/eval_command.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Measure motion quality as JSON. With --model and --clips: MPJPE (cm) of root-local joint "
      "positions for the autoencoder's reconstruction, the regressor (from the trajectory channels "
      "alone) and the mean pose, on the validation takes of a clip set. With a BVH take: foot "
      "skate and jerk, and with --reference also MPJPE, bone-length, root-path and heading errors.",
      "motion-eval"};
  strider::synth::EvalRequest r;
  r.profiles_dir = strider::cli::config_dir() + "/skeletons";
  app.add_option("TAKE", r.take, "BVH take to measure ('-' reads stdin)");
  app.add_option("--reference", r.reference, "Reference BVH take to compare TAKE with");
  app.add_option("--skeleton", r.skeleton,
                 "Skeleton profile NAME or FILE.json, or humanoid mapping FILE.json, of TAKE "
                 "(default: detected)");
  app.add_option("--reference-skeleton", r.reference_skeleton,
                 "Skeleton profile of the reference (default: detected)");
  app.add_option("--model", r.model, "Checkpoint written by motion-train");
  app.add_option("--clips", r.clips, "Clip set written by motion-prep");
  app.add_flag("--all,--all-takes", r.all_takes,
               "With --model: evaluate every window of the clip set, not only the model's "
               "validation takes");
  app.add_option("--classify", r.classify,
                 "With --model: the style and content probabilities of each BVH take (JSON), from "
                 "the model's classifier");
  app.add_option("--posture", r.posture,
                 "With --classify: classify each take with its joint positions replaced by this "
                 "style's mean posture (the posture-only baseline)")
      ->needs("--classify");
  strider::cli::add_common(app, "motion-eval repaired.bvh --reference clean.bvh | jq .mpjpe_cm");
  return strider::cli::run(app, argc, argv, [&] {
    std::cout << strider::json_text(strider::synth::eval_command(r), 2) << '\n';
    return strider::cli::kOk;
  });
}
