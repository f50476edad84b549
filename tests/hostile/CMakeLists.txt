# Reliability under hostile use: the mechanisms (Catch2) and the table of hostile command lines
# (run.sh over cases.txt, one CTest test per tool).
add_executable(strider_reliability_tests test_reliability.cpp)
target_link_libraries(strider_reliability_tests PRIVATE strider_synth strider_test_support)
target_compile_options(strider_reliability_tests PRIVATE -Wno-maybe-uninitialized)
catch_discover_tests(strider_reliability_tests EXTRA_ARGS --warn NoTests TEST_PREFIX "reliability."
  PROPERTIES ENVIRONMENT "${STRIDER_TEST_ENV}")

set(hostile_work ${CMAKE_CURRENT_BINARY_DIR}/work)
foreach(tool bvh-info bvh-edit bvh-retarget motion-prep motion-train motion-eval motion-repair motion-synth
    motion-render motion-view motion-bench)
  add_test(NAME hostile_${tool}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${tool} $<TARGET_FILE_DIR:bvh-info>
      ${CMAKE_SOURCE_DIR} ${STRIDER_DATA} ${hostile_work})
  set_tests_properties(hostile_${tool} PROPERTIES TIMEOUT 900 ENVIRONMENT "${STRIDER_TEST_ENV}")
endforeach()
