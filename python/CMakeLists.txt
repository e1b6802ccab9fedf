# The Python package `daf` (docs/python.md): one extension module per
# concern, so `import daf.sim` loads no LibTorch and `import daf.dds` no
# simulator. Built into ${CMAKE_BINARY_DIR}/python/daf: PYTHONPATH=build/<preset>/python.
# Debian's interpreter, whose python3-numpy the modules are built against
# (the python3 first on PATH may be another one).
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the package is built for")
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)

set(DAF_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
set(DAF_PYTHON_DIR ${DAF_PYTHON_DIR} PARENT_SCOPE)

add_library(daf_python_support STATIC src/arrays.cpp src/json_objects.cpp src/fftw_safety.cpp)
target_include_directories(daf_python_support PUBLIC src)
target_link_libraries(daf_python_support PUBLIC pybind11::headers Python::Module daf_audio nlohmann_json::nlohmann_json
  fftw3_threads fftw3f_threads fftw3 fftw3f PRIVATE daf_warnings)

function(daf_python_module name)
  pybind11_add_module(${name} MODULE ${ARGN})
  target_link_libraries(${name} PRIVATE daf_python_support daf_warnings)
  set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${DAF_PYTHON_DIR}/daf)
endfunction()

daf_python_module(_features src/features_module.cpp)
target_link_libraries(_features PRIVATE daf_audio)
daf_python_module(_sim src/sim_module.cpp)
target_link_libraries(_sim PRIVATE daf_sim daf_config daf_io)
target_compile_definitions(_sim PRIVATE DAF_SIM_CONFIG_DIR="${DAF_SOURCE_DIR}/config/sim")
daf_python_module(_model src/model_module.cpp)
target_link_libraries(_model PRIVATE daf_model daf_config daf_io)
target_compile_definitions(_model PRIVATE DAF_SOURCE_DIR="${DAF_SOURCE_DIR}")
daf_python_module(_dds src/dds_module.cpp)
target_link_libraries(_dds PRIVATE daf_runtime daf_config)

# The pure-Python part, copied beside the extensions at every build.
set(py_files __init__.py sim.py features.py model.py env.py dds.py)
set(copied)
foreach(f ${py_files})
  if(f STREQUAL "__init__.py")
    configure_file(daf/${f} ${DAF_PYTHON_DIR}/daf/${f} @ONLY)
  else()
    add_custom_command(OUTPUT ${DAF_PYTHON_DIR}/daf/${f}
      COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/daf/${f} ${DAF_PYTHON_DIR}/daf/${f}
      DEPENDS daf/${f})
    list(APPEND copied ${DAF_PYTHON_DIR}/daf/${f})
  endif()
endforeach()
add_custom_target(daf_python ALL DEPENDS ${copied} _features _sim _model _dds)

# The tests (label python): pytest from Debian's python3-pytest, each file a ctest test.
# Under the sanitizer preset the interpreter needs ASan's runtime loaded first
# (and its exit-time leaks are the interpreter's, not ours).
set(sanitizer_env)
if(CMAKE_CXX_FLAGS MATCHES "sanitize=address")
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan_lib OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE ubsan_lib OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(sanitizer_env "LD_PRELOAD=${asan_lib}:${ubsan_lib};ASAN_OPTIONS=detect_leaks=0")
endif()
file(MAKE_DIRECTORY ${DAF_PYTHON_DIR}/pytest)  # pytest makes --basetemp, not its parent
foreach(t features sim env vector_env model dds examples)
  add_test(NAME python.${t}
    # A temporary folder of its own: pytest's shared /tmp/pytest-of-USER would be
    # pruned by one test while another runs beside it.
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider --basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest/${t}
      ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${t}.py)
  # The multi-process ones also count as integration tests (the flakiness benchmark runs that label).
  set(labels python)
  if(t STREQUAL "dds" OR t STREQUAL "examples")
    list(APPEND labels integration)
  endif()
  set_tests_properties(python.${t} PROPERTIES LABELS "${labels}" TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${DAF_PYTHON_DIR};DAFCTL=$<TARGET_FILE:dafctl>;DAF_SIM_BRIDGE=$<TARGET_FILE:daf_sim_bridge>;DAF_SOURCE_DIR=${DAF_SOURCE_DIR};OMP_NUM_THREADS=1;${sanitizer_env}")
endforeach()
