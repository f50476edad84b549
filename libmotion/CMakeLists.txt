add_library(strider_motion
  src/rotation.cpp
  src/bvh.cpp
  src/bvh_parse.cpp
  src/plausible.cpp
  src/kinematics.cpp
  src/edit.cpp
  src/info.cpp
  src/features.cpp
  src/profile.cpp
  src/augment.cpp
  src/dataset.cpp
  src/prep.cpp
  src/prep_export.cpp
  src/metrics.cpp
  src/ik.cpp
  src/humanoid.cpp
  src/humanoid_names.cpp
  src/humanoid_chains.cpp
  src/retarget.cpp
  src/robust.cpp
  src/constraints.cpp
  src/gait.cpp
  src/path.cpp
  src/edit_command.cpp
)
target_include_directories(strider_motion PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(OpenMP REQUIRED)
target_link_libraries(strider_motion PUBLIC nlohmann_json::nlohmann_json strider_common PRIVATE OpenMP::OpenMP_CXX Eigen3::Eigen strider_warnings)
