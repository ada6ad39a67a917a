#pragma once
// Synthetic runs in the run-file format of docs/design.md §3, written with the HDF5 C API directly
// so the analysis is tested against files it did not write itself.
#include <cstdint>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "analysis/run_series.hpp"

namespace chutewave::analysis::testing {

struct SyntheticRun {
  std::vector<double> t;
  std::vector<double> com, vel;  // S x 3, row-major
  std::vector<double> temperature_lo, temperature_hi;
  double d = 0.002, g = 9.81;
  std::int64_t seed = 7;
  double phi_actual = 0.3512;
  std::string wall_lo = "flat-rough", wall_hi = "bumpy-smooth";
  std::string config_yaml = "seed: 7\nparticles:\n  diameter: 0.002\n  phi: 0.35\n";
  std::optional<std::string> format = std::string(run_format);
  bool fixed_length_strings = false;  // store string attributes fixed-length (h5py's default)
};

using Signal = std::function<double(double)>;

// n samples every dt from t0; z_COM = z(t), v_y = vy(t); T_lo = 1 + t, T_hi = 2 + t / 2.
SyntheticRun make_run(std::size_t n, double dt, double t0, const Signal& z, const Signal& vy);

void write_run(const std::string& path, const SyntheticRun& r);

// The same run as read_run_series would return it, without a file.
RunSeries to_series(const SyntheticRun& r);

// A fresh directory for one test's files, removed with its contents at the end of the test.
struct TempDir {
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string path;
  std::string file(const std::string& name) const { return path + "/" + name; }
};

// Gaussian noise with a fixed seed, so every test is reproducible.
class Noise {
 public:
  explicit Noise(double sigma, std::uint64_t seed = 12345) : sigma_(sigma), rng_(seed) {}
  double operator()() { return sigma_ * dist_(rng_); }

 private:
  double sigma_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> dist_{0.0, 1.0};
};

// AR(1) series x_i = phi x_{i-1} + e_i, e_i ~ N(0, 1), started in its stationary distribution
// (x_0 ~ N(0, 1 / (1 - phi^2))), |phi| < 1: rho(k) = phi^k, so its integrated autocorrelation
// time is (1 + phi) / (1 - phi) samples and its variance 1 / (1 - phi^2).
std::vector<double> ar1(std::size_t n, double phi, std::mt19937_64& rng);

// (1 + phi) / (1 - phi).
inline double ar1_tau(double phi) { return (1.0 + phi) / (1.0 - phi); }

}  // namespace chutewave::analysis::testing
