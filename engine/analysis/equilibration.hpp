#pragma once
// The end of the transient, found from the series itself (docs/analysis.md, "Estimates with
// errors"): Chodera's (2016) rule of the most effective samples. For each candidate start t0 the
// rest of the series [t0, n) has n_eff(t0) = (n - t0) / tau(t0) effectively independent samples;
// a start too early keeps the transient, whose slow drift makes tau large, and one too late
// throws samples away, so the start with the largest n_eff is the end of the transient.
#include <cstddef>
#include <span>

#include "analysis/autocorrelation.hpp"

namespace chutewave::analysis {

struct EquilibrationOptions {
  // Candidate starts t0 = k * step, step = ceil(n / grid), k = 0, 1, ... while n - t0 >= 2:
  // the end of the transient is known to 1 / grid of the span (pymbar's nskip, Chodera 2016's
  // coarse stride; each candidate costs one FFT of the rest of the series).
  std::size_t grid = 100;
  double window_c = sokal_window_c;
  // With `earliest`, the start is the earliest candidate whose n_eff lies within the error of the
  // largest one, n_eff >= max / (1 + its tau's relative standard error): for a series of a few tau
  // that error is of order one, and the largest n_eff of a stationary series falls anywhere; the
  // earliest start as good as the best keeps the samples a later one would throw away.
  bool earliest = false;
};

struct Equilibration {
  std::size_t start = 0;  // t_eq, samples from the first
  double t_eq_s = 0.0;    // the same in seconds
  double n_eff = 0.0;     // (n - start) / max(tau, 1) at that start
  double tau = 1.0;       // of [start, n), samples (Sokal's window, floored at 1)
  std::size_t step = 1;   // samples between candidates
  std::size_t candidates = 0;
  // false: not even the whole series is long enough for Sokal's window (start is then 0).
  bool window_found = false;
};

// Chodera (2016, J. Chem. Theory Comput. 12, 1799), with Sokal's tau (autocorrelation.hpp) as the
// statistical inefficiency g; a candidate whose rest is too short for Sokal's window is passed
// over. Needs at least 2 samples; a tie keeps the earliest start.
Equilibration detect_equilibration(std::span<const double> x, double dt,
                                   const EquilibrationOptions& o = {});

}  // namespace chutewave::analysis
