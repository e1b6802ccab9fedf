# The DAF: sound input and datasets (no Torch), then the LibTorch model,
# its training, inference, loss maps and the Ceres inversion baseline.
add_library(daf_sound src/clip_check.cpp src/sound_input.cpp src/sound_dataset.cpp src/sound_metrics.cpp)
target_include_directories(daf_sound PUBLIC include)
target_link_libraries(daf_sound PUBLIC daf_audio daf_taxonomy nlohmann_json::nlohmann_json PRIVATE daf_warnings)
set_source_files_properties(src/sound_input.cpp PROPERTIES COMPILE_OPTIONS "-O3")

add_library(daf_model src/daf_model.cpp src/position_mixture.cpp src/inference.cpp src/training.cpp src/loss_map.cpp
  src/loss_map_image.cpp src/belief_calibration.cpp src/belief.cpp src/belief_renderer.cpp src/belief_fit.cpp
  src/inversion.cpp src/sound_evaluation.cpp)
# Torch's headers are not ours to warn about.
target_include_directories(daf_model PUBLIC include)
target_include_directories(daf_model SYSTEM PUBLIC ${TORCH_INCLUDE_DIRS})
target_link_libraries(daf_model PUBLIC daf_model_file daf_sound daf_config daf_geometry daf_taxonomy ${TORCH_LIBRARIES}
  PRIVATE daf_audio daf_io Ceres::ceres opencv_core opencv_imgproc opencv_imgcodecs daf_warnings)
