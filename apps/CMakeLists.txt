# strider_cli (cli/): the tools' shared command-line layer (common options, layered settings,
# output checks, exit codes); each apps/*.cpp is one tool's options and one library call.
add_library(strider_cli STATIC cli/cli.cpp)
target_include_directories(strider_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(strider_cli PUBLIC CLI11::CLI11 spdlog::spdlog strider_common strider_version
  PRIVATE strider_parallel strider_warnings)

# The tools find their data (the model, configs, path specs) at a path relative to their own
# executable (cli.h share_dir): DATADIR/strider seen from BINDIR, "../share/strider" by default.
include(GNUInstallDirs)
file(RELATIVE_PATH strider_share_relative "/prefix/${CMAKE_INSTALL_BINDIR}"
  "/prefix/${CMAKE_INSTALL_DATADIR}/strider")
target_compile_definitions(strider_cli PRIVATE STRIDER_SHARE_RELATIVE="${strider_share_relative}")
# The same layout in the build tree, as links into the source tree, so that a tool run from
# build/apps reads the committed files (an edit shows at once) the way an installed one reads its
# copies.
set(strider_build_share "${CMAKE_CURRENT_BINARY_DIR}/${strider_share_relative}")
file(MAKE_DIRECTORY "${strider_build_share}")
foreach(link "models=samples/models" "configs=configs" "paths=samples/paths")
  string(REPLACE "=" ";" link "${link}")
  list(GET link 0 name)
  list(GET link 1 target)
  file(CREATE_LINK "${CMAKE_SOURCE_DIR}/${target}" "${strider_build_share}/${name}" SYMBOLIC)
endforeach()

# Each tool's manual page and bash completion, written by the tool itself (its hidden --man and
# --completion, cli.h add_common) from the option declarations --help shows.
set(strider_docs_dir "${CMAKE_CURRENT_BINARY_DIR}/docs")
file(MAKE_DIRECTORY "${strider_docs_dir}/man1" "${strider_docs_dir}/completions")
add_custom_target(strider_tool_docs ALL)

function(strider_tool name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE strider_cli strider_motion strider_warnings ${ARGN})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  set(man "${strider_docs_dir}/man1/${name}.1")
  set(completion "${strider_docs_dir}/completions/${name}")
  add_custom_command(OUTPUT ${man} ${man}.gz ${completion}
    COMMAND sh -c "\"$1\" --man > \"$2\" && gzip -9nkf \"$2\" && \"$1\" --completion > \"$3\""
      sh $<TARGET_FILE:${name}> ${man} ${completion}
    DEPENDS ${name} VERBATIM)
  add_custom_target(${name}_docs DEPENDS ${man} ${completion})
  add_dependencies(strider_tool_docs ${name}_docs)
  install(FILES ${man}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  install(FILES ${completion} DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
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

# What the tools read at run time, where share_dir() looks: the committed model (with its
# notice), the configs with the skeleton profiles, the path specs. The viewer's assets are
# compiled into motion-view and need nothing here.
set(strider_share "${CMAKE_INSTALL_DATADIR}/strider")
install(FILES ${CMAKE_SOURCE_DIR}/samples/models/bandai-locomotion.ckpt
  ${CMAKE_SOURCE_DIR}/samples/models/NOTICE.md DESTINATION ${strider_share}/models)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/configs/ DESTINATION ${strider_share}/configs)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/samples/paths/ DESTINATION ${strider_share}/paths)
