#pragma once
// A run's configuration (design §2): plain structs with the documented defaults.
// Parse (yaml-cpp) -> these structs -> validate() (throws InputError naming key, value and
// valid range) -> derive() (constants computed once). Tests build the structs directly.
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace chutewave {

enum class WallKind { flat_rough, bumpy_smooth };

struct Box {
  double lx = 0.05, ly = 0.05, lz = 0.05;  // m; periodic in x and y, walls at z = 0 and z = lz
};

struct Walls {
  WallKind lo = WallKind::flat_rough;
  WallKind hi = WallKind::bumpy_smooth;
};

struct ParticleSpec {
  double diameter = 0.002;       // nominal d, m
  double polydispersity = 0.10;  // diameters uniform in [d(1-p), d(1+p)]
  double density = 2500.0;       // kg/m^3
  std::optional<double> phi;     // target solid fraction ...
  std::optional<std::string> initial_file;  // ... or given particles (CSV, or HDF5 run/checkpoint)
  double release_speed = 0.01;   // m/s, scale of random initial velocities
};

// Table 1 of the paper; the same constants for every pair and for flat-rough walls.
struct ContactParams {
  double kappa_n = 1.57e6;  // N/m^{3/2}
  double kappa_t = 2.06e6;  // N/m^{3/2}
  double gamma_n = 0.285;   // N s/m^{5/4}
  double gamma_t = 0.326;   // N s/m^{5/4}
  double mu = 0.5;
};

struct BumpySpec {
  double diameter = 0.002;  // wall sphere diameter d_w
  double spacing = 0.002;   // centre spacing a (before stretching to the periodic box)
};

struct TimeSpec {
  double dt = 1.0e-6;  // s
  double t_end = 1.0;  // s
};

struct OutputSpec {
  double sample_every = 1.0e-3;  // s, /series rows
  double wall_layer = 0.004;     // m, slab next to each wall for temperature_lo/hi
  int profile_bins = 25;
  double profile_every = 0.1;    // s
  std::vector<double> snapshots{0.0, 0.5, 1.0};  // s
  double checkpoint_every = 300.0;               // s of wall-clock time
};

struct Config {
  unsigned long long seed = 1;
  Box box;
  Walls walls;
  ParticleSpec particles;
  ContactParams contact;
  BumpySpec bumpy;
  std::array<double, 3> gravity{0.0, -9.81, 0.0};
  TimeSpec time;
  OutputSpec output;
  std::string source_yaml;  // the config file's text as read (for provenance)
};

const char* to_string(WallKind kind);  // "flat-rough" / "bumpy-smooth"

}  // namespace chutewave
