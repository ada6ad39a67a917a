# Analysis library and chute-analyze (docs/design.md §4). Links none of the simulation libraries, so a
# change here never rebuilds `chute`, and `chute` changes never rebuild this.
add_library(chutewave_analysis
  analysis_config.cpp
  classify.cpp
  cli.cpp
  h5io.cpp
  run_series.cpp
  spectrum.cpp
  spectrum_file.cpp)
target_link_libraries(chutewave_analysis
  PUBLIC chutewave_common chutewave_hash HDF5::HDF5 nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::FFTW3 yaml-cpp)

add_executable(chute-analyze chute_analyze.cpp)
target_link_libraries(chute-analyze PRIVATE chutewave_analysis)
