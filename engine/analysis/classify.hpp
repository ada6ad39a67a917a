#pragma once
// Regime of a run (docs/design.md §4), tested in this order: accelerated, jammed, oscillatory,
// decaying, steady. Every quantity is made dimensionless with the run's d, g and sqrt(g d)
// before it meets its threshold.
#include <string>
#include <vector>

#include "analysis/analysis_config.hpp"
#include "analysis/run_series.hpp"
#include "analysis/spectrum.hpp"

namespace chutewave::analysis {

// One test of the classification: the value measured, the threshold it was held against, how
// they are compared, and whether the test passed.
struct Criterion {
  std::string name;
  double value = 0.0;
  double threshold = 0.0;
  std::string rule;  // e.g. "value > threshold"
  std::string meaning;
  bool met = false;
};

struct Classification {
  std::string regime;  // accelerated | jammed | oscillatory | decaying | steady
  AnalysisWindow window;
  std::size_t final_first = 0, final_count = 0;  // final window, indices into the series
  double final_t_start = 0.0;
  double mean_vy_final = 0.0;                    // m/s
  double slope_vy_final = 0.0;                   // m/s^2
  std::size_t accel_first = 0, accel_count = 0;  // acceleration window, indices into the series
  double accel_t_start = 0.0;
  double slope_vy_accel = 0.0;  // m/s^2, least-squares slope of <v_y> over the acceleration window
  double temperature_lo_final = 0.0, temperature_hi_final = 0.0;  // m^2/s^2
  std::vector<WindowPeak> windows;   // dominant z_COM peak of each successive window
  std::size_t strongest_window = 0;  // index of the window with the largest amplitude
  int parts = 0;                     // number of successive windows used
  std::vector<Criterion> criteria;   // in the order they were tested
};

// Classifies a run. The tests use the amplitude history of successive parts of the analysis
// window (window_peaks); dominant_hz, the peak of the whole window's spectrum (0 if none), only
// sets how many parts there are: analysis.windows, or fewer (at least 2) if the window holds
// fewer than windows x min_periods periods of it.
Classification classify(const RunSeries& run, const AnalysisConfig& c, double dominant_hz);

}  // namespace chutewave::analysis
