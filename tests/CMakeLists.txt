# GoogleTest suites, one directory per part; ctest runs them all.
add_subdirectory(analysis)
if(CHUTEWAVE_BUILD_SIM)
  add_subdirectory(config)
  add_subdirectory(engine)
  add_subdirectory(output)
endif()
