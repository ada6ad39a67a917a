#pragma once
// What `chute-analyze estimate` prints (docs/analysis.md, "Estimates with errors"): every
// estimator of estimators.hpp, wave_blocks.hpp and equilibration.hpp over one span of a series,
// as JSON (format "chutewave-estimate/1").
#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>

#include "analysis/equilibration.hpp"
#include "analysis/estimators.hpp"
#include "analysis/series_input.hpp"
#include "analysis/wave_blocks.hpp"

namespace chutewave::analysis {

inline constexpr const char* estimate_format = "chutewave-estimate/1";

struct EstimateRequest {
  std::size_t first = 0;             // the span [first, first + count) of the series
  std::optional<std::size_t> count;  // default: to the end
  EstimatorOptions estimators;
  BlockOptions blocks;
  EquilibrationOptions equilibration;
};

// An estimate as JSON: value, standard_error, half_width, lower, upper, confidence, dof, n, n_eff,
// tau, tau_s, check_standard_error, enough, reason (NaN as null).
nlohmann::json estimate_json(const Estimate& e);

// Throws InputError (naming --first / --count, or the block length) for a span outside the
// series, shorter than 3 samples, or blocks of fewer than 4 samples.
nlohmann::json estimate_report(const SeriesInput& s, const EstimateRequest& r);

}  // namespace chutewave::analysis
