# Frames and conversions shared by every module (header only).
add_library(daf_geometry INTERFACE)
target_include_directories(daf_geometry INTERFACE include)
target_link_libraries(daf_geometry INTERFACE Eigen3::Eigen)
