add_subdirectory(runtime)
add_subdirectory(audio)
add_subdirectory(probe_node)
