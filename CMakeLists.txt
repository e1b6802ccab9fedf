cmake_minimum_required(VERSION 3.22)
project(daf_stack VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# ---- dependencies: every one a Debian 12 package (see ./daf setup) ----
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Ceres REQUIRED)
find_package(ompl REQUIRED)
find_package(Boost REQUIRED COMPONENTS serialization filesystem system)
find_package(Torch REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(embree 3 REQUIRED)
find_package(CycloneDDS REQUIRED)   # interoperability tests only
find_package(Threads REQUIRED)

# Warnings for our own code (generated code gets none: it is not ours to fix).
add_library(daf_warnings INTERFACE)
target_compile_options(daf_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
  -Wcast-align -Woverloaded-virtual -Wnull-dereference -Wformat=2>
  $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -Wpedantic>)
if(DAF_WERROR)
  target_compile_options(daf_warnings INTERFACE -Werror)
endif()

# Where processes find their default config (overridable at run time).
set(DAF_SOURCE_DIR ${CMAKE_SOURCE_DIR})

enable_testing()

add_subdirectory(idl)
add_subdirectory(components)
add_subdirectory(sim_bridge)
add_subdirectory(agent)
add_subdirectory(tools)
add_subdirectory(python)
add_subdirectory(tests)
