#include "contact/head_on_collision.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/errors.hpp"
#include "common/number_text.hpp"

namespace chutewave {

HeadOnCollision head_on_collision(double m_eff, double kappa_n, double gamma_n, double v0) {
  // Relative motion of a head-on pair: m_eff delta'' = -f_n,
  // f_n = max(0, kn delta^{3/2} + gn delta^{1/4} delta') (docs/design.md §2). The max() cuts the
  // tensile part near separation; without it the constants give e = 0.8695 instead of 0.8730.
  const auto accel = [&](double d, double v) {
    if (d <= 0.0) return 0.0;
    const double f = kappa_n * d * std::sqrt(d) + gamma_n * std::sqrt(std::sqrt(d)) * v;
    return -std::max(0.0, f) / m_eff;
  };
  // Undamped Hertz: delta_max = (5 m v^2 / 4 kn)^{2/5}, t_c = 2.9432 delta_max / v
  // (Johnson 1985 §11.4); it sets the step, 2e4 steps per contact.
  const double d_max = std::pow(1.25 * m_eff * v0 * v0 / kappa_n, 0.4);
  const double t_hertz = 2.94325 * d_max / v0;
  const double h = t_hertz / 2.0e4;
  if (!(std::isfinite(t_hertz) && h > 0.0 && t_hertz < 1.0e6)) {
    throw InputError("contact.kappa_n = " + shortest_text(kappa_n) + " with a particle mass of " +
                         shortest_text(2.0 * m_eff) +
                         " kg gives no computable contact time; valid: "
                         "positive values of ordinary size (table 1: kappa_n = 1.57e6)",
                     "contact.kappa_n");
  }
  double t = 0.0, d = 0.0, v = v0, peak = 0.0;
  while (true) {
    const double k1d = v, k1v = accel(d, v);
    const double k2d = v + 0.5 * h * k1v, k2v = accel(d + 0.5 * h * k1d, v + 0.5 * h * k1v);
    const double k3d = v + 0.5 * h * k2v, k3v = accel(d + 0.5 * h * k2d, v + 0.5 * h * k2v);
    const double k4d = v + h * k3v, k4v = accel(d + h * k3d, v + h * k3v);
    const double dn = d + h / 6.0 * (k1d + 2.0 * k2d + 2.0 * k3d + k4d);
    const double vn = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    if (dn <= 0.0 && t > 0.0) {
      // Near separation the force is (nearly) zero, so the motion is linear in the step.
      const double frac = d / (d - dn);
      return {t + frac * h, -(v + frac * (vn - v)) / v0, peak};
    }
    d = dn;
    v = vn;
    t += h;
    peak = std::max(peak, d);
    if (t > 50.0 * t_hertz) {
      throw InputError("contact.gamma_n = " + shortest_text(gamma_n) +
                           " damps a head-on contact at " + shortest_text(v0) +
                           " m/s so strongly that it does not end within 50 Hertz contact times; "
                           "valid: a smaller contact.gamma_n (table 1: 0.285)",
                       "contact.gamma_n");
    }
  }
}

}  // namespace chutewave
