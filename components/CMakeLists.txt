add_subdirectory(runtime)
add_subdirectory(audio)
add_subdirectory(geometry)
add_subdirectory(probe_node)
