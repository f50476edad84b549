# The installed tree: `cmake --install` into a scratch prefix, then the main job run from another
# folder with nothing but that prefix (install.sh, main-job.sh).
add_test(NAME install_prefix
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install.sh ${CMAKE_BINARY_DIR}
    ${CMAKE_CURRENT_BINARY_DIR}/prefix-run ${strider_view_three})
set_tests_properties(install_prefix PROPERTIES LABELS install
  PASS_REGULAR_EXPRESSION "frames [0-9]+ at 60 fps.*wrote out\\.bvh")

# The Debian package (cmake/packaging.cmake), unpacked into a scratch root (deb.sh); skipped
# where dpkg-deb is missing.
add_test(NAME install_deb
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/deb.sh ${CMAKE_BINARY_DIR}
    ${CMAKE_CURRENT_BINARY_DIR}/deb-run ${strider_view_three})
set_tests_properties(install_deb PROPERTIES LABELS install SKIP_RETURN_CODE 77
  PASS_REGULAR_EXPRESSION "package strider_[^ ]*_amd64\\.deb, Depends: .*frames [0-9]+ at 60 fps.*wrote out\\.bvh.*the package passes\n")

# The manual pages and completions the tools write of themselves, as installed (docs.sh).
add_test(NAME install_docs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs.sh ${CMAKE_BINARY_DIR}
    ${CMAKE_CURRENT_BINARY_DIR}/docs-run)
set_tests_properties(install_docs PROPERTIES LABELS install
  PASS_REGULAR_EXPRESSION "11 tools with a manual page and a completion\ncompletions: ")
