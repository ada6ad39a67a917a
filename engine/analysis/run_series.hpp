#pragma once
// The parts of a run file (docs/design.md §3, format "chutewave-run/1") that the analysis reads.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analysis/analysis_config.hpp"

namespace chutewave::analysis {

inline constexpr const char* run_format = "chutewave-run/1";

struct RunSeries {
  std::string path;
  // Root attributes.
  double d = 0.0;  // nominal diameter, m
  double g = 0.0;  // gravity magnitude, m/s^2
  std::int64_t seed = 0;
  double phi_actual = 0.0;
  std::string wall_lo, wall_hi;
  std::string wall_lo_params, wall_hi_params;  // JSON objects (run.h5 wall_*_params); may be empty
  std::string config_yaml;                     // resolved run config ("" if absent)
  std::optional<double> phi_target;  // particles.phi (or particles.initial.phi) of config_yaml
  std::string initial_state;  // JSON object (run.h5 initial_state) of a state from a file, or ""
  // time.settle's record (run.h5 settle, JSON) of a run with a settle rule, or "".
  std::string settle;
  std::optional<bool> settled;  // whether its regime was decided before settle.max
  // /series, one value per sample.
  std::vector<double> t;
  std::vector<double> com_z;  // z component of /series/com
  std::vector<double> vel_y;  // y component of /series/vel (mean flow velocity; flow along -y)
  std::vector<double> temperature_lo, temperature_hi;
};

// Reads and checks a run file: format attribute, d > 0, g > 0, /series/t strictly increasing and
// uniformly sampled, the other series of matching length, and no NaN or infinity anywhere in
// what is read. Throws InputError naming the file and what is wrong.
RunSeries read_run_series(const std::string& path);

// Short wall code of docs/design.md §5: flat-rough -> FR, bumpy-smooth -> BS; other kinds verbatim.
std::string wall_code(const std::string& kind);

}  // namespace chutewave::analysis
