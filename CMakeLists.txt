cmake_minimum_required(VERSION 3.25)
project(chutewave VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CHUTEWAVE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(CHUTEWAVE_BUILD_SIM "Build the simulation engine (chute)" ON)

# Warnings on and clean for every target of ours.
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# Code generation, none of which changes a result: sqrt() as one instruction without the errno
# branch (nothing reads errno); no floating-point traps (nothing enables them), so compares and
# selects become branch-free and the loops vectorise; no contraction of a * b + c into a fused
# multiply-add, which the AVX-512 clones (engine/integrator/step_kernels.hpp) would otherwise use
# and so round differently from the baseline build.
set(CHUTEWAVE_CODEGEN_FLAGS -fno-math-errno -fno-trapping-math -ffp-contract=off)
add_compile_options(${CHUTEWAVE_CODEGEN_FLAGS})
string(JOIN " " CHUTEWAVE_CODEGEN_FLAGS_TEXT ${CHUTEWAVE_CODEGEN_FLAGS})

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)

# Version and git commit (with dirty flag) for provenance, refreshed at every build.
add_custom_target(chutewave_version_header
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/chutewave_version.hpp
          -DVERSION=${PROJECT_VERSION} -DCOMPILER=${CMAKE_CXX_COMPILER_ID}-${CMAKE_CXX_COMPILER_VERSION}
          "-DFLAGS=${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_RELEASE} ${CHUTEWAVE_CODEGEN_FLAGS_TEXT}"
          -P ${CMAKE_SOURCE_DIR}/engine/version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/chutewave_version.hpp)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_subdirectory(engine)

if(CHUTEWAVE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
