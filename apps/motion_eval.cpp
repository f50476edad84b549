// motion-eval: quality metrics of a trained model on a clip set, as JSON.
#include <iostream>

#include "cli.h"
#include "strider/synth/eval.h"

int main(int argc, char** argv) {
  CLI::App app{"Measure a trained model: MPJPE (cm) of root-local joint positions for the autoencoder's "
               "reconstruction, the regressor (from the trajectory channels alone) and the mean pose, on the "
               "validation takes of a clip set.", "motion-eval"};
  std::string model, clips;
  bool all = false;
  app.add_option("--model", model, "Checkpoint written by motion-train")->required();
  app.add_option("--clips", clips, "Clip set written by motion-prep")->required();
  app.add_flag("--all-takes", all, "Evaluate every take, not only the model's validation takes");
  strider::cli::add_common(app, "motion-eval --model samples/models/bandai-locomotion.ckpt --clips runs/bandai-locomotion.clips.bin");
  return strider::cli::run(app, argc, argv, [&] {
    std::cout << strider::synth::evaluate_model(model, clips, all).dump(2) << '\n';
    return strider::cli::kOk;
  });
}
