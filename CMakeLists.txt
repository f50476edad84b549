cmake_minimum_required(VERSION 3.20)
project(strider VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(STRIDER_WERROR "Treat warnings as errors" ON)
option(STRIDER_FUZZ "Build the libFuzzer harnesses (needs clang)" OFF)
option(STRIDER_TESTS "Build the tests" ON)
option(STRIDER_NATIVE "Optimise for this machine's CPU (-march=native): AVX2/AVX-512 products" ON)

# Where tests and scripts find the shared BVH data (STRIDER_DATA overrides at run time).
if(DEFINED ENV{STRIDER_DATA})
  set(strider_default_data "$ENV{STRIDER_DATA}")
else()
  set(strider_default_data "${CMAKE_SOURCE_DIR}/../shared/data")
endif()
set(STRIDER_DATA "${strider_default_data}" CACHE PATH "Directory of the shared BVH data")

add_library(strider_warnings INTERFACE)
target_compile_options(strider_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<BOOL:${STRIDER_WERROR}>:-Werror>)

if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O3)
endif()
if(STRIDER_NATIVE AND NOT STRIDER_FUZZ)
  add_compile_options(-march=native)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(spdlog REQUIRED)

# Data-parallel training and preparation over MPI (common/include/strider/common/parallel.h):
# on by default when OpenMPI is installed (Debian: libopenmpi-dev, openmpi-bin). FindMPI's C
# component needs the C compiler.
enable_language(C)
find_package(MPI COMPONENTS C QUIET)
set(strider_mpi_default OFF)
if(MPI_C_FOUND AND EXISTS "${MPI_C_HEADER_DIR}/mpi.h")
  file(STRINGS "${MPI_C_HEADER_DIR}/mpi.h" strider_ompi REGEX "define OMPI_MAJOR_VERSION")
  if(strider_ompi)
    set(strider_mpi_default ON)
  endif()
endif()
option(STRIDER_MPI "Data-parallel training and preparation over MPI" ${strider_mpi_default})
if(STRIDER_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
endif()

configure_file(cmake/version.h.in ${CMAKE_BINARY_DIR}/generated/strider/version.h @ONLY)
add_library(strider_version INTERFACE)
target_include_directories(strider_version INTERFACE ${CMAKE_BINARY_DIR}/generated)

add_subdirectory(common)
add_subdirectory(libmotion)
add_subdirectory(libnn)
add_subdirectory(libsynth)
add_subdirectory(librender)
add_subdirectory(libview)
add_subdirectory(bench)
add_subdirectory(apps)
include(cmake/packaging.cmake)

if(STRIDER_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(STRIDER_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
