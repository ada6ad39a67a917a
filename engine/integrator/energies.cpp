// Kinetic and elastic energy of the state (energy balances in tests).
#include <cmath>

#include "contact/contact_law.hpp"
#include "integrator/simulation.hpp"

namespace chutewave {

double Simulation::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t u = 0; u < p.size(); ++u) {
    const auto i = static_cast<std::size_t>(nl.slot_of[u]);
    e += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]) +
         0.5 * p.inertia[i] * (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]);
  }
  return e;
}

double Simulation::elastic_energy() const {
  const ContactParams& law = cfg.contact;
  double e = 0.0;
  for (std::size_t u = 0; u < p.size(); ++u) {
    const auto i = static_cast<std::size_t>(nl.slot_of[u]);
    for (std::size_t q = nl.row_start[i]; q < nl.row_start[i + 1]; ++q) {
      const auto j = static_cast<std::size_t>(nl.partner[q]);
      const double dx = nl.wrap_dx(p.x[j] - p.x[i]), dy = nl.wrap_dy(p.y[j] - p.y[i]),
                   dz = p.z[j] - p.z[i];
      const double delta = p.radius[i] + p.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
      e += normal_elastic_energy(delta, law) +
           tangential_elastic_energy(Vec3{nl.xi_x[q], nl.xi_y[q], nl.xi_z[q]}, delta, law);
    }
    for (int s = 0; s < 2; ++s) e += ws.elastic_energy(s, i, u, p);
  }
  return e;
}

}  // namespace chutewave
