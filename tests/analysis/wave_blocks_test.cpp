// Block amplitude, log-amplitude trend and block frequency of a wave (issue 35, item 1), with
// known answers: a sine of constant amplitude, a decaying sine, a wave of wandering phase.
#include "analysis/wave_blocks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "analysis/spectrum.hpp"

namespace chutewave::analysis {
namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;
constexpr double dt = 0.001;

// A sin(2 pi f t + 0.4) exp(-lambda t) + N(0, sigma^2), t = i dt for `seconds`.
std::vector<double> sine(double seconds, double a, double f, double lambda, double sigma,
                         std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> e(0.0, sigma);
  const auto n = static_cast<std::size_t>(std::llround(seconds / dt));
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * dt;
    x[i] = a * std::exp(-lambda * t) * std::sin(two_pi * f * t + 0.4) + e(rng);
  }
  return x;
}

TEST(WaveBlocks, BlocksAreFixedFromTheFirstSample) {
  const std::vector<double> x = sine(10.5, 1.0, 3.3, 0.0, 0.0, 1);
  const Blocks b = wave_blocks(x, dt);
  EXPECT_EQ(b.block_samples, 1000u);
  ASSERT_EQ(b.amplitude.size(), 10u);  // the last half block is left out
  EXPECT_DOUBLE_EQ(b.t_mid[0], 0.4995);
  EXPECT_DOUBLE_EQ(b.t_mid[9], 9.4995);
  EXPECT_THROW(wave_blocks(x, dt, {.block_s = 0.003}), std::invalid_argument);
}

TEST(WaveBlocks, ConstantSineInNoise) {
  // 2.4 mm at 7.13 Hz (7.13 periods per 1 s block) in noise of 0.1 mm, over 30 s. The block
  // amplitude is within 1 % of 2.4 mm: noise adds sigma^2 / A^2 = 0.2 %, and the line removed
  // from a block of P periods takes up to 3 / (pi P)^2 = 0.6 % of the amplitude. The
  // log-amplitude trend's interval contains 0. The block frequency is within 0.1 % of 7.13 Hz
  // (the Hann peak of a block of a few periods is pulled by its negative-frequency image and the
  // DC lobe, by ~1e-4 here: with this little noise that is more than the interval, so the
  // interval is not asserted to contain the truth).
  const double a = 2.4e-3;
  const Blocks b = wave_blocks(sine(30.0, a, 7.13, 0.0, 1e-4, 2), dt);
  const Estimate amp = amplitude_estimate(b);
  EXPECT_TRUE(amp.enough) << amp.reason;
  EXPECT_EQ(amp.n, 30u);
  EXPECT_NEAR(amp.value / a, 1.0, 0.01);
  EXPECT_LT(amp.half_width / a, 0.01);
  const Estimate trend = log_amplitude_trend(b);
  EXPECT_TRUE(trend.enough) << trend.reason;
  EXPECT_TRUE(trend.contains(0.0)) << trend.value << " +- " << trend.half_width << " 1/s";
  const Estimate f = frequency_estimate(b);
  EXPECT_TRUE(f.enough) << f.reason;
  EXPECT_NEAR(f.value / 7.13, 1.0, 1e-3) << f.value << " +- " << f.half_width << " Hz";
  EXPECT_LT(f.half_width, 0.01);
}

TEST(WaveBlocks, DecayingSine) {
  // exp(-0.05 t) over 30 s, noise 0.02 mm (4 % of the last amplitude, so the noise floor
  // sqrt(A^2 + 2 sigma^2) biases the trend by < 1e-4 1/s): the trend's interval contains -0.05 1/s
  // and excludes 0.
  const Blocks b = wave_blocks(sine(30.0, 2.4e-3, 3.3, 0.05, 2e-5, 3), dt);
  const Estimate trend = log_amplitude_trend(b);
  EXPECT_TRUE(trend.enough) << trend.reason;
  EXPECT_TRUE(trend.contains(-0.05)) << trend.value << " +- " << trend.half_width;
  EXPECT_FALSE(trend.contains(0.0));
  EXPECT_LT(trend.upper(), 0.0);
}

TEST(WaveBlocks, AmplitudeDoesNotDependOnTheSpan) {
  // A wave whose phase wanders (a random walk of 0.5 rad per sqrt(s)): the whole window's spectral
  // peak 2 |X(f)| / sum w falls as the span outgrows the phase's coherence time, while the block
  // amplitude stays at A (to 1 %, as above) and its interval narrows as the span grows.
  const double a = 2.4e-3, f0 = 7.3;
  std::mt19937_64 rng(4);
  std::normal_distribution<double> e(0.0, 1.0);
  const std::size_t n = 80000;
  std::vector<double> x(n);
  double phase = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = a * std::sin(two_pi * f0 * static_cast<double>(i) * dt + phase) + 1e-5 * e(rng);
    phase += 0.5 * std::sqrt(dt) * e(rng);
  }
  const std::span<const double> all(x);
  const Estimate short_span = amplitude_estimate(wave_blocks(all.first(20000), dt));
  const Estimate long_span = amplitude_estimate(wave_blocks(all, dt));
  EXPECT_NEAR(short_span.value / a, 1.0, 0.01);
  EXPECT_NEAR(long_span.value / a, 1.0, 0.01);
  EXPECT_LT(long_span.half_width, 0.7 * short_span.half_width);
  const double peak_short =
      compute_spectrum(x.data(), 20000, dt, WindowFunction::hann, 8).amplitude;
  const double peak_long = compute_spectrum(x.data(), n, dt, WindowFunction::hann, 8).amplitude;
  EXPECT_LT(peak_long, 0.8 * peak_short) << "the spectral peak moves with the span";
}

TEST(WaveBlocks, TooFewBlocksOrPeriodsAreSaid) {
  // 3 blocks < min_blocks = 5.
  const Estimate few = amplitude_estimate(wave_blocks(sine(3.0, 1.0, 3.3, 0.0, 0.01, 5), dt));
  EXPECT_FALSE(few.enough);
  EXPECT_NE(few.reason.find("3 blocks"), std::string::npos) << few.reason;
  // 2.6 periods per block: the Hann spectrum of one block does not resolve it.
  const Estimate slow = frequency_estimate(wave_blocks(sine(20.0, 1.0, 2.6, 0.0, 0.01, 6), dt));
  EXPECT_FALSE(slow.enough);
  // A block without a wave has zero amplitude: no log trend.
  const Estimate flat = log_amplitude_trend(wave_blocks(std::vector<double>(6000, 1.0), dt));
  EXPECT_FALSE(flat.enough);
}

}  // namespace
}  // namespace chutewave::analysis
