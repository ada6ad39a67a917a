#pragma once
// How correlated successive samples of a series are: the autocovariance, the integrated
// autocorrelation time with Sokal's automatic window, and batch means (docs/analysis.md,
// "Estimates with errors").
#include <cstddef>
#include <span>
#include <vector>

namespace chutewave::analysis {

// Window constant c of Sokal's automatic window: the sum runs to the smallest lag M with
// M >= c tau(M). Sokal (1997, §3) recommends c of about 4 to 6 for correlation functions that are
// roughly exponential, as the balance between the bias of a short window (the tail left out,
// ~exp(-M / tau)) and the variance of a long one (~M / n); 5 is emcee's default (Foreman-Mackey et
// al. 2013), so the cross-check with emcee.autocorr.integrated_time compares the same estimator.
inline constexpr double sokal_window_c = 5.0;

// The autocovariance of x about its mean, C(k) = (1/n) sum_{i < n-k} d_i d_{i+k} with d = x - mean
// (the biased, positive-definite estimator: Priestley 1981, §5.3.3), for k = 0 .. n-1, computed
// with FFTW on a zero-padded grid of at least 2n points (so the circular products do not wrap).
std::vector<double> autocovariance(std::span<const double> x);

struct AutocorrelationTime {
  // tau = 1 + 2 sum_{k=1}^{window} rho(k), in samples: the statistical inefficiency (pymbar's g,
  // emcee's tau). var(mean) ~ C(0) tau / n for n >> tau. It may come out below 1 (anticorrelated
  // or oscillating series) and is reported as it is; the estimators floor it at 1.
  double tau = 1.0;
  std::size_t window = 0;  // M, the last lag summed
  // false: no M < n with M >= c tau(M); tau is then tau(n - 1). The biased autocovariance sums
  // to zero over all lags (the mean is removed), so tau(n - 1) = 0 and a window is found by
  // M = n - 1 at the latest, save for rounding: a series too short for its tau shows instead as
  // a window comparable to n, i.e. few degrees of freedom (estimators.hpp).
  bool window_found = false;
  // Standard deviation of tau for n >> M >> tau (Madras & Sokal 1988, appendix C; Sokal 1997,
  // §3): tau sqrt(2 (2M + 1) / n).
  double tau_se = 0.0;
  double variance = 0.0;  // C(0)
  // sum_{|k| <= M} C(k) = C(0) tau: the lag-window estimate of n var(mean) (2 pi times the
  // spectral density at zero frequency).
  double long_run_variance = 0.0;
};

// Integrated autocorrelation time of x (at least 2 samples, not constant) with Sokal's automatic
// window (Sokal 1997, §3; Madras & Sokal 1988, §2): the smallest M >= 1 with M >= c tau(M).
// Throws std::invalid_argument for fewer than 2 samples or c <= 0.
AutocorrelationTime integrated_autocorrelation_time(std::span<const double> x,
                                                    double c = sokal_window_c);

// Batch means: the n samples split into `batches` consecutive batches of equal length (to one
// sample: batch k is [k n / B, (k + 1) n / B)), and the standard error of the mean from the scatter
// of their means, sd(batch means) / sqrt(B), with B - 1 degrees of freedom (Schmeiser 1982;
// Flegal & Jones 2010). It is unbiased when a batch is much longer than tau.
struct BatchMeans {
  std::vector<double> means;    // one per batch
  std::vector<double> centres;  // centre of each batch, in samples from the first
  double standard_error = 0.0;  // of the mean of the series
  double batch_length = 0.0;    // samples per batch (n / B)
};
BatchMeans batch_means(std::span<const double> x, std::size_t batches);

}  // namespace chutewave::analysis
