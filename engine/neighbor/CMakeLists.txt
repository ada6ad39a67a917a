# The engine's cell grid, and the cell list + Verlet-skin neighbour list with contact history.
add_library(chutewave_neighbor STATIC cell_grid.cpp neighbor_list.cpp)
target_link_libraries(chutewave_neighbor PUBLIC chutewave_common chutewave_config chutewave_particles
                      OpenMP::OpenMP_CXX)
