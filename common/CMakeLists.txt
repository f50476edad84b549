# strider_common: file I/O shared by the libraries; knows neither motion nor networks.
add_library(strider_common src/fileio.cpp)
target_include_directories(strider_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(strider_common PRIVATE strider_warnings)
