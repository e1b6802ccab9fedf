# Vision: depth back-projection and the fused top-down maps (no Torch), and
# the LibTorch segmenter with its training on rendered frames (read here,
# rendered by the simulator's library: no link to it, nor to the DAF).
add_library(daf_vision_maps src/back_projection.cpp src/top_down_map.cpp)
target_include_directories(daf_vision_maps PUBLIC include)
target_link_libraries(daf_vision_maps PUBLIC Eigen3::Eigen daf_taxonomy PRIVATE opencv_core opencv_imgproc daf_warnings)
set_source_files_properties(src/back_projection.cpp src/top_down_map.cpp PROPERTIES COMPILE_OPTIONS "-O3")

set_source_files_properties(src/segmenter.cpp src/object_classifier.cpp PROPERTIES COMPILE_OPTIONS "-O3")
add_library(daf_vision src/segmenter.cpp src/object_classifier.cpp src/frame_set.cpp src/seg_training.cpp src/classifier_training.cpp)
target_include_directories(daf_vision PUBLIC include)
target_include_directories(daf_vision SYSTEM PUBLIC ${TORCH_INCLUDE_DIRS})
target_link_libraries(daf_vision PUBLIC daf_vision_maps daf_model_file daf_config ${TORCH_LIBRARIES} PRIVATE daf_frame_files daf_io opencv_core opencv_imgproc opencv_imgcodecs daf_warnings)
