# strider_view: motion-view's self-contained HTML player. three.js comes from the npm package
# pinned in web-deps/package-lock.json (scripts/dev/setup.sh runs `npm ci`); its module files and the
# player's own HTML, CSS and JS (web/ here) are embedded into the library at build time.
set(strider_three "${CMAKE_CURRENT_SOURCE_DIR}/web-deps/node_modules/three")
set(strider_web "${CMAKE_CURRENT_SOURCE_DIR}/web")
set(player_files ${strider_web}/player.html ${strider_web}/player.css ${strider_web}/player.js)
set(three_files "")
set(three_version "")
if(EXISTS "${strider_three}/build/three.module.js"
   AND EXISTS "${strider_three}/examples/jsm/controls/OrbitControls.js")
  file(READ "${strider_three}/package.json" three_package)
  string(JSON three_version GET "${three_package}" version)
  set(three_core "")
  if(EXISTS "${strider_three}/build/three.core.js")
    set(three_core "${strider_three}/build/three.core.js")  # r171 on: the module imports it
  endif()
  set(three_files ${three_core} ${strider_three}/build/three.module.js
    ${strider_three}/examples/jsm/controls/OrbitControls.js ${strider_three}/package.json)
  message(STATUS "motion-view: embedding three.js ${three_version} from ${strider_three}")
else()
  set(three_core "")
  message(STATUS "motion-view: no three.js in ${strider_three} (run scripts/dev/setup.sh): "
    "motion-view is built but exits 1")
endif()
# Reconfigure when the installed three.js changes (or appears).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web-deps/package-lock.json)
# Whether three.js is embedded, for the tests.
if(three_version STREQUAL "")
  set(strider_view_three OFF CACHE INTERNAL "")
else()
  set(strider_view_three ON CACHE INTERNAL "")
endif()
if(EXISTS "${strider_three}/package.json")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${strider_three}/package.json")
endif()

# strider_embed, a build-time tool, writes the embedded text: three.js gzip-compressed and
# base64-encoded (the page inflates it with DecompressionStream), the player as it is.
find_package(ZLIB REQUIRED)
add_executable(strider_embed embed.cpp)
target_link_libraries(strider_embed PRIVATE ZLIB::ZLIB strider_warnings)
set(embedded ${CMAKE_CURRENT_BINARY_DIR}/generated/view_embedded.cpp)
if(three_version STREQUAL "")
  set(module_file "")
  set(orbit_file "")
else()
  set(module_file "${strider_three}/build/three.module.js")
  set(orbit_file "${strider_three}/examples/jsm/controls/OrbitControls.js")
endif()
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(OUTPUT ${embedded}
  COMMAND strider_embed ${embedded} strider::view::embedded
    "gzip:three_core=${three_core}" "gzip:three_module=${module_file}"
    "gzip:orbit_controls=${orbit_file}" "text:player_html=${strider_web}/player.html"
    "text:player_css=${strider_web}/player.css" "text:player_js=${strider_web}/player.js"
  DEPENDS strider_embed ${player_files} ${three_files}
  COMMENT "Embedding three.js and the motion-view player"
  VERBATIM)

add_library(strider_view src/view.cpp ${embedded})
target_include_directories(strider_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(strider_view PRIVATE STRIDER_THREE_VERSION="${three_version}")
target_link_libraries(strider_view PUBLIC strider_render strider_motion nlohmann_json::nlohmann_json
  PRIVATE strider_common strider_version strider_warnings)
# The embedded scripts are megabytes long: longer than -Wpedantic's 64 KiB string literal.
set_source_files_properties(${embedded} PROPERTIES COMPILE_OPTIONS "-Wno-overlength-strings")
