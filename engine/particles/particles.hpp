#pragma once
// Particle state as structure-of-arrays (the hot loops stream over one component at a time).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace chutewave {

struct Particles {
  std::vector<double> x, y, z;     // position, m
  std::vector<double> vx, vy, vz;  // velocity, m/s
  std::vector<double> wx, wy, wz;  // angular velocity, rad/s
  std::vector<double> fx, fy, fz;  // force, N (scratch of the integrator)
  std::vector<double> tx, ty, tz;  // torque, N m (scratch of the integrator)
  std::vector<double> radius;      // m
  std::vector<double> mass;        // kg
  std::vector<double> inertia;     // 2/5 m r^2, kg m^2

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
};

// One stored tangential spring, for checkpoints: partner j >= 0 is a particle,
// j == wall_lo / wall_hi is that wall (flat-rough walls only carry history).
struct ContactHistoryEntry {
  static constexpr std::int64_t wall_lo = -1;
  static constexpr std::int64_t wall_hi = -2;
  std::int64_t i = 0;
  std::int64_t j = 0;
  double xi[3] = {0.0, 0.0, 0.0};
};

}  // namespace chutewave
