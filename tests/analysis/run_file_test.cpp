// Reading the run format of docs/design.md §3, and every bad-input case of issue 3 with its
// message.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <random>

#include "analysis/run_series.hpp"
#include "analysis/spectrum.hpp"
#include "analysis/spectrum_file.hpp"
#include "common/errors.hpp"
#include "synthetic.hpp"

namespace chutewave::analysis {
namespace {

testing::SyntheticRun simple_run(std::size_t n = 1001, double t0 = 0.0) {
  return testing::make_run(
      n, 0.01, t0, [](double t) { return 0.025 + 1e-3 * std::sin(6.0 * t); },
      [](double t) { return -1.0 - 0.1 * t; });
}

// Runs f, expects an InputError, and returns its message.
template <typename F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError thrown";
  return "";
}

TEST(RunFile, ReadsTheDesignFormat) {
  testing::TempDir dir;
  const auto r = simple_run(1001, 12.5);
  write_run(dir.file("run.h5"), r);
  const RunSeries s = read_run_series(dir.file("run.h5"));
  ASSERT_EQ(s.t.size(), 1001u);
  EXPECT_DOUBLE_EQ(s.t.front(), 12.5);
  EXPECT_DOUBLE_EQ(s.com_z[10], r.com[3 * 10 + 2]);
  EXPECT_DOUBLE_EQ(s.vel_y[500], r.vel[3 * 500 + 1]);
  EXPECT_DOUBLE_EQ(s.temperature_hi[3], r.temperature_hi[3]);
  EXPECT_DOUBLE_EQ(s.d, 0.002);
  EXPECT_DOUBLE_EQ(s.g, 9.81);
  EXPECT_EQ(s.seed, 7);
  EXPECT_DOUBLE_EQ(s.phi_actual, 0.3512);
  EXPECT_EQ(s.wall_lo, "flat-rough");
  EXPECT_EQ(s.wall_hi, "bumpy-smooth");
  ASSERT_TRUE(s.phi_target.has_value());
  EXPECT_DOUBLE_EQ(*s.phi_target, 0.35);
}

TEST(RunFile, ReadsFixedLengthStringAttributes) {
  testing::TempDir dir;
  auto r = simple_run();
  r.fixed_length_strings = true;
  r.wall_lo = "bumpy-smooth";
  write_run(dir.file("run.h5"), r);
  const RunSeries s = read_run_series(dir.file("run.h5"));
  EXPECT_EQ(s.wall_lo, "bumpy-smooth");
  EXPECT_EQ(wall_code(s.wall_lo) + "-" + wall_code(s.wall_hi), "BS-BS");
}

TEST(RunFile, ConfigWithoutPhiLeavesPhiTargetUnknown) {
  testing::TempDir dir;
  auto r = simple_run();
  r.config_yaml = "particles:\n  initial: {file: p.csv}\n";
  write_run(dir.file("run.h5"), r);
  EXPECT_FALSE(read_run_series(dir.file("run.h5")).phi_target.has_value());
}

TEST(RunFile, MissingFileIsNamed) {
  const std::string msg = input_error([] { read_run_series("/nonexistent/dir/run.h5"); });
  EXPECT_NE(msg.find("/nonexistent/dir/run.h5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not found"), std::string::npos) << msg;
}

TEST(RunFile, NonHdf5FileIsRejected) {
  testing::TempDir dir;
  std::ofstream(dir.file("run.h5")) << "t,z\n0,1\n";
  const std::string msg = input_error([&] { read_run_series(dir.file("run.h5")); });
  EXPECT_NE(msg.find("not an HDF5 file"), std::string::npos) << msg;
}

TEST(RunFile, MissingFormatAttributeIsRejected) {
  testing::TempDir dir;
  auto r = simple_run();
  r.format.reset();
  write_run(dir.file("run.h5"), r);
  const std::string msg = input_error([&] { read_run_series(dir.file("run.h5")); });
  EXPECT_NE(msg.find("no 'format' attribute"), std::string::npos) << msg;
  EXPECT_NE(msg.find(dir.file("run.h5")), std::string::npos) << msg;
}

TEST(RunFile, WrongFormatIsRejected) {
  testing::TempDir dir;
  auto r = simple_run();
  r.format = "chutewave-spectrum/1";
  write_run(dir.file("run.h5"), r);
  const std::string msg = input_error([&] { read_run_series(dir.file("run.h5")); });
  EXPECT_NE(msg.find("expected \"chutewave-run/1\""), std::string::npos) << msg;
}

TEST(RunFile, NanInComIsReportedWithItsTime) {
  testing::TempDir dir;
  auto r = simple_run();
  r.com[3 * 250 + 2] = std::numeric_limits<double>::quiet_NaN();
  write_run(dir.file("run.h5"), r);
  const std::string msg = input_error([&] { read_run_series(dir.file("run.h5")); });
  EXPECT_NE(msg.find("/series/com holds NaN at row 250 (t = 2.5 s)"), std::string::npos) << msg;
}

TEST(RunFile, InfinityInVelocityAndNanInTemperatureAreReported) {
  testing::TempDir dir;
  auto r = simple_run();
  r.vel[3 * 7 + 1] = std::numeric_limits<double>::infinity();
  write_run(dir.file("a.h5"), r);
  EXPECT_NE(input_error([&] {
              read_run_series(dir.file("a.h5"));
            }).find("/series/vel holds infinity at row 7"),
            std::string::npos);
  r = simple_run();
  r.temperature_lo[9] = std::nan("");
  write_run(dir.file("b.h5"), r);
  EXPECT_NE(input_error([&] {
              read_run_series(dir.file("b.h5"));
            }).find("/series/temperature_lo holds NaN at row 9"),
            std::string::npos);
}

TEST(RunFile, NonUniformSamplingIsRejected) {
  testing::TempDir dir;
  auto r = simple_run();
  r.t[400] += 0.005;  // half a sample step
  write_run(dir.file("run.h5"), r);
  const std::string msg = input_error([&] { read_run_series(dir.file("run.h5")); });
  EXPECT_NE(msg.find("not uniformly sampled at row 400"), std::string::npos) << msg;
}

TEST(RunFile, MissingAttributeIsNamed) {
  testing::TempDir dir;
  write_run(dir.file("run.h5"), simple_run());
  {
    const hid_t f = H5Fopen(dir.file("run.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    H5Adelete(f, "d");
    H5Fclose(f);
  }
  const std::string msg = input_error([&] { read_run_series(dir.file("run.h5")); });
  EXPECT_NE(msg.find("attribute 'd' missing"), std::string::npos) << msg;
}

TEST(RunFile, MissingDatasetIsNamed) {
  testing::TempDir dir;
  write_run(dir.file("run.h5"), simple_run());
  {
    const hid_t f = H5Fopen(dir.file("run.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    H5Ldelete(f, "/series/vel", H5P_DEFAULT);
    H5Fclose(f);
  }
  const std::string msg = input_error([&] { read_run_series(dir.file("run.h5")); });
  EXPECT_NE(msg.find("dataset 'series/vel' missing"), std::string::npos) << msg;
}

TEST(AnalysisWindow, SkipCountsFromTheFirstSampleAndAConstantFlowHasNoTransient) {
  std::vector<double> t, v;
  for (int i = 0; i <= 1000; ++i) {
    t.push_back(100.0 + 0.1 * i);  // 100 .. 200 s
    v.push_back(-2.0);
  }
  AnalysisConfig c;
  c.skip = 30.0;
  const auto w = analysis_window(t, v, c, "x");
  EXPECT_DOUBLE_EQ(w.t_start, 130.0);
  EXPECT_EQ(w.first, 300u);
  EXPECT_EQ(w.count, 701u);
  EXPECT_TRUE(w.eq_constant);
  EXPECT_DOUBLE_EQ(w.t_eq_s, 30.0);
}

TEST(AnalysisWindow, TheTransientEndsWhereTheSeriesSaysAndNeverPastHalfway) {
  // <v_y> relaxes to -3 m/s with a time constant of 2 s, then holds with noise
  std::mt19937_64 rng(5);
  std::normal_distribution<double> z(0.0, 0.05);
  std::vector<double> t, v, ramp;
  for (int i = 0; i <= 6000; ++i) {
    t.push_back(0.01 * i);
    v.push_back(-3.0 * (1.0 - std::exp(-t.back() / 2.0)) + z(rng));
    ramp.push_back(-9.81 * t.back() + z(rng));  // a free fall never settles
  }
  const auto w = analysis_window(t, v, AnalysisConfig{}, "x");
  EXPECT_GT(w.t_eq_s, 4.0);  // exp(-2) of the step is still 0.4 m/s, eight times the noise
  EXPECT_LT(w.t_eq_s, 20.0);
  EXPECT_FALSE(w.eq_capped);
  const auto f = analysis_window(t, ramp, AnalysisConfig{}, "x");
  EXPECT_LE(f.t_eq_s, 30.0 + 1e-9);
  EXPECT_GE(f.count, 3000u);
}

TEST(AnalysisWindow, SeriesShorterThanTheSpanNeedsIsRejected) {
  std::vector<double> t, v;
  for (int i = 0; i <= 100; ++i) {
    t.push_back(0.01 * i);  // 1 s
    v.push_back(-1.0);
  }
  AnalysisConfig c;
  c.skip = 2.0;
  const std::string msg = input_error([&] { analysis_window(t, v, c, "run.h5"); });
  EXPECT_NE(msg.find("run.h5: series shorter than the analysis needs"), std::string::npos) << msg;
  EXPECT_NE(msg.find("analysis.skip = 2 s"), std::string::npos) << msg;
  c.skip = 0.8;  // leaves 21 samples of the 32 a span needs
  EXPECT_NE(input_error([&] {
              analysis_window(t, v, c, "run.h5");
            }).find("leaves 21 samples, need at least 32"),
            std::string::npos);
  c.skip = 0.68;
  EXPECT_EQ(analysis_window(t, v, c, "run.h5").count, 33u);
}

TEST(SpectrumFile, RoundTripsPeakWindowAndArrays) {
  testing::TempDir dir;
  const auto r = simple_run(2001, 3.0);
  RunSeries s = testing::to_series(r);
  SpectrumRecord rec = spectrum_of_run(s, AnalysisConfig{});
  rec.run_sha256 = "abc";
  write_spectrum_file(dir.file("spectrum.h5"), rec);
  const SpectrumRecord back = read_spectrum_file(dir.file("spectrum.h5"));
  EXPECT_DOUBLE_EQ(back.spectrum.frequency_hz, rec.spectrum.frequency_hz);
  EXPECT_NEAR(back.spectrum.frequency_hz, 6.0 / (2.0 * M_PI), 0.005 * 6.0 / (2.0 * M_PI));
  EXPECT_DOUBLE_EQ(back.spectrum.prominence, rec.spectrum.prominence);
  EXPECT_DOUBLE_EQ(back.window.t_start, rec.window.t_start);
  EXPECT_EQ(back.window.count, rec.window.count);
  EXPECT_EQ(back.run_sha256, "abc");
  // Stored for plots: every 4th padded bin (pad_factor 8 -> spacing ~ half the native
  // resolution) up to sqrt(g/d) = 70 Hz, here cut by the Nyquist frequency of 10 ms sampling.
  const std::size_t stride = rec.spectrum.n_fft / (2 * rec.spectrum.n_samples);
  EXPECT_EQ(stride, 4u);
  ASSERT_GT(back.spectrum.power.size(), 100u);
  EXPECT_NEAR(back.spectrum.frequency.back(), 50.0, 4 * rec.spectrum.bin_spacing_hz);
  for (std::size_t k = 0; k < back.spectrum.power.size(); ++k) {
    ASSERT_EQ(back.spectrum.power[k], rec.spectrum.power[k * stride]) << "bin " << k;
    ASSERT_EQ(back.spectrum.frequency[k], rec.spectrum.frequency[k * stride]) << "bin " << k;
  }
  // The scaled frequency attribute is f sqrt(d/g) of the run.
  const hid_t f = H5Fopen(dir.file("spectrum.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t a = H5Aopen(f, "scaled_frequency", H5P_DEFAULT);
  double sf = 0.0;
  H5Aread(a, H5T_NATIVE_DOUBLE, &sf);
  H5Aclose(a);
  H5Fclose(f);
  EXPECT_DOUBLE_EQ(sf, rec.spectrum.frequency_hz * std::sqrt(0.002 / 9.81));
}

TEST(SpectrumFile, RunFileIsNotASpectrum) {
  testing::TempDir dir;
  write_run(dir.file("run.h5"), simple_run());
  const std::string msg = input_error([&] { read_spectrum_file(dir.file("run.h5")); });
  EXPECT_NE(msg.find("expected \"chutewave-spectrum/1\""), std::string::npos) << msg;
}

}  // namespace
}  // namespace chutewave::analysis
