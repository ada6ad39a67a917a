# Run config: YAML parsing, validation, derived constants, resolved YAML (docs/design.md §2).
add_library(chutewave_config STATIC parse.cpp validate.cpp derive.cpp schedule.cpp emit.cpp
                                     wall_grammar.cpp)
target_link_libraries(chutewave_config PUBLIC chutewave_common chutewave_classify chutewave_contact
                      PRIVATE yaml-cpp nlohmann_json::nlohmann_json)
