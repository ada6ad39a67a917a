#pragma once
// Thresholds and window choices of the analysis (docs/design.md §4), read from the `analysis:`
// section of a study config. Every threshold is dimensionless in the run's d, g and sqrt(g d), so
// one set holds at any scale; only the transient `skip` is in seconds. Defaults and meanings are
// documented in docs/analysis.md.
#include <string>

namespace chutewave::analysis {

enum class WindowFunction { hann, blackman, rectangular };

struct AnalysisConfig {
  // Analysis window: from t0 + max(skip, skip_fraction * span) to the last sample, where t0 is
  // the first sample time and span the recorded duration.
  double skip = 0.0;           // s of transient left out
  double skip_fraction = 0.1;  // fraction of the recorded span left out
  WindowFunction window = WindowFunction::hann;
  int pad_factor = 8;  // FFT length >= pad_factor * samples (next power of two)
  // Classification.
  double final_window = 0.25;  // fraction of the analysis window at its end (velocity, T)
  // Accelerated if the mean flow acceleration -d<v_y>/dt over the last accel_window fraction of
  // the analysis window exceeds accel_slope * g. By momentum balance that is the walls carrying
  // less than (1 - accel_slope) of the weight; the window is long so that a held flow's wandering
  // mean speed (which averages out as 1/duration) is not mistaken for it (docs/analysis.md).
  double accel_window = 1.0;
  double accel_slope = 0.05;
  double jammed_speed = 0.1;     // jammed if |<v_y>| over the final window < this * sqrt(g d)
  double min_prominence = 50.0;  // peak power / median power around it, for a clear peak
  double oscillation_amplitude = 0.25;  // z_COM amplitude, in d, for a clear oscillation
  double decay_ratio = 0.5;  // last-window amplitude / largest earlier one, for sustained
  int windows = 5;           // successive windows for the amplitude history
  double min_periods = 2.0;  // periods of the peak frequency each window must hold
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
