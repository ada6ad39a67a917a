# Observables of docs/design.md §3 (series rows, profiles, snapshots): pure functions of the state.
add_library(chutewave_observables STATIC observables.cpp)
target_link_libraries(chutewave_observables PUBLIC chutewave_common)
