// Regime classification against synthetic runs with known regimes (issue 3), and the flip of
// each decision when its threshold moves past the measured value.
#include "analysis/classify.hpp"
#include "analysis/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analysis/spectrum_file.hpp"
#include "common/errors.hpp"
#include "synthetic.hpp"

namespace chutewave::analysis {
namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;
constexpr double d = 0.002, g = 9.81;
// 60 s sampled every 10 ms; default skip_fraction 0.1 leaves 6 .. 60 s, 5 windows of 10.8 s.
constexpr std::size_t n = 6001;
constexpr double dt = 0.01;
constexpr double f_wave = 1.3;  // Hz: 14 periods per window

Classification run_classify(const testing::SyntheticRun& r, const AnalysisConfig& c) {
  const RunSeries s = testing::to_series(r);
  const Spectrum& peak = spectrum_of_run(s, c).spectrum;
  return classify(s, c, peak.peak_found ? peak.frequency_hz : 0.0);
}

const Criterion& criterion(const Classification& k, const std::string& name) {
  for (const auto& c : k.criteria)
    if (c.name == name) return c;
  throw std::runtime_error("no criterion " + name);
}

// z_COM: a wave of amplitude a_m with envelope env(t) on top of noise; v_y = vy(t) + noise.
testing::SyntheticRun wave_run(double a_m, const testing::Signal& env, const testing::Signal& vy,
                               double z_noise = 0.05 * d, double v_noise = 0.05) {
  auto zn = std::make_shared<testing::Noise>(z_noise, 11);
  auto vn = std::make_shared<testing::Noise>(v_noise, 12);
  return testing::make_run(
      n, dt, 0.0,
      [=](double t) { return 0.025 + a_m * env(t) * std::sin(two_pi * f_wave * t) + (*zn)(); },
      [=](double t) { return vy(t) + (*vn)(); });
}

const testing::Signal constant = [](double) { return 1.0; };
const testing::Signal steady_flow = [](double) { return -3.0; };

TEST(Classify, ConstantAmplitudeOscillationIsOscillatory) {
  const auto k = run_classify(wave_run(0.75 * d, constant, steady_flow), AnalysisConfig{});
  EXPECT_EQ(k.regime, "oscillatory");
  EXPECT_NEAR(criterion(k, "last_part_amplitude").value, 0.75, 0.02);
  EXPECT_NEAR(criterion(k, "amplitude_ratio").value, 1.0, 0.05);
  EXPECT_NEAR(k.mean_vy_final, -3.0, 0.01);
  EXPECT_NEAR(criterion(k, "periods_per_part").value, f_wave * 54.0 / 5.0, 0.02);
}

TEST(Classify, ExponentiallyDecayingEnvelopeIsDecaying) {
  const auto env = [](double t) { return std::exp(-(t - 6.0) / 8.0); };
  const auto k = run_classify(wave_run(1.5 * d, env, steady_flow), AnalysisConfig{});
  EXPECT_EQ(k.regime, "decaying");
  EXPECT_TRUE(criterion(k, "strongest_part_amplitude").met);
  EXPECT_FALSE(criterion(k, "amplitude_ratio").met);
  // Last window centred at 54.6 s: envelope 1.5 d exp(-48.6 / 8) = 0.0034 d.
  EXPECT_LT(criterion(k, "last_part_amplitude").value, 0.05);
}

TEST(Classify, FreeFallIsAccelerated) {
  // v_y = -g t, even with a wave on z_COM: accelerated is tested first.
  const auto k =
      run_classify(wave_run(0.75 * d, constant, [](double t) { return -g * t; }), AnalysisConfig{});
  EXPECT_EQ(k.regime, "accelerated");
  EXPECT_NEAR(criterion(k, "accelerated").value, 1.0, 0.01) << "slope of -g t is not g";
  EXPECT_NEAR(k.slope_vy_final, -g, 0.1);
}

// The acceleration test (issue 21): the mean acceleration over a long window tells free fall and
// a slow but lasting gain of speed from a held wave whose mean speed wanders. The default study's
// setting: 4 s sampled every 1 ms, skip 2 s, a 17 Hz z_COM wave of 0.4 d.
constexpr double chute_dt = 1e-3;
constexpr std::size_t chute_n = 4001;
constexpr double chute_f = 17.0;

AnalysisConfig chute_config() {
  AnalysisConfig c;
  c.skip = 2.0;
  return c;
}

// Before issue 21 the slope was taken over final_window alone (the last 0.5 s here).
AnalysisConfig final_window_config() {
  AnalysisConfig c = chute_config();
  c.accel_window = c.final_window;
  return c;
}

testing::SyntheticRun chute_run(const testing::Signal& vy, const testing::Signal& env,
                                std::uint64_t seed = 21) {
  auto zn = std::make_shared<testing::Noise>(0.05 * d, seed);
  auto vn = std::make_shared<testing::Noise>(0.05, seed + 1);
  return testing::make_run(
      chute_n, chute_dt, 0.0,
      [=](double t) { return 0.025 + 0.4 * d * env(t) * std::sin(two_pi * chute_f * t) + (*zn)(); },
      [=](double t) { return vy(t) + (*vn)(); });
}

TEST(ClassifyAcceleration, FreeFallWithNoiseIsAccelerated) {
  auto kick = std::make_shared<testing::Noise>(0.3, 5);  // collisional noise on <v_y>, 0.3 m/s
  const auto r = chute_run([=](double t) { return -g * t + (*kick)(); }, constant);
  const auto k = run_classify(r, chute_config());
  EXPECT_EQ(k.regime, "accelerated");
  EXPECT_NEAR(criterion(k, "accelerated").value, 1.0, 0.01) << "the walls carry no weight";
  EXPECT_NEAR(k.accel_t_start, 2.0, 1e-9) << "default accel_window is the whole analysis window";
  EXPECT_EQ(k.accel_count, 2001u);
}

TEST(ClassifyAcceleration, WanderingMeanSpeedUnderAWaveIsOscillatory) {
  // <v_y> = -11.4 m/s wandering by +-0.5 m/s with a 1 s period (twice the old final window), at
  // eight phases. Over the 2 s window the least-squares slope of A sin(2 pi t / 1 s + p) is at
  // most 3 A / (2 pi) = 0.24 m/s^2 = 0.024 g; over the last 0.5 s it reaches 0.25 g.
  int old_accelerated = 0;
  for (int i = 0; i < 8; ++i) {
    const double phase = two_pi * i / 8.0;
    const auto r =
        chute_run([=](double t) { return -11.4 + 0.5 * std::sin(two_pi * t + phase); }, constant);
    const auto k = run_classify(r, chute_config());
    EXPECT_EQ(k.regime, "oscillatory") << "phase " << phase;
    EXPECT_LT(std::abs(criterion(k, "accelerated").value), 0.0243 + 0.002) << "phase " << phase;
    EXPECT_NEAR(k.mean_vy_final, -11.4, 0.5);
    if (run_classify(r, final_window_config()).regime == "accelerated") ++old_accelerated;
  }
  // The final-window slope calls the same held wave accelerated at some phases: what the
  // default study's FR-FR 0.52 seed 4 showed.
  EXPECT_EQ(old_accelerated, 3) << "the 0.5 s slope is 0.18-0.25 g at three of the phases";
}

TEST(ClassifyAcceleration, RandomWalkWanderIsNotAcceleration) {
  // An Ornstein-Uhlenbeck wander of <v_y>: standard deviation 0.25 m/s (+-0.5 m/s at 2 sigma),
  // correlation time 0.1 s. The slope over T scatters by sqrt(24 sigma^2 tau / T^3): 0.014 g over
  // 2 s, 0.11 g over 0.5 s. Twenty realisations: none accelerated; the 0.5 s slope errs often.
  const double sigma = 0.25, tau = 0.1;
  int old_accelerated = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    auto noise = std::make_shared<testing::Noise>(1.0, 100 + seed);
    const double decay = std::exp(-chute_dt / tau);
    auto state = std::make_shared<double>(sigma * (*noise)());
    const auto r = chute_run(
        [=](double) {
          const double v = -11.4 + *state;
          *state = decay * *state + sigma * std::sqrt(1.0 - decay * decay) * (*noise)();
          return v;
        },
        constant, seed);
    const auto k = run_classify(r, chute_config());
    EXPECT_EQ(k.regime, "oscillatory")
        << "seed " << seed << ": " << criterion(k, "accelerated").value << " g";
    if (run_classify(r, final_window_config()).regime == "accelerated") ++old_accelerated;
  }
  EXPECT_GE(old_accelerated, 2);
}

TEST(ClassifyAcceleration, SlowGainOfSpeedAtATenthOfGIsAccelerated) {
  // The walls carry 90 % of the weight: the flow gains 1 m/s every second without bound, under
  // the same +-0.5 m/s wander and wave. It is still accelerating, not a developed flow.
  for (int i = 0; i < 8; ++i) {
    const double phase = two_pi * i / 8.0;
    const auto r =
        chute_run([=](double t) { return -8.0 - 0.1 * g * t + 0.5 * std::sin(two_pi * t + phase); },
                  constant);
    const auto k = run_classify(r, chute_config());
    EXPECT_EQ(k.regime, "accelerated") << "phase " << phase;
    EXPECT_NEAR(criterion(k, "accelerated").value, 0.1, 0.0243 + 0.002) << "phase " << phase;
  }
}

TEST(ClassifyAcceleration, LateEngagementIsAcceleratedOverTheWholeWindow) {
  // Free fall until 3.0 s, then held with a wave: over the 2 .. 4 s window the flow gained
  // 9.8 m/s, so the walls did not carry the weight there (accelerated). An acceleration window
  // after the engagement (here the last half, 3 .. 4 s) sees the held wave.
  const double te = 3.0;
  const auto r = chute_run([=](double t) { return -g * std::min(t, te); },
                           [=](double t) { return t > te ? 1.0 : 0.0; });
  const auto k = run_classify(r, chute_config());
  EXPECT_EQ(k.regime, "accelerated");
  // Least-squares slope of the hinge, free fall over the first fraction x = (te - t0) / T of the
  // window: g (3 x^2 - 2 x^3); t0 = 2 s, T = 2 s, x = 1/2: g / 2.
  EXPECT_NEAR(criterion(k, "accelerated").value, 0.5, 0.01);
  AnalysisConfig after = chute_config();
  after.accel_window = 0.5;
  const auto k2 = run_classify(r, after);
  EXPECT_NEAR(k2.accel_t_start, 3.0, 1e-9);
  EXPECT_EQ(k2.regime, "oscillatory");
}

TEST(ClassifyAcceleration, WindowTooShortForTheAccelerationWindowIsAnError) {
  // accel_window is a fraction of the analysis window, so it never runs past the data; a fraction
  // too small to hold 3 samples is refused, naming the key.
  AnalysisConfig c = chute_config();
  c.accel_window = 1e-4;  // 0.2 samples of 2001
  const auto r = chute_run([](double) { return -11.4; }, constant);
  try {
    run_classify(r, c);
    FAIL() << "no error for an acceleration window of 0.2 samples";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("analysis.accel_window = 0.0001"), std::string::npos)
        << e.what();
  }
}

TEST(Classify, NoFlowIsJammed) {
  const auto k = run_classify(wave_run(
                                  0.0, constant, [](double) { return 0.0; }, 0.01 * d, 1e-3),
                              AnalysisConfig{});
  EXPECT_EQ(k.regime, "jammed");
  EXPECT_LT(criterion(k, "jammed").value, 0.01);
}

TEST(Classify, NoisyFlowWithoutToneIsSteady) {
  const auto k = run_classify(wave_run(0.0, constant, steady_flow, 0.2 * d), AnalysisConfig{});
  EXPECT_EQ(k.regime, "steady");
  EXPECT_FALSE(criterion(k, "accelerated").met);
  EXPECT_FALSE(criterion(k, "jammed").met);
  EXPECT_FALSE(criterion(k, "strongest_part_prominence").met);
}

TEST(Classify, ConstantZcomIsSteadyNotAnError) {
  const auto r = testing::make_run(
      n, dt, 0.0, [](double) { return 0.025; }, steady_flow);
  const auto k = run_classify(r, AnalysisConfig{});
  EXPECT_EQ(k.regime, "steady");
  EXPECT_EQ(criterion(k, "strongest_part_prominence").value, 0.0);
}

// Near each threshold the regime flips when the threshold moves past the measured value.
struct Flip {
  const char* criterion;
  double AnalysisConfig::*threshold;
  const char* below;  // regime when the threshold is 2 % below the measured value
  const char* above;  // regime when it is 2 % above
};

void expect_flip(const testing::SyntheticRun& r, const Flip& f) {
  AnalysisConfig c;
  const double v = criterion(run_classify(r, c), f.criterion).value;
  c.*f.threshold = 0.98 * v;
  EXPECT_EQ(run_classify(r, c).regime, f.below)
      << f.criterion << " = " << v << ", threshold " << c.*f.threshold;
  c.*f.threshold = 1.02 * v;
  EXPECT_EQ(run_classify(r, c).regime, f.above)
      << f.criterion << " = " << v << ", threshold " << c.*f.threshold;
}

TEST(ClassifyThresholds, AccelSlopeFlipsAcceleratedAndOscillatory) {
  // Flow still speeding up at 0.3 g under a sustained wave.
  const auto r = wave_run(0.75 * d, constant, [](double t) { return -3.0 - 0.3 * g * t; });
  const auto k = run_classify(r, AnalysisConfig{});
  EXPECT_NEAR(criterion(k, "accelerated").value, 0.3, 0.005);
  expect_flip(r, {"accelerated", &AnalysisConfig::accel_slope, "accelerated", "oscillatory"});
}

TEST(ClassifyThresholds, JammedSpeedFlipsJammedAndSteady) {
  // Creeping flow at 0.02 m/s = 0.143 sqrt(g d).
  const auto r = wave_run(
      0.0, constant, [](double) { return -0.02; }, 0.05 * d, 1e-3);
  const auto k = run_classify(r, AnalysisConfig{});
  EXPECT_NEAR(criterion(k, "jammed").value, 0.02 / std::sqrt(g * d), 0.002);
  expect_flip(r, {"jammed", &AnalysisConfig::jammed_speed, "steady", "jammed"});
}

TEST(ClassifyThresholds, MinProminenceFlipsOscillatoryDecayingAndSteady) {
  // A weak tone (0.3 d) in strong noise (0.6 d) keeps a finite prominence in every window.
  const auto r = wave_run(0.3 * d, constant, steady_flow, 0.6 * d);
  AnalysisConfig c;
  const auto k = run_classify(r, c);
  const double top = criterion(k, "strongest_part_prominence").value;
  const double end = criterion(k, "last_part_prominence").value;
  ASSERT_GT(top, 10.0);
  ASSERT_GT(end, 10.0);
  c.min_prominence = 0.98 * std::min(top, end);
  EXPECT_EQ(run_classify(r, c).regime, "oscillatory") << "threshold " << c.min_prominence;
  // Past the strongest window's prominence there is no clear oscillation at all.
  c.min_prominence = 1.02 * top;
  EXPECT_EQ(run_classify(r, c).regime, "steady") << "threshold " << c.min_prominence;
  // Past the last window's alone, the oscillation was clear but has not held up.
  if (end < 0.98 * top) {
    c.min_prominence = 0.5 * (end + top);
    EXPECT_EQ(run_classify(r, c).regime, "decaying") << "threshold " << c.min_prominence;
  } else {
    c.min_prominence = 1.02 * end;
    EXPECT_EQ(run_classify(r, c).regime, top > c.min_prominence ? "decaying" : "steady");
  }
}

TEST(ClassifyThresholds, OscillationAmplitudeFlipsDecayingAndSteady) {
  // Slow decay, A(t) = 1.5 d exp(-t / 100 s): the largest window amplitude decides whether
  // there was a clear oscillation at all.
  const auto env = [](double t) { return std::exp(-t / 100.0); };
  const auto r = wave_run(1.5 * d, env, steady_flow);
  EXPECT_EQ(run_classify(r, AnalysisConfig{}).regime, "oscillatory");
  AnalysisConfig c;
  const auto k = run_classify(r, c);
  const double a_max = criterion(k, "strongest_part_amplitude").value;
  const double a_last = criterion(k, "last_part_amplitude").value;
  ASSERT_LT(a_last, 0.9 * a_max);
  // Between the last and the largest amplitude: the wave was clear but has not held up.
  c.oscillation_amplitude = 0.5 * (a_last + a_max);
  EXPECT_EQ(run_classify(r, c).regime, "decaying");
  expect_flip(r, {"strongest_part_amplitude", &AnalysisConfig::oscillation_amplitude, "decaying",
                  "steady"});
  expect_flip(r, {"last_part_amplitude", &AnalysisConfig::oscillation_amplitude, "oscillatory",
                  "decaying"});
}

TEST(ClassifyThresholds, DecayRatioFlipsOscillatoryAndDecaying) {
  const auto env = [](double t) { return std::exp(-t / 100.0); };
  const auto r = wave_run(1.5 * d, env, steady_flow);
  const double ratio = criterion(run_classify(r, AnalysisConfig{}), "amplitude_ratio").value;
  // Last window centred at 54.6 s, largest earlier one at 11.4 s: exp(-43.2 / 100) = 0.649.
  EXPECT_NEAR(ratio, std::exp(-43.2 / 100.0), 0.02);
  expect_flip(r, {"amplitude_ratio", &AnalysisConfig::decay_ratio, "oscillatory", "decaying"});
}

TEST(ClassifyThresholds, MinPeriodsSetsThePartsThenFlipsOscillatoryAndSteady) {
  // 1.3 Hz over 54 s: 70.2 periods. With min_periods up to 70.2 / 5 there are 5 parts; above it
  // fewer, down to 2 parts of 35.1 periods; above that no part can hold the wave.
  const auto r = wave_run(0.75 * d, constant, steady_flow);
  AnalysisConfig c;
  EXPECT_EQ(run_classify(r, c).parts, 5);
  c.min_periods = 20.0;  // floor(70.2 / 20) = 3 parts of 23.4 periods
  const auto k3 = run_classify(r, c);
  EXPECT_EQ(k3.parts, 3);
  EXPECT_EQ(k3.regime, "oscillatory");
  EXPECT_NEAR(criterion(k3, "periods_per_part").value, f_wave * 54.0 / 3.0, 0.05);
  // Past 2 parts' worth, the wave cannot be resolved: the regime flips at 35.1 periods.
  c.min_periods = 0.98 * f_wave * 54.0 / 2.0;
  auto k = run_classify(r, c);
  EXPECT_EQ(k.parts, 2);
  EXPECT_EQ(k.regime, "oscillatory") << "min_periods " << c.min_periods;
  const double two_parts = criterion(k, "periods_per_part").value;
  EXPECT_NEAR(two_parts, f_wave * 54.0 / 2.0, 0.05);
  c.min_periods = 1.02 * two_parts;
  k = run_classify(r, c);
  EXPECT_EQ(k.parts, 2);
  EXPECT_EQ(k.regime, "steady") << "min_periods " << c.min_periods;
}

TEST(Classify, ShortRecordUsesFewerParts) {
  // 3 Hz over a 1.8 s window: 5.4 periods, too few for 5 parts of 2 periods; 2 parts of 2.7.
  auto zn = std::make_shared<testing::Noise>(0.01 * d, 3);
  const auto r = testing::make_run(
      2001, 1e-3, 0.0, [=](double t) { return 0.006 + d * std::sin(two_pi * 3.0 * t) + (*zn)(); },
      steady_flow);
  AnalysisConfig c;
  c.skip = 0.2;
  const auto k = run_classify(r, c);
  EXPECT_EQ(k.parts, 2);
  EXPECT_EQ(k.regime, "oscillatory");
  EXPECT_NEAR(criterion(k, "periods_per_part").value, 2.7, 0.02);
}

TEST(Classify, FinalWindowMeansAreThoseOfTheLastQuarter) {
  // make_run sets T_lo = 1 + t and T_hi = 2 + t/2; the final window is the last 25 % of
  // 6 .. 60 s, i.e. 46.5 .. 60 s, centred at 53.25 s.
  const auto k = run_classify(wave_run(0.0, constant, steady_flow), AnalysisConfig{});
  EXPECT_NEAR(k.final_t_start, 46.5, 0.011);
  EXPECT_NEAR(k.temperature_lo_final, 1.0 + 53.25, 0.01);
  EXPECT_NEAR(k.temperature_hi_final, 2.0 + 0.5 * 53.25, 0.01);
}

TEST(Classify, ThresholdsHoldAtAnotherScale) {
  // The same flow at d = 20 mm: lengths scale with d, times with sqrt(d/g), speeds with
  // sqrt(g d). The dimensionless criteria, and the regime, must not change.
  const double s = 10.0;
  const double ts = std::sqrt(s);  // time scale factor
  auto zn = std::make_shared<testing::Noise>(0.05 * d * s, 11);
  auto vn = std::make_shared<testing::Noise>(0.05 * ts, 12);
  const auto small = wave_run(0.75 * d, constant, steady_flow);
  auto big = testing::make_run(
      n, dt * ts, 0.0,
      [=](double t) {
        return 0.025 * s + 0.75 * d * s * std::sin(two_pi * f_wave / ts * t) + (*zn)();
      },
      [=](double) { return -3.0 * ts + (*vn)(); });
  big.d = d * s;
  const auto a = run_classify(small, AnalysisConfig{}), b = run_classify(big, AnalysisConfig{});
  EXPECT_EQ(a.regime, b.regime);
  for (const auto& name : {"jammed", "periods_per_part", "last_part_amplitude"})
    EXPECT_NEAR(criterion(a, name).value, criterion(b, name).value,
                1e-3 * std::abs(criterion(a, name).value))
        << name;
}

TEST(Classify, TimeOriginDoesNotChangeTheAnalysis) {
  // The same record starting at t = 0 and at t = 1234.5 s (e.g. a run continued from a file).
  const auto make = [](double t0) {
    auto zn = std::make_shared<testing::Noise>(0.05 * d, 11);
    return testing::make_run(
        n, dt, t0,
        [=](double t) {
          return 0.025 + 0.75 * d * std::sin(two_pi * f_wave * (t - t0) + 0.3) + (*zn)();
        },
        steady_flow);
  };
  const RunSeries a = testing::to_series(make(0.0)), b = testing::to_series(make(1234.5));
  const AnalysisConfig c;
  const auto sa = spectrum_of_run(a, c), sb = spectrum_of_run(b, c);
  EXPECT_NEAR(sb.window.t_start - sa.window.t_start, 1234.5, 1e-6);
  EXPECT_NEAR(sa.spectrum.frequency_hz, sb.spectrum.frequency_hz, 1e-6 * f_wave);
  EXPECT_NEAR(sa.spectrum.amplitude, sb.spectrum.amplitude, 1e-6 * d);
  const auto ka = classify(a, c, sa.spectrum.frequency_hz),
             kb = classify(b, c, sb.spectrum.frequency_hz);
  EXPECT_EQ(ka.regime, "oscillatory");
  EXPECT_EQ(kb.regime, "oscillatory");
  for (std::size_t i = 0; i < ka.criteria.size(); ++i)
    EXPECT_NEAR(ka.criteria[i].value, kb.criteria[i].value,
                1e-5 * (1.0 + std::abs(ka.criteria[i].value)))
        << ka.criteria[i].name;
}

TEST(Classify, MetricsHoldTheDesignKeys) {
  const auto r = wave_run(0.75 * d, constant, steady_flow);
  RunSeries s = testing::to_series(r);
  s.phi_target = 0.35;
  const AnalysisConfig c;
  const SpectrumRecord spec = spectrum_of_run(s, c);
  const auto k = classify(s, c, spec.spectrum.frequency_hz);
  const auto m = metrics_json(s, spec.spectrum, c, k);
  for (const char* key :
       {"walls", "phi", "phi_target", "seed", "regime", "frequency_hz", "scaled_frequency",
        "amplitude_m", "mean_vy_final", "temperature_lo_final", "temperature_hi_final", "window",
        "thresholds", "criteria"})
    EXPECT_TRUE(m.contains(key)) << "metrics.json lacks " << key;
  EXPECT_EQ(m["walls"], "FR-BS");
  EXPECT_EQ(m["regime"], "oscillatory");
  EXPECT_DOUBLE_EQ(m["phi"].get<double>(), 0.3512);
  EXPECT_DOUBLE_EQ(m["phi_target"].get<double>(), 0.35);
  EXPECT_EQ(m["seed"], 7);
  EXPECT_NEAR(m["frequency_hz"].get<double>(), f_wave, 0.005 * f_wave);
  EXPECT_NEAR(m["scaled_frequency"].get<double>(), f_wave * std::sqrt(d / g), 1e-4);
  EXPECT_NEAR(m["amplitude_m"].get<double>(), 0.75 * d, 0.05 * 0.75 * d);
  for (const char* name : {"accelerated", "jammed", "strongest_part_prominence", "periods_per_part",
                           "strongest_part_amplitude", "last_part_prominence",
                           "last_part_amplitude", "amplitude_ratio"}) {
    ASSERT_TRUE(m["criteria"].contains(name)) << name;
    EXPECT_TRUE(m["criteria"][name].contains("value")) << name;
    EXPECT_TRUE(m["criteria"][name].contains("threshold")) << name;
  }
  EXPECT_DOUBLE_EQ(m["criteria"]["accelerated"]["threshold"].get<double>(), c.accel_slope);
  EXPECT_EQ(m["window"]["parts"].size(), 5u);
  EXPECT_DOUBLE_EQ(m["thresholds"]["decay_ratio"].get<double>(), c.decay_ratio);
  EXPECT_DOUBLE_EQ(m["thresholds"]["accel_window"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(m["window"]["accel"]["t_start"].get<double>(), k.window.t_start);
  EXPECT_EQ(m["window"]["accel"]["n_samples"].get<std::size_t>(), k.window.count);
  EXPECT_DOUBLE_EQ(m["slope_vy_accel"].get<double>(), k.slope_vy_accel);
}

}  // namespace
}  // namespace chutewave::analysis
