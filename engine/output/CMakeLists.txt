# run.h5 / run.xdmf and checkpoint files (docs/design.md §3), HDF5 C API.
add_library(chutewave_output STATIC h5.cpp run_file.cpp checkpoint.cpp)
target_include_directories(chutewave_output PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(chutewave_output PUBLIC chutewave_common chutewave_hash chutewave_observables
                      PRIVATE ${HDF5_C_LIBRARIES})
