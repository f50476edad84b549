# libFuzzer harnesses (configure with -DSTRIDER_FUZZ=ON and clang; see scripts/dev/fuzz.sh).
#
# The harness needs the libmotion sources compiled with the same sanitizers as itself, so it
# does not link strider_motion (built without them): it builds its own static copy of the
# libmotion sources, strider_motion_fuzz, with the fuzzer's instrumentation.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "STRIDER_FUZZ needs clang (libFuzzer); configure with CXX=clang++ "
                      "(found ${CMAKE_CXX_COMPILER_ID})")
endif()

set(STRIDER_FUZZ_SANITIZERS "address,undefined" CACHE STRING
    "Sanitizers for the fuzz build, besides fuzzer instrumentation")

# -fno-sanitize-recover makes every UBSan finding abort, so libFuzzer records it as a crash.
set(strider_fuzz_flags -g -O1 -fno-omit-frame-pointer
    -fsanitize=${STRIDER_FUZZ_SANITIZERS} -fno-sanitize-recover=all)

# Only what parsing and writing need, all instrumented.
set(src ${CMAKE_CURRENT_SOURCE_DIR}/../..)
add_library(strider_motion_fuzz STATIC
  ${src}/libmotion/src/bvh.cpp ${src}/libmotion/src/bvh_parse.cpp ${src}/libmotion/src/rotation.cpp
  ${src}/common/src/fileio.cpp)
target_include_directories(strider_motion_fuzz PUBLIC ${src}/libmotion/include ${src}/common/include)
target_link_libraries(strider_motion_fuzz PUBLIC nlohmann_json::nlohmann_json PRIVATE Eigen3::Eigen strider_warnings)
# Coverage instrumentation without libFuzzer's main() for the library.
target_compile_options(strider_motion_fuzz PRIVATE ${strider_fuzz_flags} -fsanitize=fuzzer-no-link)

add_executable(fuzz_bvh_parse fuzz_bvh_parse.cpp)
target_link_libraries(fuzz_bvh_parse PRIVATE strider_motion_fuzz strider_warnings)
target_compile_options(fuzz_bvh_parse PRIVATE ${strider_fuzz_flags} -fsanitize=fuzzer)
target_link_options(fuzz_bvh_parse PRIVATE -fsanitize=fuzzer,${STRIDER_FUZZ_SANITIZERS})
