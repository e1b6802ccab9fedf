# The categories and materials, defined once (header only).
add_library(daf_taxonomy INTERFACE)
target_include_directories(daf_taxonomy INTERFACE include)
