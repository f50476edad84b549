#pragma once
// The committed default model and the Bandai profile, shared by the synthesis-layer tests.
#include <string>

#include "strider/synth/model.h"

namespace strider::test {

inline const std::string kSourceDir = STRIDER_SOURCE_DIR;
inline const std::string kConfigsDir = kSourceDir + "/configs";

// Loaded once per test run.
inline const synth::Model& default_model() {
  static auto model = synth::load_model(kSourceDir + "/samples/models/bandai-locomotion.ckpt",
                                        kConfigsDir + "/skeletons");
  return *model;
}

// One workspace for the tests to run the default model's networks through.
inline synth::Workspace& default_workspace() {
  static synth::Workspace ws(default_model());
  return ws;
}

inline motion::SkeletonProfile bandai_profile() {
  return motion::load_profile(kConfigsDir + "/skeletons/bandai.json");
}

}  // namespace strider::test
