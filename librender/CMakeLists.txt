# strider_render: pictures of motion (filmstrips, animations, joint curves, loss charts). cairo
# draws them: a well-kept Debian library (libcairo2-dev) that writes PNG and SVG from one drawing
# code path. Animations are encoded with giflib (libgif-dev; no pkg-config file on Debian, CMake's
# FindGIF finds it) and libwebp's animation encoder (libwebp-dev: libwebp, libwebpmux).
find_package(PkgConfig REQUIRED)
pkg_check_modules(cairo REQUIRED IMPORTED_TARGET GLOBAL cairo)
pkg_check_modules(webp REQUIRED IMPORTED_TARGET GLOBAL libwebp libwebpmux)
find_package(GIF 5 REQUIRED)
find_package(Threads REQUIRED)
add_library(strider_render
  src/options.cpp
  src/canvas.cpp
  src/track.cpp
  src/filmstrip.cpp
  src/animation.cpp
  src/gif.cpp
  src/webp.cpp
  src/chart.cpp
  src/curves.cpp
  src/loss.cpp
  src/command.cpp
)
target_include_directories(strider_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(strider_render PUBLIC strider_motion
  PRIVATE PkgConfig::cairo PkgConfig::webp GIF::GIF Threads::Threads strider_warnings)
