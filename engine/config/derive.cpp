// derive(): the constants of the contact law, computed once from the config.
#include <numbers>

#include "config/load.hpp"
#include "contact/head_on_collision.hpp"

namespace chutewave {

Derived derive(const Config& c) {
  Derived out;
  const double d = c.particles.diameter;
  out.particle_mass = c.particles.density * std::numbers::pi * d * d * d / 6.0;
  const double m_eff = 0.5 * out.particle_mass;  // two equal spheres
  out.t_contact_1ms = head_on_collision(m_eff, c.contact.kappa_n, c.contact.gamma_n, 1.0).duration;
  const HeadOnCollision fast = head_on_collision(m_eff, c.contact.kappa_n, c.contact.gamma_n, 10.0);
  out.t_contact_10ms = fast.duration;
  // This damping (gn delta^{1/4}) makes e independent of the impact speed (Tsuji et al. 1992).
  out.restitution = fast.restitution;
  out.steps_per_contact_1ms = out.t_contact_1ms / c.time.dt;
  out.steps_per_contact_10ms = out.t_contact_10ms / c.time.dt;
  return out;
}

}  // namespace chutewave
