#pragma once
// Thresholds and window choices of the analysis (docs/design.md §4), read from the `analysis:`
// section of a study config. Every threshold is dimensionless in the run's d, g and sqrt(g d), so
// one set holds at any scale; only the transient `skip` is in seconds. Defaults and meanings are
// documented in docs/analysis.md.
#include <string>

namespace chutewave::analysis {

enum class WindowFunction { hann, blackman, rectangular };

struct AnalysisConfig {
  // The analysed span starts at the end of the transient found from the series itself
  // (span.hpp), never before skip seconds after the first sample.
  double skip = 0.0;
  WindowFunction window = WindowFunction::hann;
  int pad_factor = 8;  // FFT length >= pad_factor * samples (next power of two)
  // Estimates (docs/analysis.md, "Estimates with errors"): no criterion is decided from an
  // estimate over fewer than min_n_eff independent samples, nor from fewer than min_blocks blocks
  // of `block` seconds (the wave's amplitude, its trend and its frequency are measured block by
  // block, so that a longer span narrows their intervals without moving their values).
  double min_n_eff = 50.0;
  double block = 1.0;  // s
  int min_blocks = 5;
  // Classification. Accelerated if the mean flow acceleration -d<v_y>/dt over the span exceeds
  // accel_slope * g: by momentum balance the walls carry less than (1 - accel_slope) of the weight.
  double accel_slope = 0.05;
  double jammed_speed = 0.1;            // jammed if |<v_y>| < this * sqrt(g d)
  double min_prominence = 50.0;         // peak power / median power around it, for a clear line
  double oscillation_amplitude = 0.25;  // no wave below this z_COM amplitude (in d) without a line
  // decaying if the amplitude would fall to decay_ratio of itself within the span; a block whose
  // amplitude is below decay_ratio of the median block's counts as collapsed
  double decay_ratio = 0.5;
  bool operator==(const AnalysisConfig&) const = default;
};

// Parses the `analysis:` mapping of a study config given as YAML text; other top-level keys are
// ignored, unknown keys inside `analysis` are errors. Throws InputError naming origin, key,
// value and the valid range.
AnalysisConfig parse_analysis_config(const std::string& yaml_text, const std::string& origin);
AnalysisConfig load_analysis_config(const std::string& path);

// Range checks, shared by the parser and by code that builds the struct directly.
void validate(const AnalysisConfig& c, const std::string& origin);

const char* to_string(WindowFunction w);

}  // namespace chutewave::analysis
