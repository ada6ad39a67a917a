# Tests of the observables and of the run/checkpoint files (GoogleTest, run by ctest).
add_executable(output_tests observables_test.cpp output_test.cpp)
target_include_directories(output_tests PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(output_tests PRIVATE chutewave_output chutewave_observables ${HDF5_C_LIBRARIES}
                      GTest::gtest_main)
# h5py cross-check script (docs/design.md §3 layout), run by the tests under Debian's python.
target_compile_definitions(output_tests PRIVATE
                           CHUTEWAVE_CHECK_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/check_run_h5.py")
gtest_discover_tests(output_tests)

# Batch config loader for the fuzz test of tests/robustness: loads many configs in one process
# (exit 2 semantics per file), so 1000+ mutations take seconds instead of 1000 process starts.
if(TARGET chutewave_config)
  add_executable(chute-config-fuzz config_fuzz.cpp)
  target_link_libraries(chute-config-fuzz PRIVATE chutewave_config chutewave_common)
endif()
