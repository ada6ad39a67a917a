#pragma once
// The analysed span of a run (docs/analysis.md, "Estimates with errors"): from the end of its
// transient to its last sample. The transient's end t_eq is found from the mean flow velocity
// <v_y>(t) itself, by the rule of the most effective samples (equilibration.hpp), no earlier than
// analysis.skip and no later than halfway through the rest: a series that never equilibrates (a
// free fall's <v_y> is a ramp) still keeps half its record.
#include <cstddef>
#include <string>
#include <vector>

#include "analysis/analysis_config.hpp"

namespace chutewave::analysis {

// The samples [first, first + count) of a series analysed, and how they were chosen.
struct AnalysisWindow {
  std::size_t first = 0, count = 0;
  double t_start = 0.0, t_end = 0.0;  // times of the first and last sample used, s
  double skip_used = 0.0;             // t_start less the first recorded sample's time, s
  double t_eq_s = 0.0;                // the same: the end of the transient, from the first sample
  // How t_eq was found: the effective samples (n / tau) of <v_y> over the span, its tau (samples),
  // the candidates' spacing (samples), and whether the halfway cap or a constant <v_y> decided it.
  double eq_n_eff = 0.0, eq_tau = 1.0;
  std::size_t eq_step = 1;
  bool eq_capped = false, eq_constant = false;
};

// Fewest samples an analysed span may hold.
inline constexpr std::size_t min_window_samples = 16;
std::size_t min_analysis_samples(const AnalysisConfig& c);

// The span of a run sampled at times t with mean flow velocity vel_y; throws InputError (naming
// `where`) if fewer than min_analysis_samples remain after analysis.skip.
AnalysisWindow analysis_window(const std::vector<double>& t, const std::vector<double>& vel_y,
                               const AnalysisConfig& c, const std::string& where);

}  // namespace chutewave::analysis
