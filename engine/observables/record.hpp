#pragma once
// What a run has measured so far (docs/design.md §3): /series rows, /profiles windows and
// /snapshots. Kept in memory so that a checkpoint holds it whole and a resumed run
// writes exactly what an uninterrupted one would.
#include <array>
#include <cstdint>
#include <vector>

namespace chutewave {

struct SeriesRow {
  double t = 0.0;
  std::array<double, 3> com{};            // centre of mass, m
  std::array<double, 3> vel{};            // mean velocity, m/s
  double ke = 0.0;                        // translational kinetic energy, J
  double temperature = 0.0;               // whole box, m^2/s^2
  double temperature_lo = 0.0;            // within wall_layer of z = 0
  double temperature_hi = 0.0;            // within wall_layer of z = lz
  std::array<double, 3> wall_force_lo{};  // force of the particles on the lo wall, N
  std::array<double, 3> wall_force_hi{};
  std::int64_t contacts = 0;
  double max_overlap = 0.0;  // fraction of d
};

struct ProfileWindow {
  double t = 0.0;                            // window end time
  std::vector<double> phi, vy, temperature;  // one value per z bin
};

struct Snapshot {
  double t = 0.0;
  std::vector<double> position, velocity, omega;  // N*3, row-major
  std::vector<double> radius;                     // N
};

struct RunRecord {
  std::vector<SeriesRow> series;
  std::vector<double> z_edges;  // profile_bins + 1
  std::vector<ProfileWindow> profiles;
  // output.profile_window: instantaneous profiles (one sample each; t = the sample's time)
  std::vector<ProfileWindow> window_profiles;
  std::vector<Snapshot> snapshots;
};

}  // namespace chutewave
