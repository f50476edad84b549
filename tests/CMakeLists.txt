# The suites follow the libraries: common/, motion/, nn/, synth/, render/, view/; support/ holds
# what they share (Catch2's main, where the data is, the default model, the skeleton variants,
# the picture helpers), included as "support/NAME.h".
find_package(Catch2 2 REQUIRED)
include(Catch)

# Data-driven tests read STRIDER_DATA; these defaults come from the configure step.
set(STRIDER_TEST_ENV "STRIDER_DATA=${STRIDER_DATA}")

# Catch2's main, compiled once for every suite, and what the suites' sources need to find
# support/ and the data.
add_library(strider_test_main STATIC support/main.cpp)
target_link_libraries(strider_test_main PUBLIC Catch2::Catch2)
add_library(strider_test_support INTERFACE)
target_include_directories(strider_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(strider_test_support INTERFACE STRIDER_DEFAULT_DATA="${STRIDER_DATA}"
  STRIDER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(strider_test_support INTERFACE strider_test_main Catch2::Catch2
  strider_warnings)

# common/: file I/O, settings, random numbers, timing; links nothing above strider_common.
add_executable(strider_common_tests
  common/test_fileio.cpp
  common/test_settings.cpp
  common/test_random.cpp
  common/test_timing.cpp
)
target_link_libraries(strider_common_tests PRIVATE strider_common strider_test_support)
catch_discover_tests(strider_common_tests EXTRA_ARGS --warn NoTests TEST_PREFIX "common.")

add_executable(strider_motion_tests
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
  motion/test_robust.cpp
)
target_link_libraries(strider_motion_tests PRIVATE strider_motion strider_test_support)
catch_discover_tests(strider_motion_tests EXTRA_ARGS --warn NoTests PROPERTIES ENVIRONMENT "${STRIDER_TEST_ENV}")

add_executable(strider_nn_tests
  nn/test_layers.cpp
  nn/test_loss_adam.cpp
  nn/test_modules.cpp
  nn/test_checkpoint.cpp
)
target_link_libraries(strider_nn_tests PRIVATE strider_nn strider_common strider_test_support)
target_compile_definitions(strider_nn_tests PRIVATE
  STRIDER_GOLDEN_CHECKPOINT="${CMAKE_CURRENT_SOURCE_DIR}/nn/golden/format1.ckpt")
target_compile_options(strider_nn_tests PRIVATE -Wno-maybe-uninitialized)
catch_discover_tests(strider_nn_tests EXTRA_ARGS --warn NoTests)

add_executable(strider_synth_tests synth/test_skeletons.cpp synth/test_train.cpp
  synth/test_gait.cpp synth/test_constraints.cpp synth/test_repair.cpp synth/test_path.cpp
  synth/test_synth.cpp synth/test_settings.cpp)
target_link_libraries(strider_synth_tests PRIVATE strider_synth strider_test_support)
target_compile_options(strider_synth_tests PRIVATE -Wno-maybe-uninitialized)
catch_discover_tests(strider_synth_tests EXTRA_ARGS --warn NoTests PROPERTIES ENVIRONMENT "${STRIDER_TEST_ENV}")

add_executable(strider_render_tests render/test_render.cpp render/test_animation.cpp)
# cairo, giflib and libwebp's demuxer directly too: the tests decode the written pictures.
find_package(PkgConfig REQUIRED)
pkg_check_modules(webpdemux REQUIRED IMPORTED_TARGET libwebpdemux)
find_package(GIF 5 REQUIRED)
target_link_libraries(strider_render_tests PRIVATE strider_render PkgConfig::cairo GIF::GIF
  PkgConfig::webpdemux strider_test_support)
# The prefix lets `ctest -R render` pick these with the motion-render CLI tests.
catch_discover_tests(strider_render_tests EXTRA_ARGS --warn NoTests TEST_PREFIX "render." PROPERTIES ENVIRONMENT "${STRIDER_TEST_ENV}")

add_subdirectory(cli)
add_subdirectory(view)
add_subdirectory(hostile)
add_subdirectory(install)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/blender/CMakeLists.txt)
  add_subdirectory(blender)
endif()

# Data-parallel training and preparation under mpirun (built with STRIDER_MPI only).
if(STRIDER_MPI)
  add_executable(strider_mpi_tests mpi/test_mpi.cpp)
  target_link_libraries(strider_mpi_tests PRIVATE strider_nn strider_common strider_test_support)
  target_compile_definitions(strider_mpi_tests PRIVATE
    STRIDER_MPIEXEC="${MPIEXEC_EXECUTABLE}" STRIDER_MOTION_TRAIN="$<TARGET_FILE:motion-train>"
    STRIDER_MOTION_PREP="$<TARGET_FILE:motion-prep>")
  # GCC 12 reports false -Wrestrict overlaps inside std::string concatenation (GCC bug 105329).
  target_compile_options(strider_mpi_tests PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
  add_dependencies(strider_mpi_tests motion-train motion-prep)
  catch_discover_tests(strider_mpi_tests EXTRA_ARGS --warn NoTests TEST_PREFIX "mpi." PROPERTIES ENVIRONMENT
    "${STRIDER_TEST_ENV}" RUN_SERIAL TRUE)
endif()

# The code style: every tracked .h and .cpp as clang-format writes it (.clang-format); skipped
# where clang-format is missing.
find_program(CLANG_FORMAT clang-format)
add_test(NAME format_check
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/format_check.sh "${CLANG_FORMAT}" ${CMAKE_SOURCE_DIR})
set_tests_properties(format_check PROPERTIES SKIP_RETURN_CODE 77 LABELS format)
