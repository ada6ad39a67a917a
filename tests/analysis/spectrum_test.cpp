// Frequency extraction against signals with known answers (issue 3).
#include "analysis/spectrum.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "synthetic.hpp"

namespace chutewave::analysis {
namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;

std::vector<double> tone(std::size_t n, double dt, double t0, double a, double f, double phase,
                         double sigma, std::uint64_t seed) {
  testing::Noise noise(sigma, seed);
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = t0 + static_cast<double>(i) * dt;
    x[i] = 0.025 + a * std::sin(two_pi * f * t + phase) + noise();
  }
  return x;
}

Spectrum hann(const std::vector<double>& x, double dt) {
  return compute_spectrum(x.data(), x.size(), dt, WindowFunction::hann, 8);
}

TEST(Spectrum, TenPeriodsWithNoiseWithinHalfPercentAndAmplitudeWithinFivePercent) {
  // 761 samples (odd) at 100 Hz = 7.6 s; f = 1.37 Hz gives 10.4 periods; noise sigma = A/5.
  const double dt = 0.01, f = 1.37, a = 1.0e-3;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto x = tone(761, dt, 3.7, a, f, 0.3 * static_cast<double>(seed), 0.2 * a, seed);
    const Spectrum s = hann(x, dt);
    ASSERT_TRUE(s.peak_found) << "seed " << seed;
    EXPECT_NEAR(s.frequency_hz, f, 0.005 * f) << "seed " << seed << ": peak frequency off";
    EXPECT_NEAR(s.amplitude, a, 0.05 * a) << "seed " << seed << ": amplitude off";
  }
}

TEST(Spectrum, ThreePeriodsWithinOneFrequencyBin) {
  const double dt = 0.01, f = 0.42;
  const std::size_t n = 763;  // 7.63 s: 3.2 periods
  for (double phase : {0.0, 1.0, 2.0, 3.0}) {
    const auto x = tone(n, dt, 0.0, 1e-3, f, phase, 1e-4, 9);
    const Spectrum s = hann(x, dt);
    ASSERT_TRUE(s.peak_found);
    EXPECT_NEAR(s.frequency_hz, f, s.resolution_hz)
        << "phase " << phase << ": more than one bin (" << s.resolution_hz << " Hz) off";
  }
}

TEST(Spectrum, StrongerOfTwoTonesWins) {
  const double dt = 0.005, f1 = 2.1, f2 = 5.3;
  const std::size_t n = 3000;
  for (const bool first_stronger : {true, false}) {
    const double a1 = first_stronger ? 1.0e-3 : 0.7e-3, a2 = first_stronger ? 0.7e-3 : 1.0e-3;
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double t = static_cast<double>(i) * dt;
      x[i] = a1 * std::sin(two_pi * f1 * t) + a2 * std::cos(two_pi * f2 * t + 0.4);
    }
    const Spectrum s = hann(x, dt);
    const double want = first_stronger ? f1 : f2, want_a = first_stronger ? a1 : a2;
    EXPECT_NEAR(s.frequency_hz, want, 0.005 * want) << "the weaker tone won";
    EXPECT_NEAR(s.amplitude, want_a, 0.05 * want_a);
  }
}

TEST(Spectrum, SlowLinearDriftDoesNotMoveThePeak) {
  const double dt = 0.01, f = 1.9, a = 1e-3;
  const auto x = tone(1500, dt, 10.0, a, f, 0.0, 1e-4, 3);
  std::vector<double> drifted = x;
  // A drift of 30 amplitudes over the window, far more power than the tone if not removed.
  for (std::size_t i = 0; i < x.size(); ++i)
    drifted[i] += 30.0 * a * static_cast<double>(i) / static_cast<double>(x.size());
  const Spectrum plain = hann(x, dt), with_drift = hann(drifted, dt);
  EXPECT_NEAR(with_drift.frequency_hz, f, 0.005 * f);
  EXPECT_NEAR(with_drift.frequency_hz, plain.frequency_hz, 1e-6 * f);
  EXPECT_NEAR(with_drift.amplitude, a, 0.05 * a);
}

TEST(Spectrum, OddAndNonPowerOfTwoLengths) {
  const double dt = 0.002;
  for (std::size_t n : {257u, 500u, 999u, 1023u, 1025u, 3001u, 4096u}) {
    const double span = static_cast<double>(n) * dt;
    const double f = 12.3 / span;  // 12.3 periods in every window
    const auto x = tone(n, dt, 1.234, 2e-3, f, 0.7, 2e-4, n);
    const Spectrum s = hann(x, dt);
    EXPECT_GE(s.n_fft, 8 * n) << "n = " << n << ": not zero-padded";
    EXPECT_EQ(s.n_fft & (s.n_fft - 1), 0u) << "n = " << n;
    EXPECT_NEAR(s.frequency_hz, f, 0.005 * f) << "n = " << n;
    EXPECT_NEAR(s.amplitude, 2e-3, 0.05 * 2e-3) << "n = " << n;
    EXPECT_NEAR(s.resolution_hz, 1.0 / span, 1e-12) << "n = " << n;
  }
}

TEST(Spectrum, PowerIsAmplitudeSquaredForEveryWindowFunction) {
  const double dt = 0.01, f = 3.0, a = 2e-3;
  const auto x = tone(2000, dt, 0.0, a, f, 0.2, 0.0, 0);
  for (WindowFunction w :
       {WindowFunction::hann, WindowFunction::blackman, WindowFunction::rectangular}) {
    const Spectrum s = compute_spectrum(x.data(), x.size(), dt, w, 4);
    ASSERT_TRUE(s.peak_found) << to_string(w);
    EXPECT_NEAR(s.frequency_hz, f, 1e-4 * f) << to_string(w);
    EXPECT_NEAR(s.peak_power, a * a, 0.01 * a * a) << to_string(w);
    double pmax = 0.0;
    for (double p : s.power) pmax = std::max(pmax, p);
    EXPECT_NEAR(pmax, a * a, 0.02 * a * a) << to_string(w) << ": grid spectrum not normalised";
    EXPECT_LE(pmax, s.peak_power * (1 + 1e-9)) << "refinement found less than the grid peak";
  }
}

TEST(Spectrum, ProminenceMatchesWhiteNoiseTheory) {
  // Hann window, white noise sigma: mean bin power 4 sigma^2 sum(w^2)/(sum w)^2 = 6 sigma^2 / N,
  // exponentially distributed, so its median is ln 2 of that: prominence = A^2 N / (6 ln2 sigma^2).
  const double dt = 0.01, f = 2.2, a = 1e-3, sigma = 1e-3;
  const std::size_t n = 4001;
  const double theory = a * a * static_cast<double>(n) / (6.0 * std::log(2.0) * sigma * sigma);
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Spectrum s = hann(tone(n, dt, 0.0, a, f, 0.0, sigma, seed), dt);
    EXPECT_GT(s.prominence, 0.6 * theory) << "seed " << seed;
    EXPECT_LT(s.prominence, 1.6 * theory) << "seed " << seed;
  }
}

TEST(Spectrum, NoiseAloneHasNoProminentPeak) {
  // The largest of ~N/2 independent exponential bins over their median is about log2(N/2);
  // the default min_prominence (50) sits well above it.
  const double dt = 0.01;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Spectrum s = hann(tone(4000, dt, 0.0, 0.0, 1.0, 0.0, 1e-3, seed), dt);
    EXPECT_GT(s.prominence, 1.0) << "seed " << seed;
    EXPECT_LT(s.prominence, AnalysisConfig{}.min_prominence) << "seed " << seed;
  }
}

TEST(Spectrum, ConstantSignalHasNoPeak) {
  const std::vector<double> x(500, 0.025);
  const Spectrum s = hann(x, 0.01);
  EXPECT_FALSE(s.peak_found);
  EXPECT_EQ(s.amplitude, 0.0);
}

TEST(Spectrum, FitLineIsExactOnALine) {
  std::vector<double> t, y;
  for (int i = 0; i < 11; ++i) {
    t.push_back(1000.0 + 0.5 * i);
    y.push_back(-9.81 * t.back() + 4.0);
  }
  const Line l = fit_line(t.data(), y.data(), t.size());
  EXPECT_NEAR(l.slope, -9.81, 1e-9);
  EXPECT_NEAR(l.intercept, 4.0, 1e-6);
}

std::vector<WindowPeak> peaks_of(double f0, double beta, double tau, int windows) {
  // z = A0 exp(-s / tau) sin(2 pi (f0 s + beta s^2 / 2)) over 40 s from t = 5 s, s = t - 5.
  const double dt = 0.01, a0 = 1e-3;
  const std::size_t n = 4000;
  std::vector<double> t(n), x(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = 5.0 + static_cast<double>(i) * dt;
    const double s = t[i] - 5.0;
    x[i] = 0.02 + 1e-4 * t[i] +
           a0 * std::exp(-s / tau) * std::sin(two_pi * (f0 * s + 0.5 * beta * s * s));
  }
  return window_peaks(t.data(), x.data(), n, windows, WindowFunction::hann, 8);
}

TEST(Spectrum, WindowPeaksFollowAnEnvelope) {
  // Each window's amplitude is the Hann-weighted mean of the envelope, exp(-t_c / tau)
  // (1 + var / (2 tau^2)) with var = L^2 (1/12 - 1/(2 pi^2)): +0.4 % for L = 10 s, tau = 20 s.
  const auto w = peaks_of(2.0, 0.0, 20.0, 4);
  ASSERT_EQ(w.size(), 4u);
  EXPECT_NEAR(w[0].t_start, 5.0, 1e-12);
  EXPECT_NEAR(w[3].t_end, 5.0 + 3999 * 0.01, 1e-9);
  for (const auto& p : w) {
    const double centre = 0.5 * (p.t_start + p.t_end) - 5.0;
    ASSERT_TRUE(p.peak_found);
    EXPECT_NEAR(p.amplitude, 1e-3 * std::exp(-centre / 20.0), 1e-5) << "window at " << centre;
    EXPECT_NEAR(p.frequency_hz, 2.0, 0.002) << "window at " << centre;
  }
}

TEST(Spectrum, WindowPeaksFollowADriftingFrequency) {
  // f(t) = f0 + beta s: each window reports the frequency at its centre.
  const auto w = peaks_of(2.0, 0.02, 1e9, 4);
  for (const auto& p : w) {
    const double centre = 0.5 * (p.t_start + p.t_end) - 5.0;
    EXPECT_NEAR(p.frequency_hz, 2.0 + 0.02 * centre, 0.005 * 2.0) << "window at " << centre;
  }
}

}  // namespace
}  // namespace chutewave::analysis
