# Velocity Verlet and the run loop (records, checkpoints, signals, progress).
add_library(chutewave_integrator STATIC simulation.cpp guards.cpp skin_policy.cpp energies.cpp
                                        step_kernels.cpp thread_blocks.cpp team_barrier.cpp run.cpp)
target_link_libraries(chutewave_integrator
  PUBLIC chutewave_common chutewave_contact chutewave_neighbor chutewave_walls chutewave_particles
         chutewave_setup chutewave_config chutewave_observables chutewave_output chutewave_settle
         OpenMP::OpenMP_CXX)
