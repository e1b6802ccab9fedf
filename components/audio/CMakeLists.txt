# Signal processing without DDS: WAV files, the STFT and Welch PSD features
# (equal to scipy's, by a transform of their own: no FFTW), as .npy arrays
# (daf_io).
add_library(daf_audio src/wav.cpp src/spectral.cpp src/features.cpp)
target_include_directories(daf_audio PUBLIC include)
target_link_libraries(daf_audio PUBLIC daf_io Threads::Threads PRIVATE daf_warnings)
# The feature loops are the DAF's hot path: let the compiler vectorise them fully.
# -fno-math-errno: sqrt vectorises (no errno on a negative argument, which a
# squared magnitude never is); no -ffast-math, so the results stay scipy's;
# -ffp-contract=off: no FMA in the AVX-512 path that AVX2 and SSE2 lack, so
# every path gives the same bits; -Wno-psabi: the helpers that return vectors
# are always inlined, so no call passes one across an ABI.
set_source_files_properties(src/spectral.cpp PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno;-ffp-contract=off;-Wno-psabi")
