# Analysis (docs/design.md §4), in two libraries:
# - chutewave_classify: the thresholds, the spectrum and the regime classifier, on in-memory series,
#   and the estimates with errors (autocorrelation time, mean, slope, wave blocks, equilibration)
#   that a classifier with a third answer, "not enough data yet", can build on.
#   `chute` links it too: its settle test (engine/settle/) judges a run's windows with this one
#   classifier, so a change here rebuilds both binaries (their fingerprints say whether results moved).
# - chutewave_analysis: run files, spectrum files, metrics.json, the series that `estimate` reads
#   and the JSON it prints, and the chute-analyze command line.
add_library(chutewave_classify STATIC
  analysis_config.cpp
  autocorrelation.cpp
  classify.cpp
  equilibration.cpp
  span.cpp
  estimators.cpp
  spectrum.cpp
  student_t.cpp
  wave_blocks.cpp)
target_link_libraries(chutewave_classify PUBLIC chutewave_common PRIVATE PkgConfig::FFTW3 yaml-cpp)

add_library(chutewave_analysis
  cli.cpp
  estimate_report.cpp
  h5io.cpp
  metrics.cpp
  run_series.cpp
  series_input.cpp
  spectrum_file.cpp)
target_link_libraries(chutewave_analysis
  PUBLIC chutewave_classify chutewave_common chutewave_hash HDF5::HDF5 nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp)

add_executable(chute-analyze chute_analyze.cpp)
target_link_libraries(chute-analyze PRIVATE chutewave_analysis)
