// Numerical guards (docs/design.md §3): a particle given outside the walls or not finite, a
// particle that left the box or went non-finite in a drift, and overlaps beyond the bounds of
// simulation.hpp (warning once, then failure). Each failure is a NumericalError naming the
// step, time and particle.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

#include "common/errors.hpp"
#include "integrator/simulation.hpp"

namespace chutewave {

namespace {

std::string where(std::uint64_t step, double t, std::size_t i) {
  std::ostringstream m;
  m.precision(9);
  m << "at step " << step << " (t = " << t << " s), particle " << i;
  return m.str();
}

// A value as the English diagnostic prints it (`precision` significant digits): the fields of
// the machine-readable diagnostic then agree with the message digit for digit.
double as_printed(double v, int precision) {
  std::ostringstream m;
  m.precision(precision);
  m << v;
  return std::strtod(m.str().c_str(), nullptr);
}

std::array<double, 3> as_printed(double x, double y, double z, int precision) {
  return {as_printed(x, precision), as_printed(y, precision), as_printed(z, precision)};
}

}  // namespace

void Simulation::check_initial_particle(std::size_t i) const {
  if (!(p.radius[i] > 0.0) || !(p.mass[i] > 0.0) || !(p.inertia[i] > 0.0)) {
    std::ostringstream m;
    m << "initial state: particle " << i << " has radius " << p.radius[i] << " m, mass "
      << p.mass[i] << " kg, inertia " << p.inertia[i] << " kg m^2; valid: all positive";
    throw InputError(m.str());
  }
  // A particle given outside the walls (or not finite) is a numerical guard failure at step 0
  // (docs/design.md §3: a particle through a wall), not silently moved.
  if (!(p.z[i] >= 0.0 && p.z[i] <= cfg.box.lz) ||
      !std::isfinite(p.x[i] + p.y[i] + p.vx[i] + p.vy[i] + p.vz[i] + p.wx[i] + p.wy[i] + p.wz[i])) {
    std::ostringstream m;
    m.precision(9);
    m << where(0, 0.0, i) << ": initial position (" << p.x[i] << ", " << p.y[i] << ", " << p.z[i]
      << ") m is outside the walls z = 0 and " << cfg.box.lz << " m or the state is not finite";
    GuardFailure f;
    f.kind = std::isfinite(p.x[i] + p.y[i] + p.z[i] + p.vx[i] + p.vy[i] + p.vz[i] + p.wx[i] +
                           p.wy[i] + p.wz[i])
                 ? "outside-walls"
                 : "not-finite";
    f.step = 0;
    f.time = 0.0;
    f.particle = i;
    f.position = as_printed(p.x[i], p.y[i], p.z[i], 9);
    f.velocity = as_printed(p.vx[i], p.vy[i], p.vz[i], 9);
    throw NumericalError(m.str(), f);
  }
}

void Simulation::throw_if_bad() const {
  const std::size_t n = p.size();
  std::size_t who = n;
  for (const DriftResult& r : drift_results) who = std::min(who, r.bad);
  if (who == n) return;
  const auto i = static_cast<std::size_t>(nl.slot_of[who]);
  std::ostringstream m;
  m.precision(9);
  const bool finite = std::isfinite(p.x[i] + p.y[i] + p.z[i] + p.vx[i] + p.vy[i] + p.vz[i] +
                                    p.wx[i] + p.wy[i] + p.wz[i]);
  m << where(steps, time(), who) << ": "
    << (!finite ? "position, velocity or spin is not finite (NaN/Inf)"
                : "left the box between the walls")
    << "; position (" << p.x[i] << ", " << p.y[i] << ", " << p.z[i] << ") m, velocity (" << p.vx[i]
    << ", " << p.vy[i] << ", " << p.vz[i] << ") m/s, walls at z = 0 and " << cfg.box.lz << " m";
  GuardFailure f;
  f.kind = finite ? "left-box" : "not-finite";
  f.step = steps;
  f.time = as_printed(time(), 9);
  f.particle = who;
  f.position = as_printed(p.x[i], p.y[i], p.z[i], 9);
  f.velocity = as_printed(p.vx[i], p.vy[i], p.vz[i], 9);
  throw NumericalError(m.str(), f);
}

bool Simulation::overlap_stops(double worst) const {
  const double d = cfg.particles.diameter;
  return worst > overlap_fail_fraction * d ||
         (!warned_overlap && worst > overlap_warn_fraction * d);
}

void Simulation::check_overlap() const {
  const double d = cfg.particles.diameter;
  if (max_delta <= overlap_warn_fraction * d) return;
  if (max_delta > overlap_fail_fraction * d) {
    // Find the contact (rare path: only when the run is about to stop).
    // slot of the particle named, so that the diagnostic can say where in the chute it is
    std::size_t who = 0, slot = p.size();
    std::string what = "a wall";
    GuardFailure f;
    f.kind = "overlap";
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (std::size_t q = nl.row_start[i]; q < nl.row_start[i + 1]; ++q) {
        const auto j = static_cast<std::size_t>(nl.partner[q]);
        const double dx = nl.wrap_dx(p.x[j] - p.x[i]), dy = nl.wrap_dy(p.y[j] - p.y[i]),
                     dz = p.z[j] - p.z[i];
        if (p.radius[i] + p.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz) >= max_delta) {
          who = static_cast<std::size_t>(id[i]);
          slot = i;
          what = "particle " + std::to_string(id[j]);
          f.partner_particle = static_cast<std::uint64_t>(id[j]);
          f.partner_wall.clear();
        }
      }
      const bool lo = p.radius[i] - p.z[i] >= max_delta;
      if (lo || p.radius[i] - (cfg.box.lz - p.z[i]) >= max_delta) {
        who = static_cast<std::size_t>(id[i]);
        slot = i;
        what = lo ? "the lo wall" : "the hi wall";
        f.partner_particle.reset();
        f.partner_wall = lo ? "lo" : "hi";
      }
    }
    std::ostringstream m;
    m.precision(4);
    m << where(steps, time(), who) << ": overlap with " << what << " is " << max_delta / d
      << " d, beyond the bound " << overlap_fail_fraction
      << " d (time step too large for the impact speeds, or particles placed overlapping)";
    if (slot < p.size())
      m << "; position (" << p.x[slot] << ", " << p.y[slot] << ", " << p.z[slot]
        << ") m, velocity (" << p.vx[slot] << ", " << p.vy[slot] << ", " << p.vz[slot] << ") m/s";
    f.step = steps;
    f.time = as_printed(time(), 9);
    f.overlap_d = as_printed(max_delta / d, 4);
    f.bound_d = as_printed(overlap_fail_fraction, 4);
    // who stays 0 when no pair or flat wall holds the overlap (a bumpy wall's sphere): the
    // message says particle 0 then, and so does the diagnostic.
    f.particle = who;
    if (slot < p.size()) {
      f.position = as_printed(p.x[slot], p.y[slot], p.z[slot], 4);
      f.velocity = as_printed(p.vx[slot], p.vy[slot], p.vz[slot], 4);
    }
    throw NumericalError(m.str(), f);
  }
  if (!warned_overlap) {
    warned_overlap = true;
    std::ostringstream m;
    m.precision(4);
    m << "warning: at step " << steps << " (t = " << time() << " s) the largest overlap is "
      << max_delta / d << " d, above " << overlap_warn_fraction << " d: consider a smaller time.dt";
    warnings.push_back(m.str());
  }
}

}  // namespace chutewave
