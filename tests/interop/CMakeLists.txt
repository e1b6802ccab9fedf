# Interoperability with another DDS vendor: Eclipse Cyclone DDS 0.10 (C API),
# on message types idlc generates from the same idl/*.idl as fastddsgen does.

# Cyclone's C types. Generated code gets no warnings (not ours to fix), so it
# goes into a library of its own instead of the peer's sources.
file(GLOB DAF_CYCLONE_IDL_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/idl/*.idl)
idlc_generate(TARGET daf_msgs_cyclone_idl
  FILES ${DAF_CYCLONE_IDL_FILES}
  INCLUDES ${CMAKE_SOURCE_DIR}/idl)
add_library(daf_msgs_cyclone STATIC)
target_link_libraries(daf_msgs_cyclone PRIVATE daf_msgs_cyclone_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(daf_msgs_cyclone PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

# The Cyclone side of the tests (modes in cyclone_peer.c).
add_executable(cyclone_peer cyclone_peer.c)
set_target_properties(cyclone_peer PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_compile_options(cyclone_peer PRIVATE -Wall -Wextra)
target_link_libraries(cyclone_peer PRIVATE daf_msgs_cyclone CycloneDDS::ddsc daf_warnings)

# A Cyclone agent that plays whole episodes against sim_bridge.
add_executable(cyclone_agent cyclone_agent.c)
set_target_properties(cyclone_agent PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_compile_options(cyclone_agent PRIVATE -Wall -Wextra)
target_link_libraries(cyclone_agent PRIVATE daf_msgs_cyclone CycloneDDS::ddsc)

add_executable(test_cyclone_interop test_cyclone_interop.cpp)
target_link_libraries(test_cyclone_interop PRIVATE daf_isolated_main daf_test_support daf_runtime daf_probe_pattern nlohmann_json::nlohmann_json daf_warnings)
target_compile_definitions(test_cyclone_interop PRIVATE
  DAF_BIN_DIR="$<TARGET_FILE_DIR:daf_probe_source>"
  CYCLONE_PEER_PATH="$<TARGET_FILE:cyclone_peer>"
  CYCLONE_AGENT_PATH="$<TARGET_FILE:cyclone_agent>"
  SIM_BRIDGE_PATH="$<TARGET_FILE:daf_sim_bridge>"
  DAF_SOURCE_DIR="${DAF_SOURCE_DIR}"
  INTEROP_XML="${CMAKE_SOURCE_DIR}/config/qos/cyclone_loopback.xml")
# The processes the tests start must be built with them.
add_dependencies(test_cyclone_interop cyclone_peer cyclone_agent daf_probe_source daf_sim_bridge)
gtest_discover_tests(test_cyclone_interop PROPERTIES LABELS interop TIMEOUT 120 DISCOVERY_TIMEOUT 30)

# The conformance kit (dafctl sim conform) against the Cyclone agent and the stack's agent side.
add_executable(test_conformance test_conformance.cpp)
target_link_libraries(test_conformance PRIVATE daf_isolated_main daf_test_support daf_warnings)
target_compile_definitions(test_conformance PRIVATE
  DAF_BIN_DIR="$<TARGET_FILE_DIR:dafctl>"
  CYCLONE_AGENT_PATH="$<TARGET_FILE:cyclone_agent>"
  DAF_SOURCE_DIR="${DAF_SOURCE_DIR}")
add_dependencies(test_conformance dafctl cyclone_agent daf_sim_bridge daf_sound_perception daf_vision_mapper daf_agent)
gtest_discover_tests(test_conformance PROPERTIES LABELS interop TIMEOUT 600 DISCOVERY_TIMEOUT 30)
