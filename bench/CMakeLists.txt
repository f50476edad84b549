# strider_bench: the measurements behind motion-bench (parsing and FK, the networks beside the
# PyTorch peer, the seed's Table 2). Only motion-bench links it, so no production library carries
# benchmark code.
find_package(OpenMP REQUIRED)
add_library(strider_bench src/bvh.cpp src/nn.cpp src/synth.cpp src/command.cpp)
target_include_directories(strider_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(strider_bench PUBLIC strider_synth strider_nn strider_motion
  nlohmann_json::nlohmann_json PRIVATE Eigen3::Eigen OpenMP::OpenMP_CXX strider_parallel strider_warnings)
# GCC 12 reports false maybe-uninitialized warnings inside its own AVX-512 intrinsics as
# instantiated by Eigen's products.
target_compile_options(strider_bench PRIVATE -Wno-maybe-uninitialized)
