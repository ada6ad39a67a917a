#pragma once
// Dominant frequency of z_COM(t) (docs/design.md §4): analysis window after the transient, mean and
// linear trend removed, a window function, zero-padding, FFTW real-to-complex, the largest
// non-DC local maximum, refined below the bin spacing.
#include <cstddef>
#include <string>
#include <vector>

#include "analysis/analysis_config.hpp"
#include "analysis/span.hpp"

namespace chutewave::analysis {

struct Spectrum {
  // One-sided spectrum on the zero-padded grid. power[k] = (2 |X_k| / sum w)^2, so a sinusoid of
  // amplitude A centred on a bin shows power A^2 (m^2).
  std::vector<double> frequency, power;
  bool peak_found = false;      // false only for a signal with no non-DC local maximum (constant)
  double frequency_hz = 0.0;    // dominant non-DC peak, refined below the bin spacing
  double amplitude = 0.0;       // amplitude of the sinusoid at frequency_hz (same unit as input)
  double peak_power = 0.0;      // amplitude^2
  double prominence = 0.0;      // peak_power / median power of the surroundings of the peak
  double resolution_hz = 0.0;   // 1 / (count * dt): the native frequency resolution
  double bin_spacing_hz = 0.0;  // 1 / (n_fft * dt): spacing of the zero-padded grid
  double sample_dt = 0.0;
  std::size_t n_samples = 0, n_fft = 0;
};

// Main-lobe half-width of each window, in native bins (rectangular 1, Hann 2, Blackman 3).
double main_lobe_half_width(WindowFunction w);

// Spectrum of x over the window, uniformly sampled at spacing dt.
Spectrum compute_spectrum(const double* x, std::size_t count, double dt, WindowFunction window,
                          int pad_factor);

// Least-squares straight line through (t, y); returns {intercept at t = 0, slope}.
struct Line {
  double intercept = 0.0, slope = 0.0;
};
Line fit_line(const double* t, const double* y, std::size_t n);

// The dominant peak of each of `windows` successive equal parts of the samples (uniform spacing
// taken from t), each analysed like the whole window: the amplitude history of docs/design.md §4
// that tells a sustained oscillation from a decaying one, robust to a drifting frequency.
struct WindowPeak {
  double t_start = 0.0, t_end = 0.0;  // first and last sample time of the part, s
  bool peak_found = false;
  double frequency_hz = 0.0, amplitude = 0.0, prominence = 0.0;
};
std::vector<WindowPeak> window_peaks(const double* t, const double* x, std::size_t count,
                                     int windows, WindowFunction window, int pad_factor);

}  // namespace chutewave::analysis
