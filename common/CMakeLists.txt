# strider_common: file I/O and the settings schemas (settings.h, with their Markdown reference) shared
# by the libraries; knows neither motion nor networks.
add_library(strider_common src/fileio.cpp src/tensor_file.cpp src/settings.cpp)
target_include_directories(strider_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(strider_common PUBLIC nlohmann_json::nlohmann_json PRIVATE strider_warnings)
# GCC 12 reports false -Wrestrict overlaps inside std::string concatenation (GCC bug 105329).
target_compile_options(strider_common PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

# strider_parallel: the ranks of an MPI run (parallel.h), or one process in a build without MPI.
if(STRIDER_MPI)
  add_library(strider_parallel src/parallel_mpi.cpp src/parallel_layout.cpp)
  target_link_libraries(strider_parallel PRIVATE MPI::MPI_C strider_common strider_warnings)
  # The C API only: mpi.h would otherwise pull in the C++ bindings (libmpi_cxx) under C++.
  target_compile_definitions(strider_parallel PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
else()
  add_library(strider_parallel src/parallel_single.cpp src/parallel_layout.cpp)
  target_link_libraries(strider_parallel PRIVATE strider_warnings)
endif()
target_include_directories(strider_parallel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
