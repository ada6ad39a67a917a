# Config parsing/validation/derivation, random packings and particles files (GoogleTest).
add_executable(config_tests test_config.cpp test_packing.cpp test_csv.cpp test_wall_config.cpp
                            test_initial_state.cpp)
target_link_libraries(config_tests PRIVATE chutewave_config chutewave_particles chutewave_setup
                      chutewave_walls chutewave_output chutewave_hash nlohmann_json::nlohmann_json
                      GTest::gtest_main)
gtest_discover_tests(config_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
