// The end of the transient (issue 35, item 1): Chodera's maximum of effective samples on series
// whose first part is shifted, with a known end.
#include "analysis/equilibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "synthetic.hpp"

namespace chutewave::analysis {
namespace {

TEST(Equilibration, StationarySeriesStartsAtZero) {
  std::mt19937_64 rng(40);
  const std::size_t n = 10000;
  const Equilibration e = detect_equilibration(testing::ar1(n, 0.8, rng), 0.01);
  EXPECT_EQ(e.step, 100u);
  EXPECT_EQ(e.candidates, 100u);
  EXPECT_TRUE(e.window_found);
  // Without a transient the whole series is best, up to the scatter of tau between starts (over
  // 300 such series in numpy the start was 0 in half of them, within 9 % of the span in 99 %,
  // within 20 % in all).
  EXPECT_LE(e.start, n / 4);
  EXPECT_NEAR(e.tau, 9.0, 2.0);
}

// 20 AR(1) series (tau 9) of 10000 samples whose first 2000 are shifted by 3 standard
// deviations. The transient's end is never missed by more than one grid step early (the
// shifted samples inflate tau at once), and lies within 10 % of the span after the true end in
// at least 18 of 20 series, within 25 % in all: past the end n_eff(t0) is flat to within the
// scatter of tau, so the maximum wanders later (over 300 such series in numpy, 95 % were within
// 4 % of the span, 99 % within 9 % and all within 19 %).
TEST(Equilibration, ShiftedStartIsFound) {
  std::mt19937_64 rng(41);
  const std::size_t n = 10000, end = 2000;
  const double shift = 3.0 / std::sqrt(1.0 - 0.8 * 0.8);
  int close = 0;
  for (int r = 0; r < 20; ++r) {
    std::vector<double> x = testing::ar1(n, 0.8, rng);
    for (std::size_t i = 0; i < end; ++i) x[i] += shift;
    const Equilibration e = detect_equilibration(x, 0.01);
    std::cout << "t_eq " << e.start << " (true " << end << ")" << (r == 19 ? "\n" : ", ");
    EXPECT_GE(e.start + e.step, end);
    EXPECT_LE(e.start, end + n / 4);
    close += e.start <= end + n / 10;
    EXPECT_NEAR(e.t_eq_s, 0.01 * static_cast<double>(e.start), 1e-12);
  }
  EXPECT_GE(close, 18);
}

}  // namespace
}  // namespace chutewave::analysis
