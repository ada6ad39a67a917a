#pragma once
// Small builders for the engine tests: configs and particles constructed directly.
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "config/config.hpp"
#include "particles/particles.hpp"

namespace chutewave::testing {

struct Sphere {
  double x, y, z, vx = 0, vy = 0, vz = 0, wx = 0, wy = 0, wz = 0, r = 0.001;
};

inline Particles make_particles(const std::vector<Sphere>& s, double density = 2500.0) {
  Particles p;
  p.resize(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    p.x[i] = s[i].x;
    p.y[i] = s[i].y;
    p.z[i] = s[i].z;
    p.vx[i] = s[i].vx;
    p.vy[i] = s[i].vy;
    p.vz[i] = s[i].vz;
    p.wx[i] = s[i].wx;
    p.wy[i] = s[i].wy;
    p.wz[i] = s[i].wz;
    p.radius[i] = s[i].r;
    p.mass[i] = density * 4.0 / 3.0 * std::numbers::pi * s[i].r * s[i].r * s[i].r;
    p.inertia[i] = 0.4 * p.mass[i] * s[i].r * s[i].r;
  }
  return p;
}

// No gravity, table-1 constants, walls far away unless a test moves them.
inline Config free_space(double dt = 1.0e-6) {
  Config c;
  c.gravity = {0.0, 0.0, 0.0};
  c.time.dt = dt;
  c.walls.lo = WallKind::flat_rough;
  c.walls.hi = WallKind::flat_rough;
  return c;
}

// Simple cubic lattice with spacing a and random velocities (scale v): a dense, colliding,
// non-overlapping start that needs no packing code.
inline Particles lattice(const Box& box, double a, double v, unsigned seed, double poly = 0.1) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Sphere> s;
  const int nx = static_cast<int>(box.lx / a), ny = static_cast<int>(box.ly / a),
            nz = static_cast<int>((box.lz - a) / a);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        Sphere q{(i + 0.5) * a, (j + 0.5) * a, (k + 1.0) * a};
        q.vx = v * u(rng);
        q.vy = v * u(rng);
        q.vz = v * u(rng);
        q.r = 0.001 * (1.0 + poly * u(rng));
        s.push_back(q);
      }
  return make_particles(s);
}

}  // namespace chutewave::testing
