// time.settle (issues 28, 35): a run ends when its regime is decided. Synthetic series with known
// answers through the shared classifier (classify_rows, precise_enough), then real runs: a jammed
// packing stops at its first decided check, even before t_end; a free fall at t_end; a run whose
// criteria stay open at settle.max, unsettled, naming them; and the stop step is the same on 1 and
// 2 threads and after a resume.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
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

// /series rows every 1 ms over [0, t1]: z_COM = z0 + a sin(2 pi f t) + noise, v_y = v(t) + noise.
template <class V>
std::vector<cw::SeriesRow> rows(double t1, double a, double f, V v, double z_noise = 0.02 * d,
                                double v_noise = 0.05) {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> z(0.0, 1.0);
  std::vector<cw::SeriesRow> out;
  const auto n = static_cast<std::size_t>(std::llround(t1 / 1e-3));
  for (std::size_t i = 0; i <= n; ++i) {
    cw::SeriesRow r;
    r.t = 1e-3 * static_cast<double>(i);
    r.com = {0.005, 0.01, 0.025 + a * std::sin(2.0 * pi * f * r.t) + z_noise * z(rng)};
    r.vel = {0.0, v(r.t) + v_noise * z(rng), 0.0};
    out.push_back(r);
  }
  return out;
}

cw::analysis::AnalysisConfig blocks_of(double block_s) {
  cw::analysis::AnalysisConfig c;
  c.block = block_s;
  return c;
}

cw::analysis::Classification classify(const std::vector<cw::SeriesRow>& s,
                                      const cw::analysis::AnalysisConfig& c) {
  return cw::classify_rows(s, s.size(), d, g, c);
}

}  // namespace

TEST(SettleChecks, FreeFallIsDecidedAcceleratedAtOneG) {
  const auto k = classify(rows(1.0, 0.0, 0.0, [](double t) { return -g * t; }), blocks_of(0.1));
  EXPECT_EQ(k.regime, "accelerated");
  EXPECT_TRUE(k.decided);
  EXPECT_NEAR(k.estimates.accel_g.value, 1.0, 1e-3);
  EXPECT_TRUE(cw::precise_enough(k, 1e-6)) << "no wave: nothing to be precise about";
}

TEST(SettleChecks, ASteadyWaveIsDecidedAndPreciseOverSecondsButNotOverAFewBlocks) {
  const auto flow = [](double) { return -15.0; };
  const auto c = blocks_of(0.25);  // 5 periods of the 20 Hz wave a block
  const auto k = classify(rows(4.0, 1.4 * d, 20.0, flow), c);
  ASSERT_EQ(k.regime, "oscillatory");
  EXPECT_TRUE(k.decided);
  EXPECT_NEAR(k.estimates.frequency_hz.value, 20.0, 0.05);
  EXPECT_NEAR(k.estimates.amplitude_d.value, 1.4, 0.03);
  EXPECT_TRUE(cw::precise_enough(k, 0.1));
  EXPECT_FALSE(cw::precise_enough(k, 1e-6)) << "no interval is that narrow";
  // 0.9 s: three blocks, fewer than analysis.min_blocks = 5: the wave is not decided yet
  const auto short_k = classify(rows(0.9, 1.4 * d, 20.0, flow), c);
  EXPECT_FALSE(short_k.decided);
  EXPECT_NE(std::find(short_k.open.begin(), short_k.open.end(), "wave"), short_k.open.end());
}

namespace {

struct TempDir : cw::testing::TempDir {
  TempDir() : cw::testing::TempDir("chutewave-settle-test-") {}
};

std::string config(const std::string& walls, double phi, const std::string& time,
                   const std::string& snapshots = "[0.0, 0.1, 0.15]",
                   const std::string& analysis = "{block: 0.02}") {
  return "seed: 1\nbox: {lx: 0.012, ly: 0.012, lz: 0.012}\nwalls: " + walls +
         "\nparticles: {phi: " + std::to_string(phi) + "}\ntime: " + time +
         "\noutput: {sample_every: 1.0e-3, profile_every: 0.01, profile_bins: 6, snapshots: " +
         snapshots + "}\nanalysis: " + analysis + "\n";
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

TEST(SettleRun, JammedPackingStopsAtItsFirstDecidedCheckBeforeTMin) {
  TempDir tmp;
  const cw::Config c = cw::parse_config(
      config("{lo: flat-rough, hi: flat-rough}", 0.6,
             "{dt: 2.0e-6, t_end: 0.5, settle: {window: 0.1, max: 1.0}}", "[0.0, 0.1, 0.4]"),
      "jam.yaml");
  const Ran r = run(c, tmp.path / "jam.h5");
  EXPECT_TRUE(r.settle["settled"]);
  EXPECT_EQ(r.settle["reason"], "jammed");
  const double t = r.rec.series.back().t;
  EXPECT_LT(t, 0.5 - 1e-9) << "a jammed packing stops before t_end";
  const auto& cs = r.settle["checks"];
  ASSERT_FALSE(cs.empty());
  EXPECT_NEAR(cs.back()["t_s"].get<double>(), t, 1e-12);
  EXPECT_EQ(cs.back()["regime"], "jammed");
  EXPECT_TRUE(cs.back()["decided"].get<bool>());
  for (std::size_t i = 0; i + 1 < cs.size(); ++i)
    EXPECT_FALSE(cs[i]["decided"].get<bool>() && cs[i]["regime"] == "jammed")
        << "it would have stopped at the check at " << cs[i]["t_s"];
  EXPECT_NEAR(r.rec.snapshots.back().t, 0.1, 1e-12) << "the snapshot at 0.4 s lies past the end";
}

TEST(SettleRun, FreeFallStopsAtTMinDecided) {
  TempDir tmp;
  const cw::Config c =
      cw::parse_config(config("{lo: flat-rough, hi: flat-rough}", 0.25,
                              "{dt: 2.0e-6, t_end: 0.3, settle: {window: 0.1, max: 1.0}}"),
                       "fall.yaml");
  const Ran r = run(c, tmp.path / "fall.h5");
  EXPECT_TRUE(r.settle["settled"]);
  EXPECT_EQ(r.settle["reason"], "decided");
  EXPECT_NEAR(r.settle["t_end_s"].get<double>(), 0.3, 1e-12);
  EXPECT_NEAR(r.rec.series.back().t, 0.3, 1e-12);
  const auto& cs = r.settle["checks"];
  ASSERT_EQ(cs.size(), 3u) << "checks at 0.1, 0.2, 0.3";
  EXPECT_EQ(cs.back()["regime"], "accelerated");
  EXPECT_TRUE(r.settle["open"].empty());
}

TEST(SettleRun, RunWhoseCriteriaStayOpenStopsUnsettledAtTMaxNamingThem) {
  TempDir tmp;
  // no estimate rests on a million independent samples: every criterion stays open
  const cw::Config c = cw::parse_config(
      config("{lo: flat-rough, hi: bumpy-smooth}", 0.45,
             "{dt: 2.0e-6, t_end: 0.16, settle: {window: 0.08, max: 0.4}}", "[0.0, 0.1, 0.15]",
             "{block: 0.02, min_n_eff: 1.0e6, min_blocks: 10000}"),
      "open.yaml");
  const Ran r = run(c, tmp.path / "open.h5");
  EXPECT_FALSE(r.settle["settled"]);
  EXPECT_EQ(r.settle["reason"], "max");
  EXPECT_NEAR(r.rec.series.back().t, 0.4, 1e-12);
  EXPECT_EQ(r.settle["checks"].size(), 5u) << "checks at 0.08, 0.16, ..., 0.4";
  ASSERT_FALSE(r.settle["open"].empty()) << r.info.settle;
  EXPECT_EQ(r.settle["open"].front(), "accelerated");
}

TEST(SettleRun, StopStepIsTheSameOnTwoThreadsAndAfterAResume) {
  TempDir tmp;
  const cw::Config c =
      cw::parse_config(config("{lo: flat-rough, hi: bumpy-smooth}", 0.45,
                              "{dt: 2.0e-6, t_end: 0.16, settle: {window: 0.04, max: 0.8}}"),
                       "threads.yaml");
  Ran one, two;
  {
    const cw::testing::ThreadGuard threads;
    omp_set_num_threads(1);
    one = run(c, tmp.path / "one.h5");
    omp_set_num_threads(2);
    two = run(c, tmp.path / "two.h5");
  }
  // stopped between two checks before t_end (step 50 001 = 0.100002 s: the checks at 0.04 and
  // 0.08 are made again from the stored series), then resumed
  ASSERT_EQ(cw::testing::run_until(c, tmp.path / "resumed.h5", 50001), cw::RunStatus::signalled);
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
  EXPECT_GE(one.rec.series.back().t, 0.16 - 1e-12) << one.info.settle;
}
