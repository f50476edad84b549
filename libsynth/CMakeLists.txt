# strider_synth: the layer that joins motion and networks. runtime/ is what a finished model needs
# to repair, synthesise and classify (the model file, the hidden-unit optimisation, the
# pipelines); offline/ is what makes and measures a model (the training loop, the finishing
# stages that add the style bank, gait model and classifier, the evaluation). The only target that
# uses both strider_motion and strider_nn.
add_library(strider_synth
  src/runtime/model.cpp
  src/runtime/model_check.cpp
  src/runtime/hidden.cpp
  src/runtime/repair.cpp
  src/runtime/synth.cpp
  src/runtime/synth_files.cpp
  src/runtime/classify.cpp
  src/runtime/synth_command.cpp
  src/runtime/repair_command.cpp
  src/offline/train.cpp
  src/offline/eval.cpp
  src/offline/train_command.cpp
  src/offline/prep_command.cpp
  src/offline/eval_command.cpp
  src/offline/finish.cpp
  src/offline/classifier_train.cpp
  src/train_config.cpp
)
target_include_directories(strider_synth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(strider_synth PUBLIC strider_motion strider_nn PRIVATE Eigen3::Eigen strider_parallel strider_warnings)
# The *_command.cpp files, the tools' work after parsing, log as the tools do.
target_link_libraries(strider_synth PRIVATE spdlog::spdlog)
target_compile_options(strider_synth PRIVATE -Wno-maybe-uninitialized)
find_package(OpenMP REQUIRED)
target_link_libraries(strider_synth PRIVATE OpenMP::OpenMP_CXX)
