// The run loop end to end, in process (issue 2 and 5): two runs of one config write identical
// /series and /snapshots; a run stopped (as by SIGTERM) after an arbitrary step and resumed from
// its checkpoint ends bit-for-bit equal to one that never stopped; so does one on 2 threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <filesystem>
#include <string>

#include "common/errors.hpp"
#include "config/load.hpp"
#include "integrator/simulation.hpp"
#include "output/output.hpp"
#include "run_helpers.hpp"

namespace cw = chutewave;
namespace fs = std::filesystem;

namespace {

const char* yaml = R"(seed: 3
box: {lx: 0.012, ly: 0.012, lz: 0.012}
walls: {lo: flat-rough, hi: bumpy-smooth}
particles: {phi: 0.3, release_speed: 0.5}
time: {dt: 1.0e-6, t_end: 0.004}
output: {sample_every: 2.0e-4, profile_every: 1.0e-3, profile_bins: 6, snapshots: [0.0, 0.0021, 0.004]}
)";

struct TempDir : cw::testing::TempDir {
  TempDir() : cw::testing::TempDir("chutewave-run-test-") {}
};

cw::RunRecord run(const cw::Config& c, const fs::path& out, std::uint64_t stop_after = 0,
                  bool resume = false) {
  const cw::RunStatus st = cw::testing::run_until(c, out, stop_after, resume);
  cw::RunRecord rec;
  if (st == cw::RunStatus::done) {
    cw::RunInfo info;
    cw::read_run_file(out.string(), info, rec);
  }
  return rec;
}

void expect_same(const cw::RunRecord& a, const cw::RunRecord& b) {
  ASSERT_EQ(a.series.size(), b.series.size());
  ASSERT_EQ(a.series.size(), 21u) << "0.004 s sampled every 0.2 ms plus t = 0";
  for (std::size_t k = 0; k < a.series.size(); ++k) {
    const auto &x = a.series[k], &y = b.series[k];
    EXPECT_EQ(x.t, y.t);
    EXPECT_EQ(x.com, y.com) << "row " << k;
    EXPECT_EQ(x.vel, y.vel) << "row " << k;
    EXPECT_EQ(x.ke, y.ke) << "row " << k;
    EXPECT_EQ(x.temperature, y.temperature) << "row " << k;
    EXPECT_EQ(x.wall_force_lo, y.wall_force_lo) << "row " << k;
    EXPECT_EQ(x.wall_force_hi, y.wall_force_hi) << "row " << k;
    EXPECT_EQ(x.contacts, y.contacts) << "row " << k;
    EXPECT_EQ(x.max_overlap, y.max_overlap) << "row " << k;
  }
  ASSERT_EQ(a.snapshots.size(), 3u);
  ASSERT_EQ(b.snapshots.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(a.snapshots[k].t, b.snapshots[k].t);
    EXPECT_EQ(a.snapshots[k].position, b.snapshots[k].position) << "snapshot " << k;
    EXPECT_EQ(a.snapshots[k].velocity, b.snapshots[k].velocity) << "snapshot " << k;
    EXPECT_EQ(a.snapshots[k].omega, b.snapshots[k].omega) << "snapshot " << k;
  }
  ASSERT_EQ(a.profiles.size(), 4u);
  ASSERT_EQ(b.profiles.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(a.profiles[k].phi, b.profiles[k].phi);
    EXPECT_EQ(a.profiles[k].vy, b.profiles[k].vy);
  }
}

}  // namespace

TEST(Run, TwoRunsWriteIdenticalData) {
  TempDir d;
  const cw::Config c = cw::parse_config(yaml, "test");
  const auto a = run(c, d.path / "a.h5");
  const auto b = run(c, d.path / "b.h5");
  expect_same(a, b);
  EXPECT_FALSE(fs::exists(d.path / "a.h5.checkpoint.h5")) << "a finished run keeps no checkpoint";
  // Physics sanity: the packing falls along -y at about g. Not exactly: in this 12 mm box with
  // 123 particles at release speed 0.5 m/s the walls' impulses (bumps deflect particles in y
  // too) change the mean v_y by ~10 % within 4 ms.
  const auto& last = a.series.back();
  EXPECT_NEAR(last.vel[1], -9.81 * last.t, 0.25 * 9.81 * last.t);
  // Snapshot times land on steps: 0.0021 s is step 2100.
  EXPECT_DOUBLE_EQ(a.snapshots[1].t, 2100 * 1.0e-6);
}

TEST(Run, StoppedAndResumedEqualsUninterrupted) {
  TempDir d;
  const cw::Config c = cw::parse_config(yaml, "test");
  const auto full = run(c, d.path / "full.h5");
  const fs::path out = d.path / "part.h5";
  // Stop twice at arbitrary steps (between samples, and right after a snapshot), resume each time.
  run(c, out, 1337);
  ASSERT_TRUE(fs::exists(out.string() + ".checkpoint.h5")) << "stop must leave a checkpoint";
  ASSERT_FALSE(fs::exists(out)) << "a stopped run must not leave a run file";
  run(c, out, 2100, true);
  ASSERT_FALSE(fs::exists(out));
  const auto resumed = run(c, out, 0, true);
  expect_same(full, resumed);
}

TEST(Run, ProfileWindowRecordsInstantaneousProfilesAndLeavesTheRestAlone) {
  TempDir d;
  const cw::Config plain = cw::parse_config(yaml, "test");
  // the same run, with instantaneous profiles every 0.5 ms from 1 to 3 ms
  std::string text = yaml;
  const std::string old_out = "snapshots: [0.0, 0.0021, 0.004]}";
  text.replace(text.find(old_out), old_out.size(),
               "snapshots: [0.0, 0.0021, 0.004], profile_window: [0.001, 0.003], "
               "profile_window_every: 5.0e-4}");
  const cw::Config windowed = cw::parse_config(text, "test");
  const auto a = run(plain, d.path / "plain.h5");
  const auto b = run(windowed, d.path / "window.h5");
  expect_same(a, b);  // /series, /profiles and /snapshots bit-identical
  EXPECT_TRUE(a.window_profiles.empty())
      << "a run without profile_window writes no /profiles_window";
  ASSERT_EQ(b.window_profiles.size(), 5u) << "steps 1000, 1500, ..., 3000";
  const double bins = 6;
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_DOUBLE_EQ(b.window_profiles[k].t, static_cast<double>(1000 + 500 * k) * 1.0e-6);
    // exact sphere-slab volumes: the bins' mean solid fraction is the box's (every particle lies
    // between the walls), whatever the instant
    double mean = 0.0;
    for (const double p : b.window_profiles[k].phi) mean += p / bins;
    EXPECT_NEAR(mean, 0.3, 0.02) << "profile " << k;
  }
  EXPECT_NE(b.window_profiles[0].vy, b.window_profiles[4].vy)
      << "the flow accelerates: profiles differ";
  // stopped inside the window and resumed, the window's profiles are those of one run
  const fs::path out = d.path / "part.h5";
  run(windowed, out, 1700);
  ASSERT_TRUE(fs::exists(out.string() + ".checkpoint.h5"));
  const auto resumed = run(windowed, out, 0, true);
  ASSERT_EQ(resumed.window_profiles.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(resumed.window_profiles[k].t, b.window_profiles[k].t);
    EXPECT_EQ(resumed.window_profiles[k].phi, b.window_profiles[k].phi) << "profile " << k;
    EXPECT_EQ(resumed.window_profiles[k].vy, b.window_profiles[k].vy) << "profile " << k;
    EXPECT_EQ(resumed.window_profiles[k].temperature, b.window_profiles[k].temperature);
  }
}

TEST(Run, TwoThreadsEqualOneThread) {
  TempDir d;
  const cw::Config c = cw::parse_config(yaml, "test");
  cw::RunRecord one, two;
  {
    const cw::testing::ThreadGuard threads;
    omp_set_num_threads(1);
    one = run(c, d.path / "one.h5");
    omp_set_num_threads(2);
    two = run(c, d.path / "two.h5");
  }
  expect_same(one, two);
}

TEST(Run, ResumeWithAnotherConfigIsInputError) {
  TempDir d;
  const cw::Config c = cw::parse_config(yaml, "test");
  const fs::path out = d.path / "x.h5";
  run(c, out, 500);
  cw::Config other = c;
  other.contact.mu = 0.4;
  try {
    run(other, out, 0, true);
    FAIL() << "expected InputError";
  } catch (const cw::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("checkpoint"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::exists(out.string() + ".checkpoint.h5")) << "the checkpoint must survive";
}
