# The fuzz targets (libFuzzer, clang only): a project of its own, built by
# ./daf test into build/fuzz with clang, AddressSanitizer and UBSan, from
# the sources of the parsers it exercises. Each target runs for a bounded
# time as a ctest, from its committed corpus (tests/fuzz/corpus/NAME);
# what it discovers goes to the build tree, never into the source tree.
cmake_minimum_required(VERSION 3.22)
project(daf_fuzz LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): configure with CXX=clang++")
endif()
set(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)
set(DAF_FUZZ_SECONDS 20 CACHE STRING "how long each fuzz target runs in ctest")

find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)
find_package(yaml-cpp REQUIRED)

set(sanitize -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
add_compile_options(-g -O1 ${sanitize} -fsanitize=fuzzer-no-link)
add_link_options(${sanitize})

add_subdirectory(${ROOT}/idl idl)
add_library(fuzz_parsers
  ${ROOT}/components/io/src/atomic_file.cpp
  ${ROOT}/components/audio/src/wav.cpp
  ${ROOT}/components/io/src/npy.cpp
  ${ROOT}/components/config/src/config.cpp
  ${ROOT}/components/runtime/src/message_validation.cpp
  ${ROOT}/tools/dafctl/launch_file.cpp)
target_include_directories(fuzz_parsers PUBLIC ${ROOT}/components/io/include ${ROOT}/components/audio/include ${ROOT}/components/config/include ${ROOT}/components/runtime/include ${ROOT}/components/taxonomy/include ${ROOT}/tools/dafctl)
target_link_libraries(fuzz_parsers PUBLIC daf_msgs yaml-cpp)

enable_testing()
foreach(name wav npy config launch messages)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE fuzz_parsers)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  # New inputs go to the build tree (the first directory); the committed corpus is only read.
  add_test(NAME fuzz.${name}
    COMMAND $<TARGET_FILE:fuzz_${name}> -max_total_time=${DAF_FUZZ_SECONDS} -rss_limit_mb=2048 -malloc_limit_mb=1024
      -timeout=10 -print_final_stats=1 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/found/${name}- ${CMAKE_CURRENT_BINARY_DIR}/found/${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/found/${name})
endforeach()
target_sources(fuzz_launch PRIVATE)
add_executable(fuzz_seeds make_seeds.cpp)
target_link_libraries(fuzz_seeds PRIVATE fuzz_parsers)
