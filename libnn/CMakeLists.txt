# strider_nn: tensors, layers, losses, Adam, checkpoints and the two networks. Knows nothing
# about motion.
find_package(OpenMP REQUIRED)
add_library(strider_nn
  src/layers.cpp
  src/loss.cpp
  src/adam.cpp
  src/checkpoint.cpp
  src/modules.cpp
)
target_include_directories(strider_nn PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(strider_nn
  PUBLIC nlohmann_json::nlohmann_json strider_common
  PRIVATE Eigen3::Eigen OpenMP::OpenMP_CXX strider_warnings)
# GCC 12 reports false maybe-uninitialized warnings inside its own AVX-512 intrinsics as
# instantiated by Eigen's products.
target_compile_options(strider_nn PRIVATE -Wno-maybe-uninitialized)
