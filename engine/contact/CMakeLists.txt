# Pure contact law (header-only: inlined into the pair and wall loops).
add_library(chutewave_contact INTERFACE)
target_link_libraries(chutewave_contact INTERFACE chutewave_common)
