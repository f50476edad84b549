# strider_synth: the layer that joins motion and networks (training, the model file, repair,
# synthesis, path specs and the gait model). The only target that uses both strider_motion and
# strider_nn.
add_library(strider_synth src/train.cpp src/eval.cpp src/gait.cpp src/model.cpp src/model_check.cpp src/constraints.cpp src/hidden.cpp src/repair.cpp src/synth.cpp src/bench_synth.cpp src/path.cpp src/classify.cpp)
target_include_directories(strider_synth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(strider_synth PUBLIC strider_motion strider_nn PRIVATE Eigen3::Eigen strider_parallel strider_warnings)
target_compile_options(strider_synth PRIVATE -Wno-maybe-uninitialized)
find_package(OpenMP REQUIRED)
target_link_libraries(strider_synth PRIVATE OpenMP::OpenMP_CXX)
