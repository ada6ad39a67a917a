# Flat-rough and bumpy-smooth walls (analytic contact search, no neighbour list).
add_library(chutewave_walls STATIC walls.cpp)
target_link_libraries(chutewave_walls PUBLIC chutewave_common chutewave_contact chutewave_particles)
