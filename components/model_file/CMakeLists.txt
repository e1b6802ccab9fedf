# Trained models on disk (manifest, weights, checksums), resumable training
# checkpoints and LibTorch's thread setting: what every Torch component
# shares, without the DAF's model.
add_library(daf_model_file src/model_file.cpp src/torch_threads.cpp src/checkpoint.cpp)
target_include_directories(daf_model_file PUBLIC include)
target_include_directories(daf_model_file SYSTEM PUBLIC ${TORCH_INCLUDE_DIRS})
target_link_libraries(daf_model_file PUBLIC nlohmann_json::nlohmann_json ${TORCH_LIBRARIES} PRIVATE daf_io daf_warnings)
