# Signal processing without DDS: WAV I/O (STFT, Welch PSD and .npy come with the DAF issue).
add_library(daf_audio src/wav.cpp)
target_include_directories(daf_audio PUBLIC include)
target_link_libraries(daf_audio PRIVATE daf_warnings)
