// Regime classification against synthetic runs with known regimes (issues 3, 35): every criterion
// an estimate with its interval, met, not met or undecided, and the regime decided only when
// every criterion on its path is.
#include "analysis/classify.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>
#include <random>

#include "analysis/metrics.hpp"
#include "analysis/spectrum_file.hpp"
#include "analysis/student_t.hpp"
#include "common/errors.hpp"
#include "synthetic.hpp"

namespace chutewave::analysis {
namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;
constexpr double d = 0.002, g = 9.81;
// 60 s sampled every 10 ms; blocks of 5 s hold 6.5 periods of the 1.3 Hz wave.
constexpr std::size_t n = 6001;
constexpr double dt = 0.01;
constexpr double f_wave = 1.3;

AnalysisConfig config() {
  AnalysisConfig c;
  c.block = 5.0;
  c.min_n_eff = 20.0;
  return c;
}

Classification run_classify(const testing::SyntheticRun& r, const AnalysisConfig& c) {
  const RunSeries s = testing::to_series(r);
  return classify(s, c, spectrum_of_run(s, c).spectrum);
}

const Criterion& criterion(const Classification& k, const std::string& name) {
  for (const auto& c : k.criteria)
    if (c.name == name) return c;
  throw std::runtime_error("no criterion " + name);
}

// z_COM: a wave of amplitude a_m with envelope env(t) on top of noise; v_y = vy(t) + noise.
testing::SyntheticRun wave_run(double a_m, const testing::Signal& env, const testing::Signal& vy,
                               double z_noise = 0.05 * d, double v_noise = 0.05,
                               std::size_t samples = n) {
  auto zn = std::make_shared<testing::Noise>(z_noise, 11);
  auto vn = std::make_shared<testing::Noise>(v_noise, 12);
  return testing::make_run(
      samples, dt, 0.0,
      [=](double t) { return 0.025 + a_m * env(t) * std::sin(two_pi * f_wave * t) + (*zn)(); },
      [=](double t) { return vy(t) + (*vn)(); });
}

// <v_y> wandering about its mean as an Ornstein-Uhlenbeck process of correlation time tau_s and
// deviation sigma (a held flow's mean speed, docs/branches.md), tabulated on the sample grid.
testing::Signal wander(double mean, double sigma, double tau_s, std::size_t samples,
                       std::uint64_t seed) {
  auto v = std::make_shared<std::vector<double>>(samples);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> z(0.0, 1.0);
  const double a = std::exp(-dt / tau_s), s = sigma * std::sqrt(1.0 - a * a);
  double x = sigma * z(rng);
  for (auto& y : *v) {
    y = mean + x;
    x = a * x + s * z(rng);
  }
  return [v](double t) {
    const auto i = static_cast<std::size_t>(std::llround(t / dt));
    return (*v)[std::min(i, v->size() - 1)];
  };
}

const testing::Signal constant = [](double) { return 1.0; };
const testing::Signal steady_flow = [](double) { return -3.0; };

TEST(Classify, ConstantAmplitudeWaveIsDecidedOscillatoryWithItsIntervals) {
  const auto k = run_classify(wave_run(0.75 * d, constant, steady_flow), config());
  EXPECT_EQ(k.regime, "oscillatory");
  EXPECT_TRUE(k.decided) << "open: " << (k.open.empty() ? "" : k.open.front());
  const RunEstimates& e = k.estimates;
  EXPECT_TRUE(e.amplitude_d.contains(0.75) || std::abs(e.amplitude_d.value - 0.75) < 0.01)
      << e.amplitude_d.value << " +- " << e.amplitude_d.half_width;
  EXPECT_NEAR(e.frequency_hz.value, f_wave, 0.01 * f_wave);
  EXPECT_NEAR(e.scaled_frequency.value, e.frequency_hz.value * std::sqrt(d / g), 1e-12);
  EXPECT_TRUE(e.accel_g.contains(0.0)) << e.accel_g.value << " +- " << e.accel_g.half_width;
  EXPECT_TRUE(e.amplitude_trend.contains(0.0));
  EXPECT_NEAR(e.mean_vy.value, -3.0, 0.01);
  EXPECT_EQ(criterion(k, "accelerated").state, CriterionState::not_met);
  EXPECT_EQ(criterion(k, "wave").state, CriterionState::met);
  EXPECT_EQ(criterion(k, "decaying").state, CriterionState::not_met);
  EXPECT_DOUBLE_EQ(e.collapsed_share, 0.0);
}

TEST(Classify, ExponentiallyDecayingEnvelopeIsDecidedDecayingAtItsRate) {
  // little noise, so that the block amplitude (sqrt(A^2 + 2 s^2)) follows the envelope to its end
  const auto k = run_classify(
      wave_run(
          0.75 * d, [](double t) { return std::exp(-t / 20.0); }, steady_flow, 0.002 * d),
      config());
  EXPECT_EQ(k.regime, "decaying");
  EXPECT_TRUE(k.decided);
  EXPECT_TRUE(k.estimates.amplitude_trend.contains(-0.05) ||
              std::abs(k.estimates.amplitude_trend.value + 0.05) < 0.003)
      << k.estimates.amplitude_trend.value << " +- " << k.estimates.amplitude_trend.half_width;
  EXPECT_EQ(criterion(k, "decaying").state, CriterionState::met);
}

TEST(Classify, FreeFallIsDecidedAccelerated) {
  const auto k = run_classify(wave_run(0.0, constant, [](double t) { return -g * t; }), config());
  EXPECT_EQ(k.regime, "accelerated");
  EXPECT_TRUE(k.decided);
  EXPECT_NEAR(k.estimates.accel_g.value, 1.0, 1e-3);
  // the span keeps half the record even though <v_y> never settles
  EXPECT_LE(k.window.t_eq_s, 30.0 + 1e-9);
}

TEST(Classify, SlowGainOfSpeedAtATenthOfGIsDecidedAccelerated) {
  const auto k =
      run_classify(wave_run(0.0, constant, [](double t) { return -3.0 - 0.1 * g * t; }), config());
  EXPECT_EQ(k.regime, "accelerated");
  EXPECT_TRUE(k.decided);
  EXPECT_TRUE(k.estimates.accel_g.contains(0.1));
}

TEST(Classify, NoFlowIsDecidedJammed) {
  const auto k = run_classify(wave_run(
                                  0.0, constant, [](double) { return 0.0; }, 0.0, 0.0),
                              config());
  EXPECT_EQ(k.regime, "jammed");
  EXPECT_TRUE(k.decided);
  EXPECT_EQ(criterion(k, "jammed").state, CriterionState::met);
}

TEST(Classify, NoisyFlowWithoutToneIsDecidedSteady) {
  const auto k = run_classify(wave_run(0.0, constant, steady_flow), config());
  EXPECT_EQ(k.regime, "steady");
  EXPECT_TRUE(k.decided);
  EXPECT_EQ(criterion(k, "wave").state, CriterionState::not_met);
  // the block amplitude of white noise of deviation s: sqrt(2) s
  EXPECT_NEAR(k.estimates.amplitude_d.value, std::sqrt(2.0) * 0.05, 0.005);
}

TEST(Classify, SmallSustainedWaveBelowTheAmplitudeCutIsAWave) {
  // 0.1 d, below analysis.oscillation_amplitude = 0.25 d, but a clear line: not forced to steady
  const auto k = run_classify(wave_run(0.1 * d, constant, steady_flow, 0.01 * d), config());
  EXPECT_EQ(k.regime, "oscillatory");
  EXPECT_TRUE(k.decided);
  EXPECT_NEAR(k.estimates.amplitude_d.value, 0.1, 0.005);
}

TEST(Classify, WanderingMeanSpeedOfAHeldFlowIsNoAcceleration) {
  // <v_y> wanders by 1 m/s with a correlation time of 1 s: over 60 s the mean acceleration's
  // interval lies clear below 0.05 g; over its first 4 s (a few tau) nothing is decided
  const auto vy = wander(-14.0, 1.0, 1.0, n, 3);
  const auto k = run_classify(wave_run(0.75 * d, constant, vy), config());
  EXPECT_EQ(criterion(k, "accelerated").state, CriterionState::not_met)
      << k.estimates.accel_g.value << " +- " << k.estimates.accel_g.half_width;
  EXPECT_EQ(k.regime, "oscillatory");

  const auto short_k =
      run_classify(wave_run(0.75 * d, constant, vy, 0.05 * d, 0.05, 401), config());
  EXPECT_FALSE(short_k.decided);
  EXPECT_NE(std::find(short_k.open.begin(), short_k.open.end(), "accelerated"), short_k.open.end());
}

// The mean acceleration of a span too short for the lag window (n_eff < min_n_eff) is the line
// through its batch means: over 1000 spans of 20 s of a held flow whose <v_y> wanders as an
// Ornstein-Uhlenbeck process (1 m/s, correlation time 0.5 s, so tau = 1 + 2 sum rho = 1 s and
// n_eff = 20), its 95 % interval covers the true zero as batch means of batches 2 tau long allow
// (their variance is short by about tau / (2 L) = 25 %: measured 93 %), and it is as narrow as
// the series allows:
// the ordinary least-squares error of such a series is sigma sqrt(12 tau / T^3).
TEST(Classify, BatchLineOfAShortHeldSpanCoversZeroAndIsAsNarrowAsTheSeriesAllows) {
  AnalysisConfig c = config();
  c.min_n_eff = 1e9;  // never enough for the lag window: every replicate takes the batch line
  constexpr std::size_t samples = 2001, replicates = 1000;
  constexpr double sigma = 1.0, tau_ou = 0.5, span = 20.0;
  int covered = 0, batch_path = 0;
  double width = 0.0;
  for (std::size_t r = 0; r < replicates; ++r) {
    const auto vy = wander(-14.0, sigma, tau_ou, samples, 1000 + r);
    const RunSeries s = testing::to_series(wave_run(0.0, constant, vy, 0.05 * d, 0.0, samples));
    AnalysisWindow w;
    w.count = samples;
    w.t_end = span;
    const Estimate a = estimate_run(s, c, w).accel_g;
    if (a.dof == 8.0) ++batch_path;  // 10 batches, 2 parameters
    if (a.contains(0.0)) ++covered;
    width += a.half_width / replicates;
  }
  EXPECT_EQ(batch_path, static_cast<int>(replicates));
  const double coverage = static_cast<double>(covered) / replicates;
  EXPECT_GE(coverage, 0.90) << "batch-line interval of the mean acceleration too narrow";
  EXPECT_LE(coverage, 0.98) << "batch-line interval of the mean acceleration too wide";
  // t on the batch line's 8 degrees of freedom times the series' least-squares error
  const double ideal = student_t_quantile(0.975, 8.0) * sigma *
                       std::sqrt(12.0 * 2.0 * tau_ou / (span * span * span)) / g;
  EXPECT_LT(width, 1.5 * ideal) << "mean half-width " << width << " g";
  EXPECT_GT(width, 0.6 * ideal) << "mean half-width " << width << " g";
  std::cout << "coverage " << coverage << ", mean half-width " << width << " g against " << ideal
            << " g\n";
}

// A held flow that collapses into free fall for its last few seconds (as the band's edge at 0.44
// does for 4-5 s before its wave brakes it again) has a span's slope clear of the threshold, but
// its first half is held: no sustained fall, so `accelerated` stays open.
TEST(Classify, CollapseIntoFreeFallForTheSecondHalfIsNoSustainedFall) {
  const auto held = wander(-16.0, 1.0, 0.5, n, 7);
  const auto vy = [held](double t) { return t < 30.0 ? held(t) : held(t) - g * (t - 30.0); };
  AnalysisConfig c = config();
  const RunSeries s = testing::to_series(wave_run(0.75 * d, constant, vy));
  AnalysisWindow w;
  w.count = n;
  w.t_end = 60.0;
  const Classification k = decide(estimate_run(s, c, w), spectrum_of_run(s, c).spectrum, w, s, c);
  EXPECT_GT(k.estimates.accel_g.lower(), c.accel_slope) << "the whole span's slope";
  EXPECT_LT(k.estimates.accel_g_halves[0].upper(), c.accel_slope) << "the held first half";
  EXPECT_GT(k.estimates.accel_g_halves[1].lower(), c.accel_slope) << "the falling second half";
  EXPECT_EQ(criterion(k, "accelerated").state, CriterionState::undecided);
  EXPECT_FALSE(k.decided);
}

TEST(Classify, AccelerationAtItsThresholdIsUndecidedWithItsBestEstimate) {
  AnalysisConfig c = config();
  c.accel_slope = 0.1;  // the flow gains speed at exactly 0.1 g
  const auto k =
      run_classify(wave_run(
                       0.0, constant, [](double t) { return -3.0 - 0.1 * g * t; }, 0.05 * d, 2.0),
                   c);
  EXPECT_EQ(criterion(k, "accelerated").state, CriterionState::undecided);
  EXPECT_FALSE(k.decided);
  ASSERT_FALSE(k.open.empty());
  EXPECT_EQ(k.open.front(), "accelerated");
  EXPECT_EQ(k.regime, k.estimates.accel_g.value > 0.1 ? "accelerated" : "steady");
}

TEST(Classify, TransientIsFoundFromTheSeriesAndLeftOut) {
  // the flow speeds up to -3 m/s over its first 10 s (tau 2 s), then holds
  const auto k = run_classify(
      wave_run(0.0, constant, [](double t) { return -3.0 * (1.0 - std::exp(-t / 2.0)); }),
      config());
  EXPECT_GE(k.window.t_eq_s, 4.0);
  EXPECT_LE(k.window.t_eq_s, 20.0);
  EXPECT_EQ(k.regime, "steady");
  EXPECT_TRUE(k.decided);
}

TEST(Classify, CollapsesOfAWaveAreItsShareAndNoReasonToCallItUnsettled) {
  // the wave is gone in two of the blocks (20-30 s) and re-engages
  const auto env = [](double t) { return t >= 20.0 && t < 30.0 ? 0.02 : 1.0; };
  const auto k = run_classify(wave_run(0.75 * d, env, steady_flow), config());
  EXPECT_EQ(k.regime, "oscillatory");
  EXPECT_NEAR(k.estimates.collapsed_share,
              2.0 / static_cast<double>(k.estimates.blocks.amplitude.size()), 1e-12);
}

TEST(Classify, TooShortABlockIsAnErrorNamingTheKey) {
  AnalysisConfig c = config();
  c.block = 0.02;  // 2 samples of 10 ms
  try {
    run_classify(wave_run(0.75 * d, constant, steady_flow), c);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("analysis.block"), std::string::npos) << e.what();
  }
}

TEST(Classify, TimeOriginDoesNotChangeTheAnalysis) {
  // The same record starting at t = 0 and at t = 1234.5 s (e.g. a run continued from a file).
  const auto make = [](double t0) {
    auto zn = std::make_shared<testing::Noise>(0.05 * d, 11);
    auto vn = std::make_shared<testing::Noise>(0.05, 12);
    return testing::make_run(
        n, dt, t0,
        [=](double t) {
          return 0.025 + 0.75 * d * std::sin(two_pi * f_wave * (t - t0) + 0.3) + (*zn)();
        },
        [=](double) { return -3.0 + (*vn)(); });
  };
  const AnalysisConfig c = config();
  const auto ka = run_classify(make(0.0), c), kb = run_classify(make(1234.5), c);
  EXPECT_NEAR(kb.window.t_start - ka.window.t_start, 1234.5, 1e-6);
  EXPECT_EQ(ka.regime, "oscillatory");
  EXPECT_EQ(kb.regime, "oscillatory");
  for (std::size_t i = 0; i < ka.criteria.size(); ++i)
    EXPECT_NEAR(ka.criteria[i].value, kb.criteria[i].value,
                1e-5 * (1.0 + std::abs(ka.criteria[i].value)))
        << ka.criteria[i].name;
}

TEST(Classify, MetricsHoldTheEstimatesAndTheDecision) {
  const auto r = wave_run(0.75 * d, constant, steady_flow);
  RunSeries s = testing::to_series(r);
  s.phi_target = 0.35;
  const AnalysisConfig c = config();
  const SpectrumRecord spec = spectrum_of_run(s, c);
  const auto k = classify(s, c, spec.spectrum);
  const auto m = metrics_json(s, spec.spectrum, c, k);
  for (const char* key : {"walls",
                          "phi",
                          "phi_target",
                          "seed",
                          "regime",
                          "decided",
                          "open",
                          "t_eq_s",
                          "span",
                          "estimates",
                          "blocks",
                          "collapsed_share",
                          "line",
                          "frequency_hz",
                          "scaled_frequency",
                          "amplitude_m",
                          "mean_vy_final",
                          "temperature_lo_final",
                          "temperature_hi_final",
                          "thresholds",
                          "criteria",
                          "criteria_order"})
    EXPECT_TRUE(m.contains(key)) << "metrics.json lacks " << key;
  EXPECT_EQ(m["format"], "chutewave-metrics/2");
  EXPECT_EQ(m["regime"], "oscillatory");
  EXPECT_EQ(m["decided"], true);
  EXPECT_TRUE(m["open"].empty());
  EXPECT_DOUBLE_EQ(m["phi_target"].get<double>(), 0.35);
  for (const char* name : {"accel_g", "accel_g_first_half", "accel_g_second_half", "mean_vy",
                           "speed", "amplitude_d", "amplitude_trend", "frequency_hz",
                           "scaled_frequency", "temperature_lo", "temperature_hi"}) {
    ASSERT_TRUE(m["estimates"].contains(name)) << name;
    for (const char* f : {"value", "half_width", "lower", "upper", "n_eff", "tau_s", "enough"})
      EXPECT_TRUE(m["estimates"][name].contains(f)) << name << "." << f;
  }
  for (const char* name : {"accelerated", "jammed", "wave", "decaying"}) {
    ASSERT_TRUE(m["criteria"].contains(name)) << name;
    EXPECT_TRUE(m["criteria"][name]["state"] == "met" || m["criteria"][name]["state"] == "not met")
        << name;
  }
  EXPECT_DOUBLE_EQ(m["criteria"]["accelerated"]["threshold"].get<double>(), c.accel_slope);
  EXPECT_NEAR(m["frequency_hz"].get<double>(), f_wave, 0.01 * f_wave);
  EXPECT_NEAR(m["amplitude_m"].get<double>(), 0.75 * d, 0.02 * 0.75 * d);
  EXPECT_DOUBLE_EQ(m["slope_vy_accel"].get<double>(), -k.estimates.accel_g.value * g);
  EXPECT_DOUBLE_EQ(m["t_eq_s"].get<double>(), k.window.t_eq_s);
  EXPECT_EQ(m["blocks"]["amplitude_d"].size(), k.estimates.blocks.amplitude.size());
}

}  // namespace
}  // namespace chutewave::analysis
