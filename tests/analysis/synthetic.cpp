#include "synthetic.hpp"

#include <hdf5.h>
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace chutewave::analysis::testing {

namespace {

void check(herr_t rc, const char* what) {
  if (rc < 0) throw std::runtime_error(std::string("test writer: HDF5 failed at ") + what);
}

void string_attr(hid_t obj, const char* name, const std::string& v, bool fixed) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  if (fixed) {
    H5Tset_size(type, v.size() + 1);
    H5Tset_strpad(type, H5T_STR_NULLTERM);
  } else {
    H5Tset_size(type, H5T_VARIABLE);
  }
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  const char* p = v.c_str();
  check(fixed ? H5Awrite(a, type, v.c_str()) : H5Awrite(a, type, &p), name);
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
}

template <typename T>
void scalar_attr(hid_t obj, const char* name, hid_t file_type, hid_t mem_type, T v) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(obj, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT);
  check(H5Awrite(a, mem_type, &v), name);
  H5Aclose(a);
  H5Sclose(space);
}

void dataset(hid_t group, const char* name, const std::vector<double>& v, std::size_t cols) {
  const hsize_t dims[2] = {v.size() / cols, cols};
  const hid_t space = H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr);
  const hid_t ds =
      H5Dcreate2(group, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  check(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), name);
  H5Dclose(ds);
  H5Sclose(space);
}

}  // namespace

SyntheticRun make_run(std::size_t n, double dt, double t0, const Signal& z, const Signal& vy) {
  SyntheticRun r;
  r.t.resize(n);
  r.com.assign(3 * n, 0.0);
  r.vel.assign(3 * n, 0.0);
  r.temperature_lo.resize(n);
  r.temperature_hi.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = t0 + static_cast<double>(i) * dt;
    r.t[i] = t;
    r.com[3 * i + 0] = 0.025;
    r.com[3 * i + 1] = -0.5 * 9.81 * t * t;  // y_COM is unbounded in a periodic box
    r.com[3 * i + 2] = z(t);
    r.vel[3 * i + 1] = vy(t);
    r.temperature_lo[i] = 1.0 + t;
    r.temperature_hi[i] = 2.0 + 0.5 * t;
  }
  return r;
}

void write_run(const std::string& path, const SyntheticRun& r) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error("test writer: cannot create " + path);
  const bool fx = r.fixed_length_strings;
  if (r.format) string_attr(f, "format", *r.format, fx);
  string_attr(f, "engine_version", "0.1.0", fx);
  string_attr(f, "git_commit", "test", fx);
  string_attr(f, "created", "2026-01-01T00:00:00Z", fx);
  string_attr(f, "host", "test", fx);
  string_attr(f, "config_yaml", r.config_yaml, fx);
  string_attr(f, "config_sha256", "0", fx);
  string_attr(f, "wall_lo", r.wall_lo, fx);
  string_attr(f, "wall_hi", r.wall_hi, fx);
  scalar_attr(f, "threads", H5T_STD_I32LE, H5T_NATIVE_INT, 1);
  scalar_attr(f, "seed", H5T_STD_I64LE, H5T_NATIVE_INT64, r.seed);
  scalar_attr(f, "n_particles", H5T_STD_I64LE, H5T_NATIVE_INT64, std::int64_t{100});
  scalar_attr(f, "phi_actual", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, r.phi_actual);
  scalar_attr(f, "dt", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1e-6);
  scalar_attr(f, "d", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, r.d);
  scalar_attr(f, "g", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, r.g);
  {
    const hsize_t three = 3;
    const hid_t space = H5Screate_simple(1, &three, nullptr);
    const hid_t a = H5Acreate2(f, "box", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT);
    const double box[3] = {0.05, 0.05, 0.05};
    check(H5Awrite(a, H5T_NATIVE_DOUBLE, box), "box");
    H5Aclose(a);
    H5Sclose(space);
  }
  const hid_t s = H5Gcreate2(f, "series", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const std::size_t n = r.t.size();
  dataset(s, "t", r.t, 1);
  dataset(s, "com", r.com, 3);
  dataset(s, "vel", r.vel, 3);
  dataset(s, "ke", std::vector<double>(n, 1.0), 1);
  dataset(s, "temperature", std::vector<double>(n, 1.0), 1);
  dataset(s, "temperature_lo", r.temperature_lo, 1);
  dataset(s, "temperature_hi", r.temperature_hi, 1);
  dataset(s, "wall_force_lo", std::vector<double>(3 * n, 0.0), 3);
  dataset(s, "wall_force_hi", std::vector<double>(3 * n, 0.0), 3);
  dataset(s, "contacts", std::vector<double>(n, 0.0), 1);
  dataset(s, "max_overlap", std::vector<double>(n, 0.0), 1);
  H5Gclose(s);
  check(H5Fclose(f), "close");
}

RunSeries to_series(const SyntheticRun& r) {
  RunSeries s;
  s.path = "<synthetic>";
  s.d = r.d;
  s.g = r.g;
  s.seed = r.seed;
  s.phi_actual = r.phi_actual;
  s.wall_lo = r.wall_lo;
  s.wall_hi = r.wall_hi;
  s.config_yaml = r.config_yaml;
  s.t = r.t;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    s.com_z.push_back(r.com[3 * i + 2]);
    s.vel_y.push_back(r.vel[3 * i + 1]);
  }
  s.temperature_lo = r.temperature_lo;
  s.temperature_hi = r.temperature_hi;
  return s;
}

TempDir::TempDir() {
  std::string tmpl =
      (std::filesystem::temp_directory_path() / "chutewave-analysis-XXXXXX").string();
  if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed for " + tmpl);
  path = tmpl;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path, ec);
}

std::vector<double> ar1(std::size_t n, double phi, std::mt19937_64& rng) {
  std::normal_distribution<double> e(0.0, 1.0);
  std::vector<double> x(n);
  if (n == 0) return x;
  x[0] = e(rng) / std::sqrt(1.0 - phi * phi);
  for (std::size_t i = 1; i < n; ++i) x[i] = phi * x[i - 1] + e(rng);
  return x;
}

}  // namespace chutewave::analysis::testing
