# Walls (analytic contact search, no neighbour list): one file per geometry, WallSet over both.
add_library(chutewave_walls STATIC walls.cpp flat_wall.cpp bumpy_wall.cpp random_layer.cpp)
target_link_libraries(chutewave_walls PUBLIC chutewave_common chutewave_contact chutewave_config
                                             chutewave_particles chutewave_neighbor)
