# Particle state (structure of arrays) and stored springs: the ground floor, above common only.
add_library(chutewave_particles STATIC particles.cpp)
target_link_libraries(chutewave_particles PUBLIC chutewave_common)
