#pragma once
// metrics.json of chute-analyze classify (docs/design.md §4), from a run, its peak and its
// classification.
#include <nlohmann/json.hpp>

#include "analysis/classify.hpp"

namespace chutewave::analysis {

// metrics.json (docs/design.md §4): walls, phi, phi_target, seed, regime, frequency_hz,
// scaled_frequency, amplitude_m, mean_vy_final, temperature_lo_final, temperature_hi_final,
// the windows, the thresholds and every criterion with its value and threshold.
nlohmann::json metrics_json(const RunSeries& run, const Spectrum& peak, const AnalysisConfig& c,
                            const Classification& k);

}  // namespace chutewave::analysis
