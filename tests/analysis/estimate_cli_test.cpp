// chute-analyze estimate (issue 35, item 1): a text column or an HDF5 series in, the estimates as
// JSON out; exit code 2 with a message naming the file and the key, column or line for bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <sstream>

#include "analysis/cli.hpp"
#include "synthetic.hpp"

namespace chutewave::analysis {
namespace {

struct Result {
  int code;
  std::string out, err;
};

Result cli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = run_cli(args, out, err);
  return {code, out.str(), err.str()};
}

class Estimate : public ::testing::Test {
 protected:
  testing::TempDir dir;
  std::string text = dir.file("series.csv"), run = dir.file("run.h5");
  void SetUp() override {
    // An AR(1) column (tau 3) beside its times, with a header line and a comment.
    std::mt19937_64 rng(60);
    const std::vector<double> x = testing::ar1(20000, 0.5, rng);
    std::ofstream f(text);
    f.precision(17);
    f << "# made by estimate_cli_test\nt, v\n";
    for (std::size_t i = 0; i < x.size(); ++i)
      f << 0.002 * static_cast<double>(i) << ", " << x[i] << "\n";
    auto noise = std::make_shared<testing::Noise>(1e-5, 61);
    testing::write_run(run, testing::make_run(
                                12001, 0.001, 1.0,
                                [=](double t) {
                                  return 0.025 + 2e-3 * std::sin(2.0 * std::numbers::pi * 8.3 * t) +
                                         (*noise)();
                                },
                                [](double t) { return -4.0 - 0.1 * t; }));
  }
};

TEST_F(Estimate, TextColumnByNameWithTimes) {
  const Result r = cli({"estimate", text, "--key", "v", "--time", "t"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format"], "chutewave-estimate/1");
  EXPECT_NEAR(j["span"]["dt"].get<double>(), 0.002, 1e-12);
  EXPECT_EQ(j["span"]["count"].get<std::size_t>(), 20000u);
  // tau = 3 to Sokal's 6 % at this length (3 sigma: 18 %); tau_s = tau dt.
  EXPECT_NEAR(j["autocorrelation"]["tau"].get<double>(), 3.0, 0.55);
  EXPECT_NEAR(j["autocorrelation"]["tau_s"].get<double>(),
              0.002 * j["autocorrelation"]["tau"].get<double>(), 1e-12);
  EXPECT_TRUE(j["mean"]["enough"].get<bool>());
  EXPECT_LE(j["mean"]["lower"].get<double>(), j["mean"]["value"].get<double>());
  EXPECT_TRUE(j["equilibration"]["window_found"].get<bool>());
}

TEST_F(Estimate, SpanAndColumnIndexWithDt) {
  const Result r =
      cli({"estimate", text, "--key", "1", "--dt", "0.002", "--first", "1000", "--count", "5000"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["mean"]["n"].get<std::size_t>(), 5000u);
  EXPECT_NEAR(j["span"]["t_start"].get<double>(), 2.0, 1e-12);
}

TEST_F(Estimate, RunFileSeries) {
  // v_y = -4 - 0.1 t: the slope is -0.1 m/s^2 exactly; z_COM's wave is 2 mm at 8.3 Hz, whose
  // block amplitude is within 1 % (wave_blocks_test.cpp).
  Result r = cli({"estimate", run, "--key", "/series/vel:1"});
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["span"]["dt"].get<double>(), 0.001, 1e-12);
  EXPECT_NEAR(j["span"]["t_start"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(j["slope_per_s"]["value"].get<double>(), -0.1, 1e-9);
  r = cli({"estimate", run, "--key", "/series/com:2", "--out", dir.file("est.json")});
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(dir.file("est.json"));
  j = nlohmann::json::parse(in);
  EXPECT_EQ(j["wave"]["blocks"].size(), 12u);
  EXPECT_NEAR(j["wave"]["amplitude"]["value"].get<double>(), 2e-3, 2e-5);
  EXPECT_NEAR(j["wave"]["frequency_hz"]["value"].get<double>(), 8.3, 0.01);
}

void expect_bad(const std::vector<std::string>& args, const std::string& text) {
  const Result r = cli(args);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.err.find(text), std::string::npos) << r.err;
}

TEST_F(Estimate, BadInputExitsTwoNamingIt) {
  expect_bad({"estimate", dir.file("nope.csv"), "--dt", "1"},
             dir.file("nope.csv") + ": file not found");
  expect_bad({"estimate", run}, run + ": an HDF5 file needs --key");
  expect_bad({"estimate", run, "--key", "/series/nope"}, run + ":/series/nope: no such dataset");
  expect_bad({"estimate", run, "--key", "/series/com"}, "/series/com: has 3 columns");
  expect_bad({"estimate", run, "--key", "/series/com:3"}, "component 3 out of range");
  expect_bad({"estimate", text, "--key", "w", "--dt", "1"}, text + ": no column named 'w'");
  expect_bad({"estimate", text, "--key", "v"}, "no sample spacing");
  expect_bad({"estimate", text, "--key", "v", "--dt", "-1"}, "--dt -1");
  expect_bad({"estimate", text, "--key", "v", "--dt", "1", "--first", "20000"}, "--first 20000");
  expect_bad({"estimate", text, "--key", "v", "--dt", "0.002", "--block", "0.004"},
             "--block 0.004");
  expect_bad({"estimate", text, "--dt", "1", "--bogus", "1"}, "unknown option --bogus");
  const std::string broken = dir.file("broken.txt");
  std::ofstream(broken) << "1.0\n2.0\nabc\n";
  expect_bad({"estimate", broken, "--dt", "1"},
             broken + ": line 3, field 1: 'abc' is not a number");
  std::ofstream(broken) << "1.0\nnan\n";
  expect_bad({"estimate", broken, "--dt", "1"}, broken + ": line 2");
}

}  // namespace
}  // namespace chutewave::analysis
