# The navigation metrics (SR, SPL, SNA and their aggregation): pure
# arithmetic, shared by the simulator and eval-nav without the simulator.
add_library(daf_episode_metrics src/episode_metrics.cpp)
target_include_directories(daf_episode_metrics PUBLIC include)
target_link_libraries(daf_episode_metrics PRIVATE daf_warnings)

# The embedded simulator's library (no DDS): rooms and their acoustics,
# objects, falls, impact sounds, binaural rendering, RGB-D rendering (Embree),
# the agent's body, episodes and their metrics.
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
  src/shard.cpp
  src/triangle_mesh.cpp
  src/object_shape.cpp
  src/object_catalog.cpp
  src/fall.cpp
  src/convolution.cpp
  src/trial.cpp
  src/dataset.cpp
  src/camera.cpp
  src/appearance.cpp
  src/rgbd_renderer.cpp
  src/agent_body.cpp
  src/geodesic.cpp
  src/success_rule.cpp
  src/optimal_reference.cpp
  src/episode.cpp
  src/episode_config.cpp
  src/parallel_jobs.cpp
  src/frame_dataset.cpp
  src/find_fallen_reward.cpp
  src/worker_pool.cpp
  src/vector_env.cpp)
target_include_directories(daf_sim PUBLIC include)
target_link_libraries(daf_sim PUBLIC Eigen3::Eigen daf_geometry daf_taxonomy daf_episode_metrics daf_config nlohmann_json::nlohmann_json PRIVATE embree daf_audio daf_io daf_frame_files fftw3 fftw3f mysofa nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs daf_warnings)
target_compile_definitions(daf_sim PRIVATE DAF_MODE_TABLE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/pyimpact_modes")

# The files of a rendered frame set: a format, header-only, that the vision
# library reads without linking the simulator.
add_library(daf_frame_files INTERFACE)
target_include_directories(daf_frame_files INTERFACE formats/include)

# The DDS process: episodes in lockstep with any agent (bridge/).
add_library(daf_sim_bridge_node bridge/sim_bridge_node.cpp)
target_include_directories(daf_sim_bridge_node PUBLIC bridge)
target_link_libraries(daf_sim_bridge_node PUBLIC daf_runtime daf_sim PRIVATE daf_io daf_warnings)
target_compile_definitions(daf_sim_bridge_node PRIVATE DAF_SIM_CONFIG_DIR="${DAF_SOURCE_DIR}/config/sim")
add_executable(daf_sim_bridge bridge/sim_bridge_main.cpp)
target_link_libraries(daf_sim_bridge PRIVATE daf_sim_bridge_node daf_warnings)
