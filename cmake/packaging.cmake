# The Debian package: `cpack -G DEB` in the build directory writes strider_VERSION_amd64.deb from
# the install rules (the tools in /usr/bin, their data in /usr/share/strider), with Depends
# computed by dpkg-shlibdeps from the tools' shared libraries, and in /usr/share/doc/strider the
# copyright (the code's licence and the model data's terms), the data's NOTICE.md and a changelog.
# Included from the top-level CMakeLists.txt after the apps.
include(GNUInstallDirs)

set(STRIDER_PACKAGE_MAINTAINER
  "strider maintainers <maintainers@users.noreply.strider.example>"
  CACHE STRING "The Debian package's Maintainer field (Name <address>)")
if(STRIDER_NATIVE)
  message(STATUS "package: built with -march=native, the package runs only on CPUs like this "
    "one (configure with -DSTRIDER_NATIVE=OFF for one to share)")
endif()

set(strider_doc "${CMAKE_INSTALL_DATADIR}/doc/strider")
set(strider_doc_build "${CMAKE_BINARY_DIR}/package/doc")
file(MAKE_DIRECTORY "${strider_doc_build}")

# copyright: the code's licence file where the tree has one, then the terms of the committed
# model, whose data sets' licences (CC BY-NC 4.0 among them) bind every user of the package.
if(EXISTS "${CMAKE_SOURCE_DIR}/LICENSE")
  file(READ "${CMAKE_SOURCE_DIR}/LICENSE" strider_code_licence)
else()
  set(strider_code_licence "The source tree carries no licence file: no licence to the code is "
    "granted beyond what its authors state.\n")
endif()
file(WRITE "${strider_doc_build}/copyright"
  "strider ${PROJECT_VERSION}: a command-line toolchain for BVH motion capture.\n\n"
  "The code\n\nCopyright (C) 2026 the authors of strider (the source tree's history names them).\n\n"
  "${strider_code_licence}\n"
  "The model data\n\n"
  "/usr/share/strider/models/bandai-locomotion.ckpt is derived from four motion-capture data "
  "sets and carries each one's terms; because of the Bandai-Namco-Research-Motiondataset's "
  "licence (CC BY-NC 4.0) it is for non-commercial use only, with attribution of each data set, "
  "and motion repaired or synthesised with it is derived from that data too. The full statement "
  "is /usr/share/doc/strider/NOTICE.md.\n")

# A native package's changelog (lintian wants one), dated by SOURCE_DATE_EPOCH when set so that
# two builds of one tree write the same package.
string(TIMESTAMP strider_changelog_date "%a, %d %b %Y %H:%M:%S +0000" UTC)
file(WRITE "${strider_doc_build}/changelog"
  "strider (${PROJECT_VERSION}) unstable; urgency=medium\n\n"
  "  * strider ${PROJECT_VERSION}; CHANGES.md in the source tree lists the changes.\n\n"
  " -- ${STRIDER_PACKAGE_MAINTAINER}  ${strider_changelog_date}\n")
find_program(GZIP_EXECUTABLE gzip)
if(GZIP_EXECUTABLE)
  add_custom_command(OUTPUT "${strider_doc_build}/changelog.gz"
    COMMAND ${GZIP_EXECUTABLE} -9nkf "${strider_doc_build}/changelog"
    DEPENDS "${strider_doc_build}/changelog" VERBATIM)
  add_custom_target(strider_changelog ALL DEPENDS "${strider_doc_build}/changelog.gz")
  install(FILES "${strider_doc_build}/changelog.gz" DESTINATION ${strider_doc})
endif()
install(FILES "${strider_doc_build}/copyright" "${CMAKE_SOURCE_DIR}/samples/models/NOTICE.md"
  DESTINATION ${strider_doc})

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME strider)
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_CONTACT "${STRIDER_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "command-line toolchain for BVH motion capture")
# The extended description (CPack puts the summary above it) in lines of under 80 characters.
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "Reads, edits, retargets, repairs and renders BVH motion capture, and
synthesises new takes in a named style along a path with a learned motion
manifold. Includes a trained model whose data is licensed for non-commercial
use only (see /usr/share/doc/strider/copyright).")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # strider_VERSION_ARCH.deb
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_STRIP_FILES ON)
# Root-owned files with the usual modes, whatever the build user's umask.
set(CPACK_INSTALL_DEFAULT_DIRECTORY_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ
  GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
include(CPack)
