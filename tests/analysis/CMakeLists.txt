# Tests of the analysis (issue 3): spectra and classifications of signals with known answers,
# the run/spectrum file formats, the study-config section and chute-analyze's exit codes; the
# estimates with errors (issue 35) on series with known tau, coverage, amplitude and transient.
add_executable(analysis_tests
  synthetic.cpp
  spectrum_test.cpp
  classify_test.cpp
  config_test.cpp
  run_file_test.cpp
  cli_test.cpp
  initial_state_test.cpp
  estimators_test.cpp
  wave_blocks_test.cpp
  equilibration_test.cpp
  estimate_cli_test.cpp)
target_link_libraries(analysis_tests PRIVATE chutewave_analysis GTest::gtest_main HDF5::HDF5)
gtest_discover_tests(analysis_tests)

# The executable itself: exit code 2 and a message naming the file for bad input.
add_test(NAME chute_analyze.missing_run_exits_2
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:chute-analyze>
          "-DARGS=spectrum;/nonexistent/run.h5;--out;/tmp/chutewave-never-written.h5"
          -DEXPECT_CODE=2 "-DEXPECT_TEXT=/nonexistent/run.h5: file not found"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_exit.cmake)
add_test(NAME chute_analyze.version_exits_0
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:chute-analyze> -DARGS=--version -DEXPECT_CODE=0
          -DEXPECT_TEXT=chute-analyze -P ${CMAKE_CURRENT_SOURCE_DIR}/check_exit.cmake)
