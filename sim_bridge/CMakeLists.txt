# The embedded simulator's libraries (no DDS). Room acoustics so far; scenes,
# objects, impact synthesis and binaural rendering follow (issue 3).
add_library(daf_sim
  src/octave_bands.cpp
  src/materials.cpp
  src/shoebox_room.cpp
  src/image_source.cpp
  src/room_impulse_response.cpp
  src/rt60.cpp
  src/hrtf.cpp
  src/binaural_rir.cpp
  src/mode_table.cpp
  src/impact_synthesis.cpp
  src/scene.cpp
  src/object_catalog.cpp
  src/fall.cpp
  src/convolution.cpp
  src/trial.cpp
  src/dataset.cpp)
target_include_directories(daf_sim PUBLIC include)
target_link_libraries(daf_sim PUBLIC Eigen3::Eigen daf_geometry nlohmann_json::nlohmann_json PRIVATE daf_config daf_audio fftw3 fftw3f mysofa nlohmann_json::nlohmann_json daf_warnings)
target_compile_definitions(daf_sim PRIVATE DAF_MODE_TABLE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/pyimpact_modes")
