# Pure contact law (header-only: inlined into the pair and wall loops) and the head-on
# collision integrated from it (derived constants, the dt bound).
add_library(chutewave_contact STATIC head_on_collision.cpp)
target_link_libraries(chutewave_contact PUBLIC chutewave_common)
