#pragma once
// The head-on collision of two spheres under the normal law, integrated numerically: the
// contact time and restitution that config/load.hpp's derive() and the dt bound rest on.
namespace chutewave {

// One head-on collision of the design's normal law, f_n = max(0, kn d^{3/2} + gn d^{1/4} d'),
// between two spheres of reduced mass m_eff at impact speed v0 (RK4, ~2e4 steps).
struct HeadOnCollision {
  double duration = 0.0;     // time from first touch until the overlap is zero again, s
  double restitution = 0.0;  // rebound speed / impact speed
  double max_overlap = 0.0;  // m
};
// Throws InputError naming contact.gamma_n when the contact is so damped that it never ends.
HeadOnCollision head_on_collision(double m_eff, double kappa_n, double gamma_n, double v0);

}  // namespace chutewave
