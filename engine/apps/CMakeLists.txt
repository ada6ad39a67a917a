# The chute executable (thin: arguments and exit codes).
add_library(chutewave_apps INTERFACE)
add_executable(chute chute.cpp)
target_link_libraries(chute PRIVATE chutewave_integrator chutewave_config chutewave_setup)
