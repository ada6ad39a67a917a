# The chute executable (thin: arguments and exit codes; diagnostic.cpp formats its JSON line;
# `chute settle` replays a settle rule over a recorded run).
add_library(chutewave_apps INTERFACE)
add_executable(chute chute.cpp diagnostic.cpp)
target_link_libraries(chute PRIVATE chutewave_integrator chutewave_config chutewave_setup chutewave_settle
                                    nlohmann_json::nlohmann_json)
