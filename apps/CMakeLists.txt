# strider_cli (cli/): the tools' shared command-line layer (common options, layered settings,
# output checks, exit codes); each apps/*.cpp is one tool's options and one library call.
add_library(strider_cli STATIC cli/cli.cpp)
target_include_directories(strider_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(strider_cli PUBLIC CLI11::CLI11 spdlog::spdlog strider_common strider_version
  PRIVATE strider_parallel strider_warnings)
target_compile_definitions(strider_cli PRIVATE STRIDER_CONFIG_DIR="${CMAKE_SOURCE_DIR}/configs"
  STRIDER_DEFAULT_MODEL="${CMAKE_SOURCE_DIR}/samples/models/bandai-locomotion.ckpt")

function(strider_tool name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE strider_cli strider_motion strider_warnings ${ARGN})
endfunction()

strider_tool(bvh-info bvh_info.cpp)
strider_tool(bvh-edit bvh_edit.cpp)
strider_tool(bvh-retarget bvh_retarget.cpp)
strider_tool(motion-bench motion_bench.cpp strider_bench)
strider_tool(motion-prep motion_prep.cpp strider_synth)
strider_tool(motion-train motion_train.cpp strider_synth)
strider_tool(motion-eval motion_eval.cpp strider_synth)
strider_tool(motion-repair motion_repair.cpp strider_synth)
strider_tool(motion-synth motion_synth.cpp strider_synth)
strider_tool(motion-render motion_render.cpp strider_render)
strider_tool(motion-view motion_view.cpp strider_view)
