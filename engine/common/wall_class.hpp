// A wall's class, the two-letter code the tables and figures group walls by: flat or bumpy, rough
// (friction > 0) or smooth. One table for the engine's wall grammar (config/wall_grammar.cpp,
// printed by `chute walls --json`) and for chute-analyze, which may use nothing above common/.
#pragma once

#include <string_view>
#include <vector>

namespace chutewave {

struct WallClassRule {
  std::string_view code;
  std::string_view geometry;
  bool rough;
  std::string_view meaning;
};

inline const std::vector<WallClassRule>& wall_classes() {
  static const std::vector<WallClassRule> classes{
      {"FR", "flat", true, "flat, friction > 0"},
      {"FS", "flat", false, "flat, friction 0"},
      {"BR", "bumpy", true, "bumpy, friction > 0"},
      {"BS", "bumpy", false, "bumpy, friction 0"},
  };
  return classes;
}

// The class of a wall of this geometry ("flat" or "bumpy") and friction; empty for an unknown
// geometry.
inline std::string_view wall_class_code(std::string_view geometry, double friction) {
  for (const auto& k : wall_classes())
    if (k.geometry == geometry && k.rough == (friction > 0.0)) return k.code;
  return {};
}

}  // namespace chutewave
