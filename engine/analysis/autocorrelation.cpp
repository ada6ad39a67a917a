#include "analysis/autocorrelation.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

namespace chutewave::analysis {

namespace {

struct FftwFree {
  void operator()(void* p) const { fftw_free(p); }
};

std::size_t next_pow2(std::size_t n) {
  std::size_t p = 1;
  while (p < n) p <<= 1;
  return p;
}

double mean_of(std::span<const double> x) {
  double s = 0.0;
  for (const double v : x) s += v;
  return s / static_cast<double>(x.size());
}

}  // namespace

std::vector<double> autocovariance(std::span<const double> x) {
  const std::size_t n = x.size();
  if (n == 0) return {};
  // Wiener-Khinchin: the circular autocorrelation of the zero-padded deviations is the inverse
  // transform of |X|^2; padding to >= 2n makes it equal to the linear one for lags < n.
  const std::size_t nfft = next_pow2(2 * n);
  if (nfft > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw std::invalid_argument("autocovariance: series of " + std::to_string(n) +
                                " samples is too long to transform");
  const std::size_t nb = nfft / 2 + 1;
  std::unique_ptr<double, FftwFree> buf(fftw_alloc_real(nfft));
  std::unique_ptr<fftw_complex, FftwFree> spec(fftw_alloc_complex(nb));
  const double m = mean_of(x);
  std::fill(buf.get(), buf.get() + nfft, 0.0);
  for (std::size_t i = 0; i < n; ++i) buf.get()[i] = x[i] - m;
  const int len = static_cast<int>(nfft);
  fftw_plan forward = fftw_plan_dft_r2c_1d(len, buf.get(), spec.get(), FFTW_ESTIMATE);
  fftw_execute(forward);
  fftw_destroy_plan(forward);
  for (std::size_t k = 0; k < nb; ++k) {
    const double re = spec.get()[k][0], im = spec.get()[k][1];
    spec.get()[k][0] = re * re + im * im;
    spec.get()[k][1] = 0.0;
  }
  fftw_plan backward = fftw_plan_dft_c2r_1d(len, spec.get(), buf.get(), FFTW_ESTIMATE);
  fftw_execute(backward);
  fftw_destroy_plan(backward);
  // FFTW's inverse is unnormalised (a factor nfft); the biased estimator divides by n.
  std::vector<double> c(n);
  const double scale = 1.0 / (static_cast<double>(nfft) * static_cast<double>(n));
  for (std::size_t k = 0; k < n; ++k) c[k] = buf.get()[k] * scale;
  return c;
}

AutocorrelationTime integrated_autocorrelation_time(std::span<const double> x, double c) {
  if (x.size() < 2)
    throw std::invalid_argument("integrated_autocorrelation_time: needs at least 2 samples, got " +
                                std::to_string(x.size()));
  if (!(c > 0.0)) throw std::invalid_argument("integrated_autocorrelation_time: c must be > 0");
  const std::vector<double> cov = autocovariance(x);
  const std::size_t n = x.size();
  AutocorrelationTime r;
  r.variance = cov[0];
  if (!(cov[0] > 0.0)) {
    // A constant series: no fluctuation, so no correlation to speak of.
    r.tau = 1.0;
    r.window_found = true;
    return r;
  }
  // tau(M) = 1 + 2 sum_{k=1}^{M} rho(k); the window is the first M with M >= c tau(M).
  double tau = 1.0;
  std::size_t m = 1;
  for (; m < n; ++m) {
    tau += 2.0 * cov[m] / cov[0];
    if (static_cast<double>(m) >= c * tau) {
      r.window_found = true;
      break;
    }
  }
  r.window = std::min(m, n - 1);
  r.tau = tau;
  r.long_run_variance = cov[0] * tau;
  const double nn = static_cast<double>(n);
  r.tau_se = std::abs(tau) * std::sqrt(2.0 * (2.0 * static_cast<double>(r.window) + 1.0) / nn);
  return r;
}

BatchMeans batch_means(std::span<const double> x, std::size_t batches) {
  const std::size_t n = x.size();
  if (batches < 2 || n < batches)
    throw std::invalid_argument("batch_means: needs at least 2 batches of at least 1 sample (" +
                                std::to_string(n) + " samples, " + std::to_string(batches) +
                                " batches)");
  BatchMeans b;
  b.batch_length = static_cast<double>(n) / static_cast<double>(batches);
  for (std::size_t k = 0; k < batches; ++k) {
    const std::size_t lo = k * n / batches, hi = (k + 1) * n / batches;
    b.means.push_back(mean_of(x.subspan(lo, hi - lo)));
    b.centres.push_back(0.5 * static_cast<double>(lo + hi - 1));
  }
  const double grand = mean_of(b.means);
  double ss = 0.0;
  for (const double v : b.means) ss += (v - grand) * (v - grand);
  const double bb = static_cast<double>(batches);
  b.standard_error = std::sqrt(ss / (bb - 1.0) / bb);
  return b;
}

}  // namespace chutewave::analysis
