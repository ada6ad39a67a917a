// Estimates with errors (issue 35, item 1), with known answers: Student t quantiles, the
// autocovariance, Sokal's integrated autocorrelation time of AR(1) series (tau = (1 + phi) /
// (1 - phi)), and the coverage of the 95 % intervals of the mean and the slope over 1000
// replicates each.
#include "analysis/estimators.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "analysis/autocorrelation.hpp"
#include "analysis/student_t.hpp"
#include "synthetic.hpp"

namespace chutewave::analysis {
namespace {

using testing::ar1;
using testing::ar1_tau;

TEST(StudentT, QuantilesMatchTables) {
  // Closed forms for nu = 1 (Cauchy: tan(pi (p - 1/2))) and nu = 2 ((2p - 1) / sqrt(2 p (1 - p)));
  // scipy.stats.t.ppf(0.975, nu) otherwise, which is itself accurate to about 2e-10 (it is off
  // the closed forms by that much).
  EXPECT_NEAR(student_t_quantile(0.975, 1.0), 12.706204736174696, 1e-12);
  EXPECT_NEAR(student_t_quantile(0.975, 2.0), 4.302652729749464, 1e-13);
  EXPECT_NEAR(student_t_quantile(0.975, 2.5), 3.5746548420118773, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 10.0), 2.2281388519649385, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 30.0), 2.0422724563012373, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 1e6), 1.9599663568141066, 1e-8);
  EXPECT_DOUBLE_EQ(student_t_quantile(0.025, 7.0), -student_t_quantile(0.975, 7.0));
  EXPECT_NEAR(student_t_cdf(1.5, 3.7), 0.8932009153989934, 1e-12);
  EXPECT_NEAR(student_t_cdf(-0.3, 0.8), 0.41172717197651254, 1e-12);
  EXPECT_THROW(student_t_quantile(1.0, 3.0), std::invalid_argument);
  EXPECT_THROW(student_t_quantile(0.5, 0.0), std::invalid_argument);
}

TEST(Autocorrelation, AutocovarianceEqualsTheDirectSum) {
  std::mt19937_64 rng(1);
  const std::vector<double> x = ar1(37, 0.6, rng);
  double m = 0.0;
  for (const double v : x) m += v;
  m /= 37.0;
  const std::vector<double> c = autocovariance(x);
  ASSERT_EQ(c.size(), 37u);
  for (std::size_t k = 0; k < 37; ++k) {
    double s = 0.0;
    for (std::size_t i = 0; i + k < 37; ++i) s += (x[i] - m) * (x[i + k] - m);
    EXPECT_NEAR(c[k], s / 37.0, 1e-12) << "lag " << k;
  }
}

// Over 100 AR(1) series of 20000 samples: the mean of Sokal's tau within 5 % of (1 + phi) /
// (1 - phi) (its expected bias, about -(2M + 1) / n, is at most 1 % here, and the mean of 100 has
// a relative error of at most 1.4 %), and the scatter of tau over the series within 25 % of
// Sokal's tau sqrt(2 (2M + 1) / n) (the scatter of 100 values is itself known to 7 %).
void expect_tau_of_ar1(double phi) {
  std::mt19937_64 rng(20350 + static_cast<std::uint64_t>(100 * phi));
  const int reps = 100;
  double sum = 0.0, sum2 = 0.0, se = 0.0;
  for (int r = 0; r < reps; ++r) {
    const AutocorrelationTime a = integrated_autocorrelation_time(ar1(20000, phi, rng));
    ASSERT_TRUE(a.window_found);
    sum += a.tau;
    sum2 += a.tau * a.tau;
    se += a.tau_se;
  }
  const double mean = sum / reps, sd = std::sqrt((sum2 - reps * mean * mean) / (reps - 1));
  std::cout << "AR(1) phi = " << phi << ": mean tau " << mean << " (true " << ar1_tau(phi)
            << "), scatter " << sd << ", Sokal's error " << se / reps << "\n";
  EXPECT_NEAR(mean / ar1_tau(phi), 1.0, 0.05) << "phi " << phi;
  EXPECT_NEAR(sd / (se / reps), 1.0, 0.25) << "phi " << phi;
}

TEST(Autocorrelation, SokalTauOfAr1MatchesTheKnownTau) {
  expect_tau_of_ar1(0.0);  // white noise, tau = 1
  expect_tau_of_ar1(0.5);  // tau = 3
  expect_tau_of_ar1(0.9);  // tau = 19
}

TEST(Autocorrelation, TooShortForItsTauLeavesNoDegreesOfFreedom) {
  // tau = 199 samples, n = 300. The biased autocovariance sums to zero over all lags, so
  // tau(n - 1) = 0 and a window is always found by M = n - 1; here it comes out comparable to n,
  // which leaves n / (2M + 1) - 1 < 1 degree of freedom: no estimate to rest a decision on.
  std::mt19937_64 rng(3);
  const std::vector<double> x = ar1(300, 0.99, rng);
  const AutocorrelationTime a = integrated_autocorrelation_time(x);
  EXPECT_TRUE(a.window_found);
  EXPECT_GT(2 * a.window + 1, 150u);
  const Estimate m = mean_estimate(x, 0.01);
  EXPECT_FALSE(m.enough);
  EXPECT_NE(m.reason.find("fewer than 1 degree of freedom"), std::string::npos) << m.reason;
}

TEST(Autocorrelation, BatchMeansOfKnownBatches) {
  // Batches {0,1}, {2,3}, {4,5}, {6,7}: means 0.5, 2.5, 4.5, 6.5, sd sqrt(20 / 3), se sd / 2.
  const std::vector<double> x = {0, 1, 2, 3, 4, 5, 6, 7};
  const BatchMeans b = batch_means(x, 4);
  ASSERT_EQ(b.means.size(), 4u);
  EXPECT_DOUBLE_EQ(b.means[2], 4.5);
  EXPECT_DOUBLE_EQ(b.centres[2], 4.5);
  EXPECT_NEAR(b.standard_error, std::sqrt(20.0 / 3.0) / 2.0, 1e-14);
}

TEST(Estimators, TooFewIndependentSamplesIsSaid) {
  // tau = 19, n = 600: n_eff about 32 < 50.
  std::mt19937_64 rng(4);
  const Estimate m = mean_estimate(ar1(600, 0.9, rng), 0.01);
  EXPECT_TRUE(std::isfinite(m.half_width));
  EXPECT_LT(m.n_eff, default_min_n_eff);
  EXPECT_FALSE(m.enough);
  EXPECT_NE(m.reason.find("too few independent samples"), std::string::npos) << m.reason;
}

TEST(Estimators, ConstantAndWhiteNoiseReduceToTheTextbook) {
  const std::vector<double> c(50, 3.25);
  const Estimate m = mean_estimate(c, 0.1);
  EXPECT_DOUBLE_EQ(m.value, 3.25);
  EXPECT_DOUBLE_EQ(m.standard_error, 0.0);
  // A straight line has slope exact.
  std::vector<double> line(50);
  for (std::size_t i = 0; i < 50; ++i) line[i] = 1.0 + 0.5 * 0.1 * static_cast<double>(i);
  const Estimate s = slope_estimate(line, 0.1);
  EXPECT_NEAR(s.value, 0.5, 1e-12);
  EXPECT_NEAR(s.standard_error, 0.0, 1e-12);
}

// Fraction of `reps` AR(1) series of n samples (dt = 0.01 s) whose 95 % interval contains the
// truth: of the mean (0), of the slope (0), and of the slope of the same series plus a line of
// slope `slope` per second (by the algebra of least squares its residuals are the same, so this
// coverage equals the other to rounding: it checks that the slope's value, not only its error,
// is right). Also the mean ratio of the batch-means check to the primary standard error.
struct Coverage {
  double mean = 0.0, slope0 = 0.0, slope = 0.0, check_mean = 0.0, check_slope = 0.0;
  int enough = 0;
};
Coverage coverage(double phi, std::size_t n, double slope, int reps, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double dt = 0.01;
  Coverage c;
  for (int r = 0; r < reps; ++r) {
    std::vector<double> x = ar1(n, phi, rng);
    const Estimate m = mean_estimate(x, dt);
    const Estimate s0 = slope_estimate(x, dt);
    for (std::size_t i = 0; i < n; ++i) x[i] += slope * dt * static_cast<double>(i);
    const Estimate s = slope_estimate(x, dt);
    c.mean += m.contains(0.0);
    c.slope0 += s0.contains(0.0);
    c.slope += s.contains(slope);
    c.check_mean += m.check_standard_error / m.standard_error;
    c.check_slope += s.check_standard_error / s.standard_error;
    c.enough += m.enough && s.enough;
  }
  c.mean /= reps;
  c.slope0 /= reps;
  c.slope /= reps;
  c.check_mean /= reps;
  c.check_slope /= reps;
  std::cout << "coverage over " << reps << " AR(1) series, phi = " << phi << ", n = " << n
            << " (n_eff " << static_cast<double>(n) / ar1_tau(phi) << "): mean " << c.mean
            << ", slope 0: " << c.slope0 << ", slope " << slope << ": " << c.slope
            << "; batch-means / primary error: mean " << c.check_mean << ", slope " << c.check_slope
            << "\n";
  return c;
}

// 2000 replicates: the binomial error of a 95 % coverage is 0.5 %, so 95 +- 2 % is 4 of it
// (over 20000 replicates the coverages were 95.4 % for the mean and 95.6 to 95.9 % for the slope:
// slightly conservative, from the bias correction n / (n - p (2M + 1))). The batch-means check
// (20 batches of 10 tau) agrees with the primary error to 15 % on average (its own bias, about
// -tau / (2 L) in variance for batches of L samples, is 5 % here).
void expect_coverage(double phi, std::size_t n, double slope, std::uint64_t seed) {
  const Coverage c = coverage(phi, n, slope, 2000, seed);
  EXPECT_NEAR(c.mean, 0.95, 0.02) << "mean, phi " << phi;
  EXPECT_NEAR(c.slope0, 0.95, 0.02) << "slope 0, phi " << phi;
  EXPECT_NEAR(c.slope, 0.95, 0.02) << "slope " << slope << ", phi " << phi;
  // n_eff is about 200 > 50; tau's own scatter (~30 % here) takes an odd series below 50.
  EXPECT_GE(c.enough, 1980);
  EXPECT_NEAR(c.check_mean, 1.0, 0.15);
  EXPECT_NEAR(c.check_slope, 1.0, 0.15);
}

TEST(Estimators, IntervalsCoverTheTruthOfAr1) {
  expect_coverage(0.8, 1800, 0.5, 351);   // tau 9, n_eff 200
  expect_coverage(0.9, 3800, -2.0, 352);  // tau 19, n_eff 200
}

TEST(Estimators, LinearDriftIsRecoveredWithinItsInterval) {
  // A drift of 2 per second over 40 s under AR(1) noise of tau 9: the slope's interval contains
  // 2, and is far narrower than the drift.
  std::mt19937_64 rng(355);
  std::vector<double> x = ar1(4000, 0.8, rng);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] += 2.0 * 0.01 * static_cast<double>(i);
  const Estimate s = slope_estimate(x, 0.01);
  EXPECT_TRUE(s.enough) << s.reason;
  EXPECT_TRUE(s.contains(2.0)) << s.value << " +- " << s.half_width;
  EXPECT_LT(s.half_width, 0.05);
  EXPECT_NEAR(s.tau, 9.0, 3.0);
}

}  // namespace
}  // namespace chutewave::analysis
