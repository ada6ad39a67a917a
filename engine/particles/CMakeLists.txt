# Particle state, random packings and particles read from files (design §2).
add_library(chutewave_particles STATIC packing.cpp initial.cpp transform.cpp)
# read_last_snapshot() comes from the output library (an .h5 run or checkpoint as initial state);
# the bumpy wall lattice from the walls library, so packings fill the hollows between its spheres
# exactly as the engine places them. (walls links particles back: a cycle of static libraries,
# which CMake resolves by repeating them on the link line.)
target_link_libraries(chutewave_particles PUBLIC chutewave_common chutewave_config chutewave_output
                      PRIVATE chutewave_walls chutewave_hash nlohmann_json::nlohmann_json)
