include(GoogleTest)

# A unit test: one GoogleTest executable per file, each test its own ctest entry.
# A hung test fails after 5 minutes, named, instead of stalling the suite.
function(daf_unit_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main GTest::gmock daf_warnings ${DAF_TEST_LIBS})
  gtest_discover_tests(${name} PROPERTIES LABELS unit TIMEOUT 300 DISCOVERY_TIMEOUT 30)
endfunction()

set(DAF_TEST_LIBS daf_runtime)
daf_unit_test(test_config unit/test_config.cpp)
daf_unit_test(test_pubsub unit/test_pubsub.cpp)
daf_unit_test(test_domain_lease unit/test_domain_lease.cpp)
target_include_directories(test_pubsub PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
daf_unit_test(test_frame_sharing unit/test_frame_sharing.cpp)
target_include_directories(test_frame_sharing PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
daf_unit_test(test_message_validation unit/test_message_validation.cpp)
daf_unit_test(test_episode_slot unit/test_episode_slot.cpp)
daf_unit_test(test_step_join unit/test_step_join.cpp)
daf_unit_test(test_free_memory unit/test_free_memory.cpp)

# The processes' shared libraries, read with ldd (no library of the project).
set(DAF_TEST_LIBS "")
daf_unit_test(test_link_graph unit/test_link_graph.cpp)
target_compile_definitions(test_link_graph PRIVATE DAF_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  DAF_PY_FEATURES="$<TARGET_FILE:_features>" DAF_PY_SIM="$<TARGET_FILE:_sim>" DAF_PY_MODEL="$<TARGET_FILE:_model>" DAF_PY_DDS="$<TARGET_FILE:_dds>")
add_dependencies(test_link_graph daf_agent daf_vision_mapper daf_sound_perception daf_inversion daf_sim_bridge daf_probe_sink
  _features _sim _model _dds)

set(DAF_TEST_LIBS daf_audio)
daf_unit_test(test_wav unit/test_wav.cpp)
daf_unit_test(test_npy unit/test_npy.cpp)
daf_unit_test(test_lane_fft unit/test_lane_fft.cpp)
target_include_directories(test_lane_fft PRIVATE ${DAF_SOURCE_DIR}/components/audio/src)
target_compile_options(test_lane_fft PRIVATE -ffp-contract=off -Wno-psabi)

set(DAF_TEST_LIBS daf_sim)
daf_unit_test(test_room_acoustics unit/test_room_acoustics.cpp)
daf_unit_test(test_binaural unit/test_binaural.cpp)
daf_unit_test(test_impact_synthesis unit/test_impact_synthesis.cpp)
target_link_libraries(test_impact_synthesis PRIVATE fftw3)
daf_unit_test(test_scene_trial unit/test_scene_trial.cpp)
target_link_libraries(test_scene_trial PRIVATE daf_config)
target_compile_definitions(test_scene_trial PRIVATE DAF_SIM_CONFIG_DIR="${DAF_SOURCE_DIR}/config/sim")
daf_unit_test(test_rgbd_renderer unit/test_rgbd_renderer.cpp)
daf_unit_test(test_object_shape unit/test_object_shape.cpp)
daf_unit_test(test_episode unit/test_episode.cpp)
target_compile_definitions(test_episode PRIVATE DAF_SIM_CONFIG_DIR="${DAF_SOURCE_DIR}/config/sim")
daf_unit_test(test_vector_env unit/test_vector_env.cpp)
target_compile_definitions(test_vector_env PRIVATE DAF_SIM_CONFIG_DIR="${DAF_SOURCE_DIR}/config/sim")

set(DAF_TEST_LIBS daf_vision_maps daf_sim)
daf_unit_test(test_vision_maps unit/test_vision_maps.cpp)
target_compile_definitions(test_vision_maps PRIVATE DAF_SIM_CONFIG_DIR="${DAF_SOURCE_DIR}/config/sim")
set(DAF_TEST_LIBS daf_vision daf_sim)
daf_unit_test(test_segmenter unit/test_segmenter.cpp)
daf_unit_test(test_object_classifier unit/test_object_classifier.cpp)
daf_unit_test(test_seg_accuracy unit/test_seg_accuracy.cpp)
daf_unit_test(test_seg_training unit/test_seg_training.cpp)
target_compile_definitions(test_seg_accuracy PRIVATE DAF_SIM_CONFIG_DIR="${DAF_SOURCE_DIR}/config/sim" DAF_MODELS_DIR="${DAF_SOURCE_DIR}/models"
                           DAF_DOCS_DIR="${DAF_SOURCE_DIR}/docs" DAF_SOURCE_DIR="${DAF_SOURCE_DIR}")
target_compile_definitions(test_segmenter PRIVATE DAF_SIM_CONFIG_DIR="${DAF_SOURCE_DIR}/config/sim" DAF_MODELS_DIR="${DAF_SOURCE_DIR}/models")

set(DAF_TEST_LIBS daf_agent_lib)
daf_unit_test(test_agent_planning unit/test_agent_planning.cpp)
daf_unit_test(test_object_belief unit/test_object_belief.cpp)

set(DAF_TEST_LIBS daf_evaluation daf_sim)
daf_unit_test(test_evaluation unit/test_evaluation.cpp)

set(DAF_TEST_LIBS daf_bag sqlite3)  # and MCAP
daf_unit_test(test_bag_file unit/test_bag_file.cpp)

set(DAF_TEST_LIBS daf_foxglove nlohmann_json::nlohmann_json)
daf_unit_test(test_foxglove_views unit/test_foxglove_views.cpp)
# The server against Foxglove's protocol library from Node.js (tests/node).
add_executable(test_foxglove_server unit/test_foxglove_server.cpp)
target_link_libraries(test_foxglove_server PRIVATE GTest::gtest_main daf_foxglove daf_test_support daf_warnings)
target_compile_definitions(test_foxglove_server PRIVATE DAF_SOURCE_DIR="${DAF_SOURCE_DIR}")
gtest_discover_tests(test_foxglove_server PROPERTIES LABELS browser TIMEOUT 200 DISCOVERY_TIMEOUT 30)

set(DAF_TEST_LIBS daf_model_file)
daf_unit_test(test_checkpoint unit/test_checkpoint.cpp)

set(DAF_TEST_LIBS daf_model)
daf_unit_test(test_daf_model unit/test_daf_model.cpp)
daf_unit_test(test_sound_input unit/test_sound_input.cpp)
daf_unit_test(test_belief unit/test_belief.cpp)
daf_unit_test(test_inversion unit/test_inversion.cpp)
target_compile_definitions(test_inversion PRIVATE DAF_MODELS_DIR="${DAF_SOURCE_DIR}/models")

set(DAF_TEST_LIBS daf_launch)
daf_unit_test(test_launch_file unit/test_launch_file.cpp)
daf_unit_test(test_supervisor unit/test_supervisor.cpp)

add_library(daf_test_support support/process.cpp)
target_include_directories(daf_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_test_support PUBLIC daf_runtime GTest::gtest PRIVATE daf_warnings)
# The main() of every multi-process test: a private /dev/shm per test process.
add_library(daf_isolated_main OBJECT support/isolated_main.cpp)
target_link_libraries(daf_isolated_main PRIVATE daf_test_support daf_warnings)

# Multi-process tests: they start the built processes (DEPENDS), found in
# DAF_BIN_DIR; each test case may take up to TIMEOUT seconds.
function(daf_integration_test name)
  cmake_parse_arguments(T "" "TIMEOUT;LABEL" "DEPENDS;LIBS" ${ARGN})
  add_executable(${name} integration/${name}.cpp)
  target_link_libraries(${name} PRIVATE daf_isolated_main daf_test_support nlohmann_json::nlohmann_json daf_warnings ${T_LIBS})
  target_compile_definitions(${name} PRIVATE DAF_BIN_DIR="${CMAKE_BINARY_DIR}/bin" DAF_SOURCE_DIR="${DAF_SOURCE_DIR}")
  add_dependencies(${name} ${T_DEPENDS})
  # One label a test (a list would not survive gtest_discover_tests' PROPERTIES): integration unless told.
  set(label integration)
  if(T_LABEL)
    set(label ${T_LABEL})
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} TIMEOUT ${T_TIMEOUT} DISCOVERY_TIMEOUT 30)
endfunction()

daf_integration_test(test_launch_pipeline TIMEOUT 400 DEPENDS dafctl daf_probe_source daf_probe_relay daf_probe_sink)
daf_integration_test(test_topic_tools TIMEOUT 120 DEPENDS dafctl daf_probe_source)
daf_integration_test(test_dafctl_flags TIMEOUT 180 DEPENDS dafctl LIBS daf_runtime)
daf_integration_test(test_sim_commands TIMEOUT 120 DEPENDS dafctl LIBS daf_audio)
daf_integration_test(test_dataset TIMEOUT 300 DEPENDS dafctl)
daf_integration_test(test_eval_sound TIMEOUT 600 DEPENDS dafctl)
# Sharded batch work on a real engine: a single-node Slurm of the test's own (root; ./daf setup installs it).
add_test(NAME Slurm.FourTaskArraysMakeTheDatasetAndTheEvaluationTheUnshardedRunsMake
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/test_slurm.sh $<TARGET_FILE:dafctl> ${DAF_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/slurm_test)
set_tests_properties(Slurm.FourTaskArraysMakeTheDatasetAndTheEvaluationTheUnshardedRunsMake PROPERTIES LABELS "integration;slurm" TIMEOUT 400
  PASS_REGULAR_EXPRESSION "pass: the merged shards equal the unsharded dataset .* and evaluation" FAIL_REGULAR_EXPRESSION "FAIL")
daf_integration_test(test_component TIMEOUT 120 DEPENDS daf_probe_sink)
daf_integration_test(test_record_replay TIMEOUT 300 DEPENDS dafctl daf_sim_bridge daf_sound_perception daf_vision_mapper daf_agent
                     LIBS daf_bag daf_runtime)
# Recordings read by clients no one here wrote (tests/node: @mcap/core, Foxglove's IDL reader; ./daf setup installs them).
daf_integration_test(test_mcap_recording TIMEOUT 300 LABEL browser DEPENDS dafctl daf_probe_source daf_probe_sink)
# The Foxglove bridge and the web view on a running stack: a Node.js client and headless Chromium.
daf_integration_test(test_foxglove TIMEOUT 400 LABEL browser DEPENDS dafctl daf_probe_source daf_sim_bridge daf_sound_perception
                     daf_vision_mapper daf_agent)
daf_integration_test(test_faults TIMEOUT 300 DEPENDS dafctl daf_sim_bridge daf_sound_perception daf_vision_mapper daf_agent
                     LIBS daf_runtime)
daf_integration_test(test_hostile_input TIMEOUT 400 DEPENDS dafctl daf_sim_bridge daf_sound_perception daf_vision_mapper daf_agent
                     LIBS daf_runtime)
daf_integration_test(test_security TIMEOUT 400 DEPENDS dafctl daf_sim_bridge daf_sound_perception daf_vision_mapper daf_agent
                     LIBS daf_runtime)
daf_integration_test(test_distributed TIMEOUT 400 DEPENDS dafctl daf_sim_bridge daf_sound_perception daf_vision_mapper daf_agent)
daf_integration_test(test_eval_nav TIMEOUT 500 DEPENDS dafctl daf_sim_bridge daf_sound_perception daf_vision_mapper daf_agent)
daf_integration_test(test_vision_mapper TIMEOUT 300 DEPENDS daf_vision_mapper LIBS daf_sim daf_vision_maps)
daf_integration_test(test_sim_bridge TIMEOUT 300 DEPENDS daf_sim_bridge LIBS daf_sim)
daf_integration_test(test_sound_perception TIMEOUT 300 DEPENDS daf_sound_perception daf_inversion LIBS daf_model daf_sim daf_geometry)

# Benchmarks (./daf bench), not part of ctest.
add_executable(bench_transport bench/bench_transport.cpp)
target_link_libraries(bench_transport PRIVATE daf_runtime benchmark::benchmark daf_warnings)

add_subdirectory(interop)

# Independent references computed with Debian's scipy (/usr/bin/python3).
add_test(NAME reference.rt60_of_dafctl_rir_with_scipy
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/reference/check_rt60_scipy.py
          $<TARGET_FILE:dafctl> ${CMAKE_CURRENT_BINARY_DIR}/reference_rt60)
set_tests_properties(reference.rt60_of_dafctl_rir_with_scipy PROPERTIES LABELS unit TIMEOUT 300)
add_executable(bench_sim bench/bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE daf_sim benchmark::benchmark daf_warnings)
target_compile_definitions(bench_sim PRIVATE DAF_SIM_CONFIG_DIR="${DAF_SOURCE_DIR}/config/sim")
add_test(NAME reference.features_of_dafctl_with_scipy
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/reference/check_features_scipy.py
          $<TARGET_FILE:dafctl> ${CMAKE_CURRENT_BINARY_DIR}/reference_features)
set_tests_properties(reference.features_of_dafctl_with_scipy PROPERTIES LABELS unit TIMEOUT 300)
add_executable(bench_features bench/bench_features.cpp)
target_link_libraries(bench_features PRIVATE daf_audio benchmark::benchmark daf_warnings)
add_executable(bench_daf bench/bench_daf.cpp)
target_link_libraries(bench_daf PRIVATE daf_model benchmark::benchmark daf_warnings)
target_compile_definitions(bench_daf PRIVATE DAF_SOURCE_DIR="${DAF_SOURCE_DIR}")
add_executable(bench_vision bench/bench_vision.cpp)
target_link_libraries(bench_vision PRIVATE daf_vision daf_sim benchmark::benchmark daf_warnings)
target_compile_definitions(bench_vision PRIVATE DAF_SIM_CONFIG_DIR="${DAF_SOURCE_DIR}/config/sim" DAF_SOURCE_DIR="${DAF_SOURCE_DIR}")
add_executable(bench_agent bench/bench_agent.cpp)
target_link_libraries(bench_agent PRIVATE daf_agent_lib benchmark::benchmark daf_warnings)
add_test(NAME reference.error_decomposition_by_hand
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/reference/check_error_decomposition.py ${DAF_SOURCE_DIR}/tools/error_decomposition.py)
set_tests_properties(reference.error_decomposition_by_hand PROPERTIES LABELS unit TIMEOUT 60 PASS_REGULAR_EXPRESSION "pass:")
