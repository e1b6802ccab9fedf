include(GoogleTest)

# A unit test: one GoogleTest executable per file, each test its own ctest entry.
function(daf_unit_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main GTest::gmock daf_warnings ${DAF_TEST_LIBS})
  gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)
endfunction()

set(DAF_TEST_LIBS daf_launch)
daf_unit_test(test_launch_file unit/test_launch_file.cpp)
daf_unit_test(test_supervisor unit/test_supervisor.cpp)
