// motion-eval: quality metrics as JSON, of a trained model on a clip set or of a BVH take
// (alone or against a reference take).
#include <iostream>

#include "cli.h"
#include "strider/motion/metrics.h"
#include "strider/motion/prep.h"
#include "strider/synth/classify.h"
#include "strider/synth/eval.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Measure motion quality as JSON. With --model and --clips: MPJPE (cm) of root-local joint "
      "positions for the autoencoder's reconstruction, the regressor (from the trajectory channels "
      "alone) and the mean pose, on the validation takes of a clip set. With a BVH take: foot "
      "skate "
      "and jerk, and with --reference also MPJPE, bone-length, root-path and heading errors.",
      "motion-eval"};
  std::string model, clips, take, reference, skeleton, reference_skeleton;
  std::vector<std::string> classify;
  std::string posture;
  bool all = false;
  app.add_option("TAKE", take, "BVH take to measure ('-' reads stdin)");
  app.add_option("--reference", reference, "Reference BVH take to compare TAKE with");
  app.add_option("--skeleton", skeleton,
                 "Skeleton profile NAME or FILE.json, or humanoid mapping FILE.json, of TAKE "
                 "(default: detected)");
  app.add_option("--reference-skeleton", reference_skeleton,
                 "Skeleton profile of the reference (default: detected)");
  app.add_option("--model", model, "Checkpoint written by motion-train");
  app.add_option("--clips", clips, "Clip set written by motion-prep");
  app.add_flag("--all,--all-takes", all,
               "With --model: evaluate every window of the clip set, not only the model's "
               "validation takes");
  app.add_option("--classify", classify,
                 "With --model: the style and content probabilities of each BVH take (JSON), from "
                 "the model's classifier");
  app.add_option("--posture", posture,
                 "With --classify: classify each take with its joint positions replaced by this "
                 "style's mean posture (the posture-only baseline)")
      ->needs("--classify");
  strider::cli::add_common(app, "motion-eval repaired.bvh --reference clean.bvh | jq .mpjpe_cm");
  return strider::cli::run(app, argc, argv, [&] {
    if (!classify.empty()) {
      if (model.empty() || !clips.empty() || !take.empty()) {
        strider::cli::print_error("--classify takes --model and BVH takes only");
        return strider::cli::kUsage;
      }
      std::cout << strider::synth::classify_files(model, classify, posture,
                                                  strider::cli::config_dir() + "/skeletons")
                       .dump(2)
                << '\n';
      return strider::cli::kOk;
    }
    if (take.empty() == (model.empty() && clips.empty()) || model.empty() != clips.empty()) {
      strider::cli::print_error(
          "give either TAKE [--reference REF] or --model and --clips (see motion-eval --help)");
      return strider::cli::kUsage;
    }
    if (!model.empty()) {
      const auto e = strider::synth::evaluate_model(model, clips,
                                                    strider::cli::config_dir() + "/skeletons", all);
      std::cout << strider::synth::to_json(e).dump(2) << '\n';
      return strider::cli::kOk;
    }
    const std::string profiles = strider::cli::config_dir() + "/skeletons";
    auto profile_of = [&](const strider::motion::BvhDocument& doc, const std::string& file,
                          const std::string& name) {
      return strider::motion::profile_for_doc(doc, file, {name, profiles});
    };
    const auto doc = strider::motion::read_bvh_file(take);
    const auto profile = profile_of(doc, take, skeleton);
    if (reference.empty()) {
      std::cout << to_json(strider::motion::motion_measures(doc, profile)).dump(2) << '\n';
      return strider::cli::kOk;
    }
    const auto ref = strider::motion::read_bvh_file(reference);
    const auto r = strider::motion::compare_motion(doc, profile, ref,
                                                   profile_of(ref, reference, reference_skeleton));
    std::cout << to_json(r).dump(2) << '\n';
    return strider::cli::kOk;
  });
}
