// time.settle (issue 28): a run ends when its last two windows agree. Synthetic series with
// known answers through the shared classifier (judge_window, compare_windows), then real runs: a
// jammed packing stops at its second jammed window, a free fall at t_end, a flow whose windows
// never agree within the tolerances at settle.max, and the stop step is the same on 1 and 2
// threads and after a resume.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "config/load.hpp"
#include "integrator/simulation.hpp"
#include "output/output.hpp"
#include "run_helpers.hpp"
#include "settle/settle.hpp"

namespace cw = chutewave;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double d = 0.002, g = 9.81, pi = std::numbers::pi;

// /series rows every 1 ms over [t0, t1]: z_COM = z0 + a sin(2 pi f t), v_y = v(t).
template <class V>
std::vector<cw::SeriesRow> rows(double t0, double t1, double a, double f, V v) {
  std::vector<cw::SeriesRow> out;
  const auto n = static_cast<std::size_t>(std::llround((t1 - t0) / 1e-3));
  for (std::size_t i = 0; i <= n; ++i) {
    cw::SeriesRow r;
    r.t = t0 + 1e-3 * static_cast<double>(i);
    r.com = {0.005, 0.01, 0.025 + a * std::sin(2.0 * pi * f * r.t)};
    r.vel = {0.0, v(r.t), 0.0};
    out.push_back(r);
  }
  return out;
}

cw::SettleWindow judge(const std::vector<cw::SeriesRow>& s) {
  return cw::judge_window(s, 0, s.size(), d, g, cw::analysis::AnalysisConfig{});
}

const cw::SettleCheck& check(const std::vector<cw::SettleCheck>& cs, const std::string& name) {
  for (const auto& c : cs)
    if (c.name == name) return c;
  throw std::runtime_error("no check " + name);
}

bool all_met(const std::vector<cw::SettleCheck>& cs) {
  for (const auto& c : cs)
    if (!c.met) return false;
  return true;
}

}  // namespace

TEST(SettleWindows, FreeFallIsAcceleratedAtOneG) {
  const auto a = judge(rows(0.0, 1.0, 0.0, 0.0, [](double t) { return -g * t; }));
  const auto b = judge(rows(1.0, 2.0, 0.0, 0.0, [](double t) { return -g * t; }));
  EXPECT_EQ(a.regime, "accelerated");
  EXPECT_NEAR(a.accel_g, 1.0, 1e-9);
  EXPECT_NEAR(b.accel_g, 1.0, 1e-9);
  const auto cs = cw::compare_windows(a, b, cw::SettleSpec{});
  EXPECT_TRUE(all_met(cs)) << "a free fall at g is a settled state";
  EXPECT_EQ(cs.size(), 2u) << "no amplitude or frequency test without an oscillation";
}

TEST(SettleWindows, SteadyWaveAgreesAndAChangedAmplitudeOrFrequencyDoesNot) {
  auto flow = [](double) { return -15.0; };
  const auto a = judge(rows(0.0, 1.0, 1.4 * d, 20.0, flow));
  const auto b = judge(rows(1.0, 2.0, 1.4 * d, 20.0, flow));
  ASSERT_EQ(a.regime, "oscillatory");
  ASSERT_EQ(b.regime, "oscillatory");
  EXPECT_NEAR(a.frequency_hz, 20.0, 0.05);
  EXPECT_NEAR(a.amplitude_m, 1.4 * d, 0.02 * d);
  EXPECT_TRUE(all_met(cw::compare_windows(a, b, cw::SettleSpec{})));

  // 30 % larger: the amplitude test fails at a tolerance of 0.2 and holds at 0.35.
  const auto big = judge(rows(1.0, 2.0, 1.82 * d, 20.0, flow));
  const auto cs = cw::compare_windows(a, big, cw::SettleSpec{});
  EXPECT_FALSE(check(cs, "amplitude").met);
  EXPECT_NEAR(check(cs, "amplitude").value, 0.3 / 1.3, 0.01);
  EXPECT_TRUE(check(cs, "frequency").met);
  cw::SettleSpec loose;
  loose.amplitude_tolerance = 0.35;
  EXPECT_TRUE(all_met(cw::compare_windows(a, big, loose)));

  // 20 -> 22 Hz: 9 % apart, beyond the 5 % frequency tolerance.
  const auto fast = judge(rows(1.0, 2.0, 1.4 * d, 22.0, flow));
  const auto cf = cw::compare_windows(a, fast, cw::SettleSpec{});
  EXPECT_FALSE(check(cf, "frequency").met);
  EXPECT_NEAR(check(cf, "frequency").value, 2.0 / 22.0, 0.01);
}

TEST(SettleWindows, AWanderingMeanFlowDoesNotSettle) {
  // v_y wanders by 1 m/s over 4 s (the slopes of two 1 s windows differ by ~0.2 g), with a wave.
  auto wander = [](double t) { return -15.0 + 1.0 * std::sin(2.0 * pi * t / 4.0); };
  const auto a = judge(rows(0.0, 1.0, 1.4 * d, 20.0, wander));
  const auto b = judge(rows(1.0, 2.0, 1.4 * d, 20.0, wander));
  const auto cs = cw::compare_windows(a, b, cw::SettleSpec{});
  EXPECT_FALSE(check(cs, "accel").met);
  EXPECT_GT(check(cs, "accel").value, 0.1);
  EXPECT_FALSE(all_met(cs));
}

TEST(SettleWindows, JammedAndDifferentRegimesDisagree) {
  const auto jam = judge(rows(0.0, 1.0, 0.0, 0.0, [](double) { return 0.0; }));
  EXPECT_EQ(jam.regime, "jammed");
  const auto fall = judge(rows(1.0, 2.0, 0.0, 0.0, [](double t) { return -g * (t - 1.0); }));
  const auto cs = cw::compare_windows(jam, fall, cw::SettleSpec{});
  EXPECT_FALSE(check(cs, "same_regime").met);
  EXPECT_EQ(check(cs, "same_regime").detail, "jammed then accelerated");
}

namespace {

struct TempDir : cw::testing::TempDir {
  TempDir() : cw::testing::TempDir("chutewave-settle-test-") {}
};

std::string config(const std::string& walls, double phi, const std::string& time,
                   const std::string& snapshots = "[0.0, 0.1, 0.15]") {
  return "seed: 1\nbox: {lx: 0.012, ly: 0.012, lz: 0.012}\nwalls: " + walls +
         "\nparticles: {phi: " + std::to_string(phi) + "}\ntime: " + time +
         "\noutput: {sample_every: 1.0e-3, profile_every: 0.01, profile_bins: 6, snapshots: " +
         snapshots + "}\n";
}

struct Ran {
  cw::RunInfo info;
  cw::RunRecord rec;
  json settle;
};

Ran run(const cw::Config& c, const fs::path& out, std::uint64_t stop_after = 0,
        bool resume = false) {
  Ran r;
  const cw::RunStatus st = cw::testing::run_until(c, out, stop_after, resume);
  if (st == cw::RunStatus::done) {
    cw::read_run_file(out.string(), r.info, r.rec);
    r.settle = json::parse(r.info.settle);
  }
  return r;
}

}  // namespace

TEST(SettleRun, JammedPackingStopsAtItsSecondJammedWindowBeforeTMin) {
  TempDir tmp;
  const cw::Config c = cw::parse_config(
      config("{lo: flat-rough, hi: flat-rough}", 0.6,
             "{dt: 2.0e-6, t_end: 0.5, settle: {window: 0.1, max: 1.0}}", "[0.0, 0.1, 0.3]"),
      "jam.yaml");
  const Ran r = run(c, tmp.path / "jam.h5");
  EXPECT_TRUE(r.settle["settled"]);
  EXPECT_EQ(r.settle["reason"], "jammed");
  EXPECT_NEAR(r.rec.series.back().t, 0.2, 1e-12) << "boundaries at 0.1, 0.2: stops at the second";
  EXPECT_EQ(r.rec.series.size(), 201u);
  ASSERT_EQ(r.settle["windows"].size(), 2u);
  for (const auto& w : r.settle["windows"]) EXPECT_EQ(w["regime"], "jammed");
  ASSERT_EQ(r.rec.snapshots.size(), 2u) << "the snapshot at 0.3 s lies past the end: not written";
  EXPECT_NEAR(r.rec.snapshots.back().t, 0.1, 1e-12);
}

TEST(SettleRun, FreeFallStopsAtTMin) {
  TempDir tmp;
  const cw::Config c =
      cw::parse_config(config("{lo: flat-rough, hi: flat-rough}", 0.25,
                              "{dt: 2.0e-6, t_end: 0.3, settle: {window: 0.1, max: 1.0}}"),
                       "fall.yaml");
  const Ran r = run(c, tmp.path / "fall.h5");
  EXPECT_TRUE(r.settle["settled"]);
  EXPECT_EQ(r.settle["reason"], "agreed");
  EXPECT_NEAR(r.settle["t_end_s"].get<double>(), 0.3, 1e-12);
  EXPECT_NEAR(r.rec.series.back().t, 0.3, 1e-12);
  const auto& ws = r.settle["windows"];
  ASSERT_EQ(ws.size(), 3u) << "windows ending at 0.1, 0.2, 0.3";
  EXPECT_EQ(ws.back()["regime"], "accelerated");
  EXPECT_NEAR(ws.back()["accel_g"].get<double>(), 1.0, 0.01);
}

TEST(SettleRun, FlowWhoseWindowsNeverAgreeStopsUnsettledAtTMax) {
  TempDir tmp;
  // A cold release between a flat-rough and a bumpy-smooth wall: its mean flow changes by far
  // more than 1e-4 g from one 80 ms window to the next while it develops.
  const cw::Config c = cw::parse_config(
      config(
          "{lo: flat-rough, hi: bumpy-smooth}", 0.45,
          "{dt: 2.0e-6, t_end: 0.16, settle: {window: 0.08, max: 0.4, accel_tolerance: 1.0e-4}}"),
      "wander.yaml");
  const Ran r = run(c, tmp.path / "wander.h5");
  EXPECT_FALSE(r.settle["settled"]);
  EXPECT_EQ(r.settle["reason"], "max");
  EXPECT_NEAR(r.rec.series.back().t, 0.4, 1e-12);
  EXPECT_EQ(r.settle["windows"].size(), 5u) << "windows ending at 0.08, 0.16, ..., 0.4";
  bool accel_failed = false;
  for (const auto& ch : r.settle["checks"]) {
    if (ch["name"] == "accel") {
      accel_failed = !ch["met"].get<bool>();
      EXPECT_GT(ch["value"].get<double>(), 1.0e-4);
      EXPECT_EQ(ch["tolerance"].get<double>(), 1.0e-4);
    }
  }
  EXPECT_TRUE(accel_failed) << r.info.settle;
  EXPECT_NE(std::find(r.settle["failed"].begin(), r.settle["failed"].end(), "accel"),
            r.settle["failed"].end());
}

TEST(SettleRun, StopStepIsTheSameOnTwoThreadsAndAfterAResume) {
  TempDir tmp;
  const cw::Config c = cw::parse_config(
      config("{lo: flat-rough, hi: bumpy-smooth}", 0.45,
             "{dt: 2.0e-6, t_end: 0.16, settle: {window: 0.08, max: 0.8, accel_tolerance: 0.5}}"),
      "threads.yaml");
  Ran one, two;
  {
    const cw::testing::ThreadGuard threads;
    omp_set_num_threads(1);
    one = run(c, tmp.path / "one.h5");
    omp_set_num_threads(2);
    two = run(c, tmp.path / "two.h5");
  }
  // stopped between two boundaries after t_end (step 100 001 = 0.200002 s), then resumed
  ASSERT_EQ(cw::testing::run_until(c, tmp.path / "resumed.h5", 100001), cw::RunStatus::signalled);
  const Ran resumed = run(c, tmp.path / "resumed.h5", 0, true);

  ASSERT_GT(one.rec.series.size(), 0u);
  EXPECT_EQ(one.settle["t_end_s"], two.settle["t_end_s"]);
  EXPECT_EQ(one.settle["t_end_s"], resumed.settle["t_end_s"]);
  EXPECT_EQ(one.settle.dump(), two.settle.dump());
  EXPECT_EQ(one.settle.dump(), resumed.settle.dump());
  ASSERT_EQ(one.rec.series.size(), two.rec.series.size());
  ASSERT_EQ(one.rec.series.size(), resumed.rec.series.size());
  EXPECT_EQ(one.rec.series.back().com, two.rec.series.back().com);
  EXPECT_EQ(one.rec.series.back().com, resumed.rec.series.back().com);
  EXPECT_EQ(one.rec.series.back().vel, resumed.rec.series.back().vel);
  EXPECT_GT(one.rec.series.back().t, 0.2)
      << "the resume must fall before the stop: " << one.info.settle;
}
