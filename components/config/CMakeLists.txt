# YAML configuration with errors that name file and key: no DDS, so the
# simulator, the models and dafctl's launch files use it as the processes do.
add_library(daf_config src/config.cpp)
target_include_directories(daf_config PUBLIC include)
target_link_libraries(daf_config PUBLIC yaml-cpp PRIVATE daf_warnings)
