# One library per concern; executables in apps/ stay thin.
add_library(chutewave_common INTERFACE)
target_include_directories(chutewave_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
add_dependencies(chutewave_common chutewave_version_header)

# SHA-256 for provenance, shared by output and analysis.
add_library(chutewave_hash STATIC common/sha256.cpp)
target_link_libraries(chutewave_hash PUBLIC chutewave_common)

# Analysis links none of the simulation libraries (docs/design.md §4): it is built on its own
# (CHUTEWAVE_BUILD_SIM=OFF builds only it). Its classifier is also the simulation's (settle/).
add_subdirectory(analysis)

# The simulation's layers, lowest first: a library includes from its own layer and those below
# it, never from one above (checked by the ctest engine_layers, engine/check_layers.cmake).
# common is the ground under all of them; analysis stands on common alone, and the simulation's
# layers may use it (config reads its thresholds, settle its classifier).
set(CHUTEWAVE_LAYERS common analysis contact config particles neighbor walls observables settle
                     output setup integrator apps)
set(CHUTEWAVE_LAYERS ${CHUTEWAVE_LAYERS} PARENT_SCOPE)

if(CHUTEWAVE_BUILD_SIM)
  foreach(lib ${CHUTEWAVE_LAYERS})
    if(NOT lib STREQUAL "common" AND NOT lib STREQUAL "analysis")
      add_subdirectory(${lib})
    endif()
  endforeach()
endif()
