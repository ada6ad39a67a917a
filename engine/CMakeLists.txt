# One library per concern; executables in apps/ stay thin.
add_library(chutewave_common INTERFACE)
target_include_directories(chutewave_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
add_dependencies(chutewave_common chutewave_version_header)

# SHA-256 for provenance, shared by output and analysis.
add_library(chutewave_hash STATIC common/sha256.cpp)
target_link_libraries(chutewave_hash PUBLIC chutewave_common)

# Analysis links none of the simulation libraries (design §4): it is built on its own.
add_subdirectory(analysis)

if(CHUTEWAVE_BUILD_SIM)
  foreach(lib config particles contact neighbor walls observables output integrator apps)
    add_subdirectory(${lib})
  endforeach()
endif()
