# Tests of the analysis (issue 3): spectra and classifications of signals with known answers,
# the run/spectrum file formats, the study-config section and chute-analyze's exit codes.
add_executable(analysis_tests
  synthetic.cpp
  spectrum_test.cpp
  classify_test.cpp)
target_link_libraries(analysis_tests PRIVATE chutewave_analysis GTest::gtest_main HDF5::HDF5)
gtest_discover_tests(analysis_tests)
