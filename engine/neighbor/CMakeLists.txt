# Cell list + Verlet-skin neighbour list with contact history.
add_library(chutewave_neighbor STATIC neighbor_list.cpp)
target_link_libraries(chutewave_neighbor PUBLIC chutewave_common chutewave_config chutewave_particles
                      OpenMP::OpenMP_CXX)
