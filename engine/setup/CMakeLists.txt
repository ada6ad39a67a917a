# Initial states (docs/design.md §2): random packings and particles read from files, above walls/ and
# output/. read_last_snapshot() comes from the output library (an .h5 run or checkpoint as
# initial state); the bumpy wall lattice from the walls library, so packings fill the hollows
# between its spheres exactly as the engine places them.
add_library(chutewave_setup STATIC packing.cpp initial.cpp transform.cpp)
target_link_libraries(chutewave_setup PUBLIC chutewave_common chutewave_particles chutewave_config
                      chutewave_output
                      PRIVATE chutewave_walls chutewave_neighbor chutewave_hash
                              nlohmann_json::nlohmann_json)
