# Blender as the reference client: fk_positions prints our forward kinematics as JSON, and
# check-blender.sh compares it with what Blender's own BVH importer makes of the same
# files (golden takes, rewritten, resampled and mirrored by bvh-edit, and repaired by motion-repair).
add_executable(fk_positions fk_positions.cpp)
target_link_libraries(fk_positions PRIVATE strider_motion strider_warnings)

find_program(BLENDER blender)
if(BLENDER)
  get_filename_component(strider_check_blender
    "${CMAKE_CURRENT_SOURCE_DIR}/check-blender.sh" ABSOLUTE)
  add_test(NAME blender_import_golden
    COMMAND bash "${strider_check_blender}" "${CMAKE_BINARY_DIR}")
  set_tests_properties(blender_import_golden PROPERTIES
    ENVIRONMENT "${STRIDER_TEST_ENV};BLENDER=${BLENDER};BVH_EDIT=$<TARGET_FILE:bvh-edit>;MOTION_REPAIR=$<TARGET_FILE:motion-repair>;MOTION_SYNTH=$<TARGET_FILE:motion-synth>;BVH_RETARGET=$<TARGET_FILE:bvh-retarget>;FK_POSITIONS=$<TARGET_FILE:fk_positions>"
    SKIP_RETURN_CODE 77
    TIMEOUT 900
    LABELS blender)
endif()
