# The launcher library (no DDS) and the dafctl command-line tool.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/supervisor.cpp)
add_library(daf_launch launch_file.cpp supervisor.cpp)
target_include_directories(daf_launch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_launch PUBLIC daf_runtime PRIVATE daf_warnings)
endif()
