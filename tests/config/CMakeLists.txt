# Config parsing/validation/derivation, random packings and particles files (GoogleTest).
add_executable(config_tests test_config.cpp test_packing.cpp test_csv.cpp test_wall_config.cpp
                            test_initial_state.cpp test_wall_grammar.cpp)
target_link_libraries(config_tests PRIVATE chutewave_config chutewave_particles chutewave_setup
                      chutewave_walls chutewave_output chutewave_hash nlohmann_json::nlohmann_json
                      GTest::gtest_main)
gtest_discover_tests(config_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# `chute walls --json`: the grammar the workflow reads is the committed file; a bad wall exits 2
# naming the key.
set(CHECK_WALLS ${CMAKE_CURRENT_SOURCE_DIR}/check_walls.cmake)
add_test(NAME chute_walls.grammar_is_the_committed_file
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:chute> "-DARGS=walls;--json" -DEXPECT_CODE=0
          -DSAME_AS=${PROJECT_SOURCE_DIR}/workflows/schemas/wall_grammar.json -P ${CHECK_WALLS})
add_test(NAME chute_walls.bad_wall_exits_2
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:chute>
          "-DARGS=walls;--json;{geometry: bumpy, friction: 0, lattice: random, target_coverage: 0.9}"
          -DEXPECT_CODE=2
          "-DEXPECT_TEXT=wall.target_coverage = 0.9 is out of range; valid: 0 < wall.target_coverage <= 0.85"
          -P ${CHECK_WALLS})
add_test(NAME chute_walls.unknown_name_exits_2
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:chute> "-DARGS=walls;--json;bumpy-rough"
          -DEXPECT_CODE=2 "-DEXPECT_TEXT=unknown wall kind 'bumpy-rough'; valid: flat-rough, bumpy-smooth"
          -P ${CHECK_WALLS})
add_test(NAME chute_walls.named_wall_resolves
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:chute> "-DARGS=walls;--json;bumpy-smooth"
          -DEXPECT_CODE=0 "-DEXPECT_TEXT=\"label\": \"bumpy-smooth\"" -P ${CHECK_WALLS})
