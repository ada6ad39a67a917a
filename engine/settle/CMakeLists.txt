# When a run has settled (time.settle): its windows judged by the analysis classifier, and the
# agreement test between the last two.
add_library(chutewave_settle STATIC settle.cpp)
target_link_libraries(chutewave_settle
  PUBLIC chutewave_common chutewave_classify chutewave_config chutewave_observables
  PRIVATE nlohmann_json::nlohmann_json)
