add_library(strider_cli STATIC cli.cpp)
target_include_directories(strider_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(strider_cli PUBLIC CLI11::CLI11 spdlog::spdlog strider_version PRIVATE strider_warnings)

function(strider_tool name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE strider_cli strider_motion strider_warnings ${ARGN})
endfunction()

strider_tool(bvh-info bvh_info.cpp)
strider_tool(bvh-edit bvh_edit.cpp)
strider_tool(motion-bench motion_bench.cpp strider_nn)
strider_tool(motion-prep motion_prep.cpp)
target_compile_definitions(motion-prep PRIVATE STRIDER_CONFIG_DIR="${CMAKE_SOURCE_DIR}/configs")
