# motion-view: the page's data (unit tests), and the page itself in headless Chromium.
find_package(ZLIB REQUIRED)
add_executable(strider_view_tests test_view.cpp)
target_link_libraries(strider_view_tests PRIVATE strider_view strider_common ZLIB::ZLIB
  strider_test_support)
catch_discover_tests(strider_view_tests EXTRA_ARGS --warn NoTests TEST_PREFIX "view." PROPERTIES ENVIRONMENT "${STRIDER_TEST_ENV}")

add_executable(view_browser_check browser_check.cpp)
target_link_libraries(view_browser_check PRIVATE strider_view strider_common PkgConfig::cairo strider_warnings)
# GCC 12 reports false -Wrestrict overlaps inside std::string concatenation (GCC bug 105329).
target_compile_options(view_browser_check PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

find_program(CHROMIUM NAMES chromium chromium-browser)
if(NOT CHROMIUM)
  message(STATUS "motion-view: no chromium (scripts/dev/setup.sh installs it): the browser test is not added")
elseif(NOT strider_view_three)
  message(STATUS "motion-view: built without three.js: the browser test is not added")
else()
  add_test(NAME view_browser
    COMMAND view_browser_check ${CHROMIUM} $<TARGET_FILE:motion-view> ${CMAKE_CURRENT_BINARY_DIR}/browser
      ${STRIDER_DATA}/golden/dataset-2_walk_elderly_001.bvh ${STRIDER_DATA}/golden/cmu_131_01.bvh)
  set_tests_properties(view_browser PROPERTIES TIMEOUT 600 LABELS browser)
endif()
