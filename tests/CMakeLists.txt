find_package(Catch2 2 REQUIRED)
include(Catch)

# Data-driven tests read STRIDER_DATA; these defaults come from the configure step.
set(STRIDER_TEST_ENV "STRIDER_DATA=${STRIDER_DATA}")

add_executable(strider_motion_tests
  motion/main.cpp
  motion/test_rotation.cpp
  motion/test_kinematics.cpp
  motion/test_bvh_roundtrip.cpp
  motion/test_bvh_malformed.cpp
  motion/test_edit.cpp
  motion/test_info.cpp
  motion/test_features.cpp
  motion/test_profile.cpp
  motion/test_dataset.cpp
  motion/test_prep.cpp
  motion/test_ik.cpp
  motion/test_metrics.cpp
  motion/test_humanoid.cpp
  motion/test_retarget.cpp
)
target_link_libraries(strider_motion_tests PRIVATE strider_motion Catch2::Catch2 strider_warnings)
target_compile_definitions(strider_motion_tests PRIVATE STRIDER_DEFAULT_DATA="${STRIDER_DATA}"
  STRIDER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
catch_discover_tests(strider_motion_tests EXTRA_ARGS --warn NoTests PROPERTIES ENVIRONMENT "${STRIDER_TEST_ENV}")

add_executable(strider_nn_tests
  motion/main.cpp
  nn/test_layers.cpp
  nn/test_loss_adam.cpp
  nn/test_modules.cpp
  nn/test_checkpoint.cpp
)
target_include_directories(strider_nn_tests PRIVATE ${CMAKE_SOURCE_DIR}/common/include)
target_link_libraries(strider_nn_tests PRIVATE strider_nn strider_common Catch2::Catch2 strider_warnings)
target_compile_definitions(strider_nn_tests PRIVATE
  STRIDER_GOLDEN_CHECKPOINT="${CMAKE_CURRENT_SOURCE_DIR}/nn/golden/format1.ckpt")
target_compile_options(strider_nn_tests PRIVATE -Wno-maybe-uninitialized)
catch_discover_tests(strider_nn_tests EXTRA_ARGS --warn NoTests)

add_executable(strider_synth_tests motion/main.cpp synth/test_skeletons.cpp synth/test_train.cpp synth/test_gait.cpp synth/test_constraints.cpp
  synth/test_repair.cpp synth/test_path.cpp synth/test_synth.cpp synth/test_settings.cpp)
target_link_libraries(strider_synth_tests PRIVATE strider_synth Catch2::Catch2 strider_warnings)
target_compile_definitions(strider_synth_tests PRIVATE STRIDER_DEFAULT_DATA="${STRIDER_DATA}"
  STRIDER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_compile_options(strider_synth_tests PRIVATE -Wno-maybe-uninitialized)
catch_discover_tests(strider_synth_tests EXTRA_ARGS --warn NoTests PROPERTIES ENVIRONMENT "${STRIDER_TEST_ENV}")

add_executable(strider_render_tests motion/main.cpp render/test_render.cpp render/test_animation.cpp)
# cairo, giflib and libwebp's demuxer directly too: the tests decode the written pictures.
find_package(PkgConfig REQUIRED)
pkg_check_modules(webpdemux REQUIRED IMPORTED_TARGET libwebpdemux)
find_package(GIF 5 REQUIRED)
target_link_libraries(strider_render_tests PRIVATE strider_render PkgConfig::cairo GIF::GIF
  PkgConfig::webpdemux Catch2::Catch2 strider_warnings)
target_compile_definitions(strider_render_tests PRIVATE STRIDER_DEFAULT_DATA="${STRIDER_DATA}"
  STRIDER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# The prefix lets `ctest -R render` pick these with the motion-render CLI tests.
catch_discover_tests(strider_render_tests EXTRA_ARGS --warn NoTests TEST_PREFIX "render." PROPERTIES ENVIRONMENT "${STRIDER_TEST_ENV}")

add_subdirectory(cli)
add_subdirectory(view)
add_subdirectory(hostile)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/blender/CMakeLists.txt)
  add_subdirectory(blender)
endif()

# Data-parallel training and preparation under mpirun (built with STRIDER_MPI only).
if(STRIDER_MPI)
  add_executable(strider_mpi_tests motion/main.cpp mpi/test_mpi.cpp)
  target_link_libraries(strider_mpi_tests PRIVATE strider_nn strider_common Catch2::Catch2
    strider_warnings)
  target_compile_definitions(strider_mpi_tests PRIVATE STRIDER_DEFAULT_DATA="${STRIDER_DATA}"
    STRIDER_MPIEXEC="${MPIEXEC_EXECUTABLE}" STRIDER_MOTION_TRAIN="$<TARGET_FILE:motion-train>"
    STRIDER_MOTION_PREP="$<TARGET_FILE:motion-prep>")
  # GCC 12 reports false -Wrestrict overlaps inside std::string concatenation (GCC bug 105329).
  target_compile_options(strider_mpi_tests PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
  add_dependencies(strider_mpi_tests motion-train motion-prep)
  catch_discover_tests(strider_mpi_tests EXTRA_ARGS --warn NoTests TEST_PREFIX "mpi." PROPERTIES ENVIRONMENT
    "${STRIDER_TEST_ENV}" RUN_SERIAL TRUE)
endif()
