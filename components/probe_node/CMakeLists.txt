# Transport probes: a source, a relay and a sink of checkable messages.
add_library(daf_probe_pattern probe_pattern.cpp)
target_include_directories(daf_probe_pattern PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(daf_probe_pattern PUBLIC daf_runtime PRIVATE daf_warnings)

foreach(name source relay sink)
  add_executable(daf_probe_${name} probe_${name}.cpp)
  target_link_libraries(daf_probe_${name} PRIVATE daf_probe_pattern daf_runtime daf_io nlohmann_json::nlohmann_json daf_warnings)
endforeach()
