// chute-analyze end to end: spectrum then classify on files in the run format, the metrics it
// writes, and exit code 2 with a message for each kind of bad input (issue 3).
#include "analysis/cli.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "synthetic.hpp"

namespace chutewave::analysis {
namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;

struct Result {
  int code;
  std::string out, err;
};

Result cli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = run_cli(args, out, err);
  return {code, out.str(), err.str()};
}

// A sustained 0.9 Hz wave of 1.2 d on a steady flow, recorded from t = 5 s to 45 s.
testing::SyntheticRun wave() {
  auto noise = std::make_shared<testing::Noise>(1e-4, 5);
  return testing::make_run(
      4001, 0.01, 5.0,
      [=](double t) { return 0.025 + 2.4e-3 * std::sin(two_pi * 0.9 * t) + (*noise)(); },
      [](double) { return -4.0; });
}

class Cli : public ::testing::Test {
 protected:
  testing::TempDir dir;
  std::string run = dir.file("run.h5"), spec = dir.file("spectrum.h5"),
              metrics = dir.file("metrics.json"), study = dir.file("study.yaml");
  void SetUp() override {
    write_run(run, wave());
    std::ofstream(study) << "study: t\ngrid: {walls: [FR-BS]}\nanalysis:\n  skip: 8\n  block: 5\n";
  }
};

TEST_F(Cli, SpectrumThenClassifyWritesTheMetrics) {
  const Result s = cli({"spectrum", run, "--out", spec, "--config", study});
  ASSERT_EQ(s.code, 0) << s.err;
  const Result c = cli({"classify", run, spec, "--out", metrics, "--config", study});
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_NE(c.out.find("oscillatory"), std::string::npos) << c.out;
  std::ifstream in(metrics);
  const auto m = nlohmann::json::parse(in);
  EXPECT_EQ(m["regime"], "oscillatory");
  EXPECT_EQ(m["walls"], "FR-BS");
  EXPECT_NEAR(m["frequency_hz"].get<double>(), 0.9, 0.0045);
  EXPECT_NEAR(m["amplitude_m"].get<double>(), 2.4e-3, 0.05 * 2.4e-3);
  EXPECT_DOUBLE_EQ(m["mean_vy_final"].get<double>(), -4.0);
  EXPECT_EQ(m["decided"], true);
  // skip = 8 s from the first sample at 5 s; a constant <v_y> has no transient past it
  EXPECT_DOUBLE_EQ(m["span"]["t_start"].get<double>(), 13.0);
  EXPECT_DOUBLE_EQ(m["span"]["t_end"].get<double>(), 45.0);
  EXPECT_DOUBLE_EQ(m["t_eq_s"].get<double>(), 8.0);
  EXPECT_DOUBLE_EQ(m["thresholds"]["skip"].get<double>(), 8.0);
  EXPECT_EQ(m["inputs"]["run"]["sha256"].get<std::string>().size(), 64u);
  EXPECT_FALSE(std::filesystem::exists(metrics + ".tmp-" + std::to_string(::getpid())));
}

TEST_F(Cli, DefaultsApplyWithoutConfig) {
  ASSERT_EQ(cli({"spectrum", run, "--out", spec}).code, 0);
  const Result c = cli({"classify", run, spec, "--out", metrics});
  ASSERT_EQ(c.code, 0) << c.err;
  std::ifstream in(metrics);
  const auto m = nlohmann::json::parse(in);
  EXPECT_DOUBLE_EQ(m["span"]["t_start"].get<double>(), 5.0);  // no skip, no transient
  EXPECT_DOUBLE_EQ(m["thresholds"]["block"].get<double>(), 1.0);
  EXPECT_TRUE(m["inputs"]["config"].is_null());
}

TEST_F(Cli, MissingRunFileExitsTwo) {
  const Result r = cli({"spectrum", dir.file("nope.h5"), "--out", spec});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(dir.file("nope.h5") + ": file not found"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(spec));
}

TEST_F(Cli, RunWithoutFormatExitsTwo) {
  auto w = wave();
  w.format.reset();
  write_run(run, w);
  const Result r = cli({"spectrum", run, "--out", spec});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no 'format' attribute"), std::string::npos) << r.err;
}

TEST_F(Cli, SpectrumWithoutFormatExitsTwo) {
  ASSERT_EQ(cli({"spectrum", run, "--out", spec}).code, 0);
  // A run file given where the spectrum belongs has the wrong format.
  const Result r = cli({"classify", run, run, "--out", metrics});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("expected \"chutewave-spectrum/1\""), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(metrics));
}

TEST_F(Cli, SeriesShorterThanTheWindowExitsTwo) {
  std::ofstream(study) << "analysis: {skip: 100}\n";
  const Result r = cli({"spectrum", run, "--out", spec, "--config", study});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("series shorter than the analysis needs"), std::string::npos) << r.err;
}

TEST_F(Cli, NanInTheSeriesExitsTwo) {
  auto w = wave();
  w.com[3 * 1234 + 2] = std::numeric_limits<double>::quiet_NaN();
  write_run(run, w);
  const Result r = cli({"spectrum", run, "--out", spec});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/series/com holds NaN at row 1234"), std::string::npos) << r.err;
}

TEST_F(Cli, UnknownAnalysisKeyExitsTwo) {
  std::ofstream(study) << "analysis: {min_prominance: 3}\n";
  const Result r = cli({"spectrum", run, "--out", spec, "--config", study});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("analysis.min_prominance: unknown key"), std::string::npos) << r.err;
}

TEST_F(Cli, SpectrumOfAnotherRunOrWindowExitsTwo) {
  ASSERT_EQ(cli({"spectrum", run, "--out", spec}).code, 0);
  // Classify with a config whose window differs from the one the spectrum used.
  Result r = cli({"classify", run, spec, "--out", metrics, "--config", study});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("rerun `chute-analyze spectrum` with the same --config"), std::string::npos)
      << r.err;
  // A different run.
  auto w = wave();
  w.seed = 8;
  write_run(dir.file("other.h5"), w);
  r = cli({"classify", dir.file("other.h5"), spec, "--out", metrics});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("computed from a run with sha256"), std::string::npos) << r.err;
}

TEST_F(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(cli({}).code, 2);
  EXPECT_EQ(cli({"spectra", run, "--out", spec}).code, 2);
  EXPECT_EQ(cli({"spectrum", run}).code, 2);
  EXPECT_EQ(cli({"spectrum", run, "--out"}).code, 2);
  EXPECT_EQ(cli({"classify", run, "--out", metrics}).code, 2);
  EXPECT_EQ(cli({"spectrum", run, "--out", spec, "--threads", "2"}).code, 2);
  const Result v = cli({"--version"});
  EXPECT_EQ(v.code, 0);
  EXPECT_EQ(v.out.rfind("chute-analyze ", 0), 0u) << v.out;
}

TEST_F(Cli, UnwritableOutputFailsWithoutPartialFile) {
  const Result r = cli({"spectrum", run, "--out", dir.file("no/such/dir/s.h5")});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("no/such/dir/s.h5"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace chutewave::analysis
