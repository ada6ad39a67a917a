#include "observables/observables.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace chutewave {

namespace {

// Mass-weighted mean velocity and fluctuation sum sum_i m_i |u_i - U|^2 of a set of particles,
// two passes so that the fluctuations do not suffer the cancellation of <u^2> - <u>^2 at the
// tens of m/s of the mean flow.
struct Moments {
  double mass = 0.0;
  std::array<double, 3> mean{};
  double fluctuation = 0.0;
};

template <class InSet>
Moments moments(const Particles& p, InSet in_set) {
  Moments m;
  std::array<double, 3> mom{};
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!in_set(i)) continue;
    m.mass += p.mass[i];
    mom[0] += p.mass[i] * p.vx[i];
    mom[1] += p.mass[i] * p.vy[i];
    mom[2] += p.mass[i] * p.vz[i];
  }
  if (m.mass <= 0.0) return m;
  for (int k = 0; k < 3; ++k) m.mean[k] = mom[k] / m.mass;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!in_set(i)) continue;
    const double du = p.vx[i] - m.mean[0], dv = p.vy[i] - m.mean[1], dw = p.vz[i] - m.mean[2];
    m.fluctuation += p.mass[i] * (du * du + dv * dv + dw * dw);
  }
  return m;
}

double temperature_of(const Moments& m) {
  return m.mass > 0.0 ? m.fluctuation / (3.0 * m.mass) : 0.0;
}

}  // namespace

double granular_temperature(const Particles& p, double z_min, double z_max) {
  return temperature_of(
      moments(p, [&](std::size_t i) { return p.z[i] >= z_min && p.z[i] <= z_max; }));
}

SeriesRow measure_series(double t, const Particles& p, const Box& box, const OutputSpec& out,
                         [[maybe_unused]] double d_nominal, const WallLoads& loads,
                         std::int64_t contacts, double max_overlap_fraction) {
  SeriesRow row;
  row.t = t;
  double mass = 0.0, ke = 0.0;
  std::array<double, 3> mx{};
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double m = p.mass[i];
    mass += m;
    mx[0] += m * p.x[i];
    mx[1] += m * p.y[i];
    mx[2] += m * p.z[i];
    ke += 0.5 * m * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
  }
  if (mass > 0.0)
    for (int k = 0; k < 3; ++k) row.com[k] = mx[k] / mass;
  const Moments all = moments(p, [](std::size_t) { return true; });
  row.vel = all.mean;
  row.ke = ke;
  row.temperature = temperature_of(all);
  // Centre within wall_layer of the wall: z <= wall_layer (lo), z >= lz - wall_layer (hi).
  row.temperature_lo = granular_temperature(p, -INFINITY, out.wall_layer);
  row.temperature_hi = granular_temperature(p, box.lz - out.wall_layer, INFINITY);
  row.wall_force_lo = loads.lo;
  row.wall_force_hi = loads.hi;
  row.contacts = contacts;
  row.max_overlap = max_overlap_fraction;
  return row;
}

double sphere_slab_volume(double zc, double r, double a, double b) {
  const double lo = std::max(a, zc - r) - zc, hi = std::min(b, zc + r) - zc;
  if (hi <= lo) return 0.0;
  // Antiderivative of pi (r^2 - u^2): pi (r^2 u - u^3 / 3).
  const auto f = [r](double u) { return std::numbers::pi * (r * r * u - u * u * u / 3.0); };
  return f(hi) - f(lo);
}

ProfileAccumulator::ProfileAccumulator(const Box& b, int n)
    : box(b),
      bins(n),
      phi_sum(static_cast<std::size_t>(n), 0.0),
      mass_sum(static_cast<std::size_t>(n), 0.0),
      momentum_y_sum(static_cast<std::size_t>(n), 0.0),
      fluctuation_sum(static_cast<std::size_t>(n), 0.0) {
  if (n <= 0) throw std::invalid_argument("ProfileAccumulator: profile_bins must be positive");
}

std::vector<double> ProfileAccumulator::z_edges() const {
  std::vector<double> e(static_cast<std::size_t>(bins) + 1);
  for (int k = 0; k <= bins; ++k) e[static_cast<std::size_t>(k)] = box.lz * k / bins;
  return e;
}

void ProfileAccumulator::add(const Particles& p) {
  if (bins <= 0 || phi_sum.size() != static_cast<std::size_t>(bins))
    throw std::logic_error("ProfileAccumulator::add on an accumulator without bins");
  const auto nb = static_cast<std::size_t>(bins);
  const double dz = box.lz / bins;
  const double bin_volume = box.lx * box.ly * dz;
  const auto bin_of = [&](double z) {
    const double k = std::floor(z / dz);
    return static_cast<std::size_t>(std::clamp(k, 0.0, static_cast<double>(nb - 1)));
  };
  std::vector<double> mass(nb, 0.0), mom(nb * 3, 0.0), fluct(nb, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    // Volume: every bin the sphere reaches (at most ceil(d/dz) + 1 of them).
    const double r = p.radius[i];
    const std::size_t k0 = bin_of(p.z[i] - r), k1 = bin_of(p.z[i] + r);
    for (std::size_t k = k0; k <= k1; ++k)
      phi_sum[k] += sphere_slab_volume(p.z[i], r, dz * static_cast<double>(k),
                                       dz * static_cast<double>(k + 1)) /
                    bin_volume;
    const std::size_t k = bin_of(p.z[i]);
    mass[k] += p.mass[i];
    mom[3 * k] += p.mass[i] * p.vx[i];
    mom[3 * k + 1] += p.mass[i] * p.vy[i];
    mom[3 * k + 2] += p.mass[i] * p.vz[i];
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::size_t k = bin_of(p.z[i]);
    const double du = p.vx[i] - mom[3 * k] / mass[k];
    const double dv = p.vy[i] - mom[3 * k + 1] / mass[k];
    const double dw = p.vz[i] - mom[3 * k + 2] / mass[k];
    fluct[k] += p.mass[i] * (du * du + dv * dv + dw * dw);
  }
  for (std::size_t k = 0; k < nb; ++k) {
    mass_sum[k] += mass[k];
    momentum_y_sum[k] += mom[3 * k + 1];
    fluctuation_sum[k] += fluct[k];
  }
  ++samples;
}

ProfileWindow ProfileAccumulator::take_window(double t) {
  const auto nb = static_cast<std::size_t>(bins);
  ProfileWindow w;
  w.t = t;
  w.phi.assign(nb, 0.0);
  w.vy.assign(nb, 0.0);
  w.temperature.assign(nb, 0.0);
  for (std::size_t k = 0; k < nb; ++k) {
    if (samples > 0) w.phi[k] = phi_sum[k] / static_cast<double>(samples);
    if (mass_sum[k] > 0.0) {
      w.vy[k] = momentum_y_sum[k] / mass_sum[k];
      w.temperature[k] = fluctuation_sum[k] / (3.0 * mass_sum[k]);
    }
  }
  samples = 0;
  std::fill(phi_sum.begin(), phi_sum.end(), 0.0);
  std::fill(mass_sum.begin(), mass_sum.end(), 0.0);
  std::fill(momentum_y_sum.begin(), momentum_y_sum.end(), 0.0);
  std::fill(fluctuation_sum.begin(), fluctuation_sum.end(), 0.0);
  return w;
}

Snapshot take_snapshot(double t, const Particles& p) {
  Snapshot s;
  s.t = t;
  const std::size_t n = p.size();
  s.position.resize(3 * n);
  s.velocity.resize(3 * n);
  s.omega.resize(3 * n);
  s.radius = p.radius;
  for (std::size_t i = 0; i < n; ++i) {
    s.position[3 * i] = p.x[i];
    s.position[3 * i + 1] = p.y[i];
    s.position[3 * i + 2] = p.z[i];
    s.velocity[3 * i] = p.vx[i];
    s.velocity[3 * i + 1] = p.vy[i];
    s.velocity[3 * i + 2] = p.vz[i];
    s.omega[3 * i] = p.wx[i];
    s.omega[3 * i + 1] = p.wy[i];
    s.omega[3 * i + 2] = p.wz[i];
  }
  return s;
}

}  // namespace chutewave
