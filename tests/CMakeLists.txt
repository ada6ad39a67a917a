# GoogleTest suites, one directory per part; ctest runs them all.
add_subdirectory(analysis)
if(CHUTEWAVE_BUILD_SIM)
  add_subdirectory(config)
  add_subdirectory(engine)
  add_subdirectory(output)
endif()

# The engine's layer order (engine/CMakeLists.txt): no library includes from a layer above it.
add_test(NAME engine_layers
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}/engine "-DLAYERS=${CHUTEWAVE_LAYERS}"
                 -P ${PROJECT_SOURCE_DIR}/engine/check_layers.cmake)
# The check itself: on a tree where low/a.hpp includes high/b.hpp it must fail and name both
# (and pass over the includes that keep to the order).
add_test(NAME engine_layers_upward
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/layers/fixture "-DLAYERS=low;high"
                 -P ${PROJECT_SOURCE_DIR}/engine/check_layers.cmake)
set_tests_properties(engine_layers_upward PROPERTIES WILL_FAIL TRUE)
add_test(NAME engine_layers_upward_named
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/layers/fixture "-DLAYERS=low;high"
                 -P ${PROJECT_SOURCE_DIR}/engine/check_layers.cmake)
set_tests_properties(engine_layers_upward_named PROPERTIES
                     PASS_REGULAR_EXPRESSION "low/a.hpp includes high/b.hpp"
                     FAIL_REGULAR_EXPRESSION "low/c.hpp|high/b.hpp includes")
