#pragma once
// Estimates with errors over a span of a uniformly sampled series (docs/analysis.md, "Estimates
// with errors"): the mean and the least-squares slope, each with a standard error that allows for
// the autocorrelation of the samples, a 95 % interval, and the number of independent samples it
// rests on, so that a decision can refuse to be made from too few.
#include <cstddef>
#include <limits>
#include <span>
#include <string>

#include "analysis/autocorrelation.hpp"

namespace chutewave::analysis {

// Fewest effective independent samples n / tau an estimate over samples may rest on. Below it
// tau itself is biased low by about 10 / n_eff (the window of ~5 tau shares the one mean
// removed) and its own relative error sqrt(2 (2M + 1) / n) exceeds 20 %; 50 is emcee's
// threshold for trusting tau (a series longer than 50 tau, Foreman-Mackey et al. 2013).
inline constexpr double default_min_n_eff = 50.0;

// Two-sided level of the interval.
inline constexpr double default_confidence = 0.95;

// A value with its error. For an estimate over samples the unit of n, n_eff and tau is one
// sample; for one over blocks (wave_blocks.hpp) it is one block, taken as independent (tau = 1).
struct Estimate {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double value = nan;
  double standard_error = nan;
  double half_width = nan;  // t_{(1 + confidence) / 2, dof} x standard_error
  double confidence = default_confidence;
  double dof = nan;                   // effective degrees of freedom of standard_error
  std::size_t n = 0;                  // samples (or blocks) used
  double n_eff = nan;                 // n / max(tau, 1): effective independent samples
  double tau = nan;                   // integrated autocorrelation time, in samples (or blocks)
  double tau_s = nan;                 // the same in seconds
  double check_standard_error = nan;  // the other method's standard error (batch means), or NaN
  // false when the estimate rests on too few independent samples (or has no error at all);
  // reason then says why, in words with the numbers.
  bool enough = false;
  std::string reason;
  double lower() const { return value - half_width; }
  double upper() const { return value + half_width; }
  bool contains(double v) const { return v >= lower() && v <= upper(); }
};

struct EstimatorOptions {
  double window_c = sokal_window_c;  // Sokal's window constant (autocorrelation.hpp)
  double min_n_eff = default_min_n_eff;
  double confidence = default_confidence;
  std::size_t check_batches = 20;  // batches of the batch-means check (autocorrelation.hpp)
};

// Mean of x (samples dt apart) with the error of an autocorrelated series: var(mean) =
// sum_{|k| <= M} C(k) / (n - (2M + 1)), M Sokal's window, with tau floored at 1, and
// dof = n / (2M + 1) - 1. With M = 0 these are the textbook s^2 / n and n - 1. Needs n >= 2.
// The series is taken as stationary: a trend adds to the error (the slope estimates it).
Estimate mean_estimate(std::span<const double> x, double dt, const EstimatorOptions& o = {});

// Least-squares slope of x against time (samples dt apart), per second, with the error of
// autocorrelated residuals: var(slope) = sum_{|k| <= M} C_r(k) n / (n - 2 (2M + 1)) / S_tt, C_r
// the residuals' autocovariance, M their window, S_tt = sum (t_i - tbar)^2, and
// dof = n / (2M + 1) - 2. With M = 0 this is the ordinary least-squares error with n - 2
// degrees of freedom. Needs n >= 3.
Estimate slope_estimate(std::span<const double> x, double dt, const EstimatorOptions& o = {});

// An estimate from a value, its standard error and degrees of freedom: the interval from
// Student's t, and enough = (n_eff >= min_n_eff and the error is finite). For the block
// estimators and for tests.
Estimate make_estimate(double value, double standard_error, double dof, std::size_t n, double tau,
                       double tau_s, double min_n_eff, double confidence = default_confidence);

}  // namespace chutewave::analysis
