# Physics tests of the engine (contact law, collisions, walls, periodic boundaries, neighbour
# search, determinism, guards). Each runs in seconds.
add_executable(test_engine
  test_contact_law.cpp test_collision.cpp test_walls.cpp test_periodic.cpp test_neighbor.cpp
  test_cell_grid.cpp
  test_determinism.cpp test_thread_blocks.cpp test_team_barrier.cpp test_run.cpp
  test_wall_designs.cpp test_wall_readings.cpp test_initial_state.cpp test_settle.cpp
  test_time_step.cpp)
target_link_libraries(test_engine PRIVATE chutewave_integrator chutewave_hash
                      nlohmann_json::nlohmann_json GTest::gtest_main)
# Passive OpenMP waiting: spinning threads starve on a shared machine (ctest runs tests in
# parallel).
gtest_discover_tests(test_engine DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=passive)
