# The sound-perception processes: the DAF (daf_sound_perception) and the
# gradient-inversion baseline (daf_inversion), one class behind both.
add_library(daf_sound_perception_node sound_perception.cpp)
target_include_directories(daf_sound_perception_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_sound_perception_node PUBLIC daf_runtime daf_model PRIVATE daf_geometry daf_warnings)
target_compile_definitions(daf_sound_perception_node PRIVATE DAF_MODELS_DIR="${DAF_SOURCE_DIR}/models")

add_executable(daf_sound_perception sound_perception_main.cpp)
target_link_libraries(daf_sound_perception PRIVATE daf_sound_perception_node daf_warnings)
add_executable(daf_inversion inversion_main.cpp)
target_link_libraries(daf_inversion PRIVATE daf_sound_perception_node daf_warnings)
