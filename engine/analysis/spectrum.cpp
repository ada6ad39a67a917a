#include "analysis/spectrum.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>

#include "common/errors.hpp"

namespace chutewave::analysis {

namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;

std::vector<double> window_weights(WindowFunction w, std::size_t n) {
  std::vector<double> out(n, 1.0);
  if (n < 2) return out;
  const double m = static_cast<double>(n - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = two_pi * static_cast<double>(i) / m;
    switch (w) {
      case WindowFunction::hann:  // Harris 1978, eq. 27a (symmetric form)
        out[i] = 0.5 - 0.5 * std::cos(x);
        break;
      case WindowFunction::blackman:  // Harris 1978, eq. 32 ("exact" coefficients rounded)
        out[i] = 0.42 - 0.5 * std::cos(x) + 0.08 * std::cos(2.0 * x);
        break;
      case WindowFunction::rectangular:
        break;
    }
  }
  return out;
}

std::size_t next_pow2(std::size_t n) {
  std::size_t p = 1;
  while (p < n) p <<= 1;
  return p;
}

// |sum_n y_n exp(-2 pi i f n dt)|^2: the windowed DTFT, for the sub-bin refinement. The phasor
// is advanced by multiplication and re-anchored every 512 samples to bound rounding drift.
double dtft_power(const std::vector<double>& y, double f, double dt) {
  const double w = -two_pi * f * dt;
  const std::complex<double> step = std::polar(1.0, w);
  std::complex<double> acc = 0.0;
  std::complex<double> ph = 1.0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (i % 512 == 0) ph = std::polar(1.0, w * static_cast<double>(i));
    acc += y[i] * ph;
    ph *= step;
  }
  return std::norm(acc);
}

struct FftwFree {
  void operator()(void* p) const { fftw_free(p); }
};

}  // namespace

double main_lobe_half_width(WindowFunction w) {
  switch (w) {
    case WindowFunction::hann:
      return 2.0;
    case WindowFunction::blackman:
      return 3.0;
    case WindowFunction::rectangular:
      return 1.0;
  }
  return 2.0;
}

Line fit_line(const double* t, const double* y, std::size_t n) {
  // Centred sums keep the normal equations well conditioned at any time origin.
  double tm = 0.0, ym = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    tm += t[i];
    ym += y[i];
  }
  tm /= static_cast<double>(n);
  ym /= static_cast<double>(n);
  double stt = 0.0, sty = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    stt += (t[i] - tm) * (t[i] - tm);
    sty += (t[i] - tm) * (y[i] - ym);
  }
  Line l;
  l.slope = stt > 0.0 ? sty / stt : 0.0;
  l.intercept = ym - l.slope * tm;
  return l;
}

Spectrum compute_spectrum(const double* x, std::size_t count, double dt, WindowFunction window,
                          int pad_factor) {
  Spectrum s;
  s.n_samples = count;
  s.sample_dt = dt;
  // Detrend: subtract the least-squares line (removes the mean and a slow drift).
  std::vector<double> tt(count), y(count);
  for (std::size_t i = 0; i < count; ++i) tt[i] = static_cast<double>(i) * dt;
  const Line l = fit_line(tt.data(), x, count);
  const std::vector<double> w = window_weights(window, count);
  double wsum = 0.0, scale = 0.0, residual = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    const double r = x[i] - (l.intercept + l.slope * tt[i]);
    y[i] = r * w[i];
    wsum += w[i];
    scale = std::max(scale, std::abs(x[i]));
    residual = std::max(residual, std::abs(r));
  }
  // A signal that is a straight line to rounding (e.g. a jammed z_COM) has no spectrum to
  // speak of: peaks of rounding noise are not reported.
  const bool flat = residual <= 1e-12 * scale;

  s.n_fft = next_pow2(static_cast<std::size_t>(pad_factor) * count);
  // Padding beyond 2^27 points (2 GiB of buffers) buys nothing the sub-bin refinement does not
  // already give; FFTW's plan size is an int.
  constexpr std::size_t max_fft = std::size_t{1} << 27;
  while (s.n_fft > max_fft && s.n_fft / 2 >= count) s.n_fft /= 2;
  if (s.n_fft > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw InputError("series of " + std::to_string(count) + " samples is too long to transform");
  const std::size_t nb = s.n_fft / 2 + 1;
  std::unique_ptr<double, FftwFree> in(fftw_alloc_real(s.n_fft));
  std::unique_ptr<fftw_complex, FftwFree> out(fftw_alloc_complex(nb));
  std::fill(in.get(), in.get() + s.n_fft, 0.0);
  std::copy(y.begin(), y.end(), in.get());
  fftw_plan plan =
      fftw_plan_dft_r2c_1d(static_cast<int>(s.n_fft), in.get(), out.get(), FFTW_ESTIMATE);
  fftw_execute(plan);
  fftw_destroy_plan(plan);

  s.resolution_hz = 1.0 / (static_cast<double>(count) * dt);
  s.bin_spacing_hz = 1.0 / (static_cast<double>(s.n_fft) * dt);
  const double norm = 2.0 / wsum;
  s.frequency.resize(nb);
  s.power.resize(nb);
  for (std::size_t k = 0; k < nb; ++k) {
    s.frequency[k] = static_cast<double>(k) * s.bin_spacing_hz;
    const double re = out.get()[k][0], im = out.get()[k][1];
    s.power[k] = norm * norm * (re * re + im * im);
  }

  // The DC main lobe survives detrending as leakage; a peak must lie beyond it.
  const double lobe = main_lobe_half_width(window) * s.resolution_hz;
  const std::size_t kmin =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(lobe / s.bin_spacing_hz)));
  std::size_t best = 0;
  for (std::size_t k = std::max<std::size_t>(kmin, 1); k + 1 < nb; ++k) {
    if (s.power[k] > s.power[k - 1] && s.power[k] >= s.power[k + 1] &&
        (best == 0 || s.power[k] > s.power[best]))
      best = k;
  }
  if (flat || best == 0 || !(s.power[best] > 0.0)) return s;
  s.peak_found = true;

  // Sub-bin refinement: golden-section search for the maximum of the windowed DTFT within one
  // padded bin either side of the grid peak (the limit of infinite zero-padding).
  double a = s.frequency[best] - s.bin_spacing_hz, b = s.frequency[best] + s.bin_spacing_hz;
  const double r = (std::sqrt(5.0) - 1.0) / 2.0;
  double c1 = b - r * (b - a), c2 = a + r * (b - a);
  double p1 = dtft_power(y, c1, dt), p2 = dtft_power(y, c2, dt);
  while (b - a > 1e-7 * s.bin_spacing_hz) {
    if (p1 < p2) {
      a = c1;
      c1 = c2;
      p1 = p2;
      c2 = a + r * (b - a);
      p2 = dtft_power(y, c2, dt);
    } else {
      b = c2;
      c2 = c1;
      p2 = p1;
      c1 = b - r * (b - a);
      p1 = dtft_power(y, c1, dt);
    }
  }
  s.frequency_hz = 0.5 * (a + b);
  s.amplitude = norm * std::sqrt(dtft_power(y, s.frequency_hz, dt));
  s.peak_power = s.amplitude * s.amplitude;

  // Prominence: peak power over the median power of the surroundings, i.e. the bins beyond the
  // peak's main lobe (plus one native bin) out to a band as wide as the peak frequency itself
  // (at least 8 native bins), on both sides, DC lobe excluded.
  const double excl = lobe + s.resolution_hz;
  const double band = std::max(s.frequency_hz, 8.0 * s.resolution_hz);
  std::vector<double> around;
  for (std::size_t k = kmin; k < nb; ++k) {
    const double df = std::abs(s.frequency[k] - s.frequency_hz);
    if (df >= excl && df <= excl + band) around.push_back(s.power[k]);
  }
  if (around.empty()) {
    s.prominence = std::numeric_limits<double>::max();
  } else {
    auto mid = around.begin() + static_cast<std::ptrdiff_t>(around.size() / 2);
    std::nth_element(around.begin(), mid, around.end());
    s.prominence = *mid > 0.0 ? s.peak_power / *mid : std::numeric_limits<double>::max();
  }
  return s;
}

std::vector<WindowPeak> window_peaks(const double* t, const double* x, std::size_t count,
                                     int windows, WindowFunction window, int pad_factor) {
  std::vector<WindowPeak> out;
  const std::size_t nw = static_cast<std::size_t>(windows);
  for (std::size_t k = 0; k < nw; ++k) {
    const std::size_t lo = k * count / nw, hi = (k + 1) * count / nw;
    const std::size_t n = hi - lo;
    WindowPeak p;
    p.t_start = t[lo];
    p.t_end = t[hi - 1];
    if (n >= 2) {
      const double dt = (p.t_end - p.t_start) / static_cast<double>(n - 1);
      const Spectrum s = compute_spectrum(x + lo, n, dt, window, pad_factor);
      p.peak_found = s.peak_found;
      p.frequency_hz = s.frequency_hz;
      p.amplitude = s.amplitude;
      p.prominence = s.peak_found ? s.prominence : 0.0;
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace chutewave::analysis
