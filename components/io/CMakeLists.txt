# Files without DDS: whole files written atomically (their folders made
# first) and NumPy .npy arrays.
add_library(daf_io src/atomic_file.cpp src/npy.cpp)
target_include_directories(daf_io PUBLIC include)
target_link_libraries(daf_io PRIVATE daf_warnings)
