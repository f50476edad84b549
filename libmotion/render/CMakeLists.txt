# strider_render: pictures of motion (filmstrips, joint curves, loss charts). cairo draws them:
# a well-kept Debian library (libcairo2-dev) that writes PNG and SVG from one drawing code path.
find_package(PkgConfig REQUIRED)
pkg_check_modules(cairo REQUIRED IMPORTED_TARGET GLOBAL cairo)
add_library(strider_render
  src/options.cpp
  src/canvas.cpp
  src/track.cpp
  src/filmstrip.cpp
  src/chart.cpp
  src/curves.cpp
  src/loss.cpp
)
target_include_directories(strider_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(strider_render PUBLIC strider_motion PRIVATE PkgConfig::cairo strider_warnings)
