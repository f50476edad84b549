#include "strider/synth/eval_command.h"

#include "strider/common/fileio.h"
#include "strider/motion/metrics.h"
#include "strider/motion/profile.h"
#include "strider/synth/classify.h"
#include "strider/synth/eval.h"

namespace strider::synth {

namespace {

nlohmann::ordered_json measure_take(const EvalRequest& r) {
  const auto profile_of = [&](const motion::BvhDocument& doc, const std::string& file,
                              const std::string& name) {
    return motion::profile_for_doc(doc, file, {name, r.profiles_dir});
  };
  const auto doc = motion::read_bvh_file(r.take);
  const auto profile = profile_of(doc, r.take, r.skeleton);
  if (r.reference.empty()) return to_json(motion::motion_measures(doc, profile));
  const auto ref = motion::read_bvh_file(r.reference);
  return to_json(motion::compare_motion(doc, profile, ref,
                                        profile_of(ref, r.reference, r.reference_skeleton)));
}

}  // namespace

nlohmann::ordered_json eval_command(const EvalRequest& r) {
  if (!r.classify.empty()) {
    if (r.model.empty() || !r.clips.empty() || !r.take.empty())
      throw UsageError("--classify takes --model and BVH takes only");
    return classify_files(r.model, r.classify, r.posture, r.profiles_dir);
  }
  if (r.take.empty() == (r.model.empty() && r.clips.empty()) || r.model.empty() != r.clips.empty())
    throw UsageError(
        "give either TAKE [--reference REF] or --model and --clips (see motion-eval --help)");
  if (!r.model.empty())
    return to_json(evaluate_model(r.model, r.clips, r.profiles_dir, r.all_takes));
  return measure_take(r);
}

}  // namespace strider::synth
