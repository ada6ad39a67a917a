# When a run has its answer (time.settle): the run so far classified by the analysis classifier
# at every check, until its regime is decided.
add_library(chutewave_settle STATIC settle.cpp)
target_link_libraries(chutewave_settle
  PUBLIC chutewave_common chutewave_classify chutewave_config chutewave_observables
  PRIVATE nlohmann_json::nlohmann_json)
