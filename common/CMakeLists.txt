# strider_common: file I/O shared by the libraries; knows neither motion nor networks.
add_library(strider_common src/fileio.cpp src/tensor_file.cpp)
target_include_directories(strider_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(strider_common PUBLIC nlohmann_json::nlohmann_json PRIVATE strider_warnings)
# GCC 12 reports false -Wrestrict overlaps inside std::string concatenation (GCC bug 105329).
target_compile_options(strider_common PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
