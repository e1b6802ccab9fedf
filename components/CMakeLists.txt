add_subdirectory(runtime)
add_subdirectory(probe_node)
