#pragma once
// The contact law of docs/design.md §2 (table 1 of the paper): Hertz-Mindlin normal force with
// delta^{1/4} viscoelastic damping, history-dependent tangential spring, Coulomb slip.
// Pure functions of numbers and a parameter struct (CONTRIBUTING.md, "Style"): no particle arrays,
// no lists, no walls. Pair loop and walls compute (delta, n, v) and call these.
//
// Conventions: n is the unit normal from i to its partner j; v = v_i - v_j + (r_i w_i + r_j w_j) x
// n is the relative velocity of i's surface at the contact point; vn = v.n > 0 while approaching.
// Forces returned act on i (the partner receives the opposite).
#include <algorithm>
#include <cmath>

#include "contact/contact_params.hpp"
#include "contact/vec3.hpp"

namespace chutewave {

// Normal force magnitude f_n = max(0, kappa_n delta^{3/2} + gamma_n delta^{1/4} vn); the force on
// i is -f_n n. With vn > 0 (approach) damping adds repulsion, on separation it subtracts: it
// always opposes the normal relative motion. The max() keeps the contact from pulling.
// delta^{3/2} = delta sqrt(delta), delta^{1/4} = sqrt(sqrt(delta)): no pow() in the hot loop.
inline double normal_force(double delta, double vn, const ContactParams& p) {
  const double s = std::sqrt(delta);
  const double f = p.kappa_n * delta * s + p.gamma_n * std::sqrt(s) * vn;
  return f > 0.0 ? f : 0.0;
}

// Tangential force on i. xi is the stored spring (history) of this contact, updated in place:
//  1. rotate xi into the current tangent plane keeping its length (decision: rescale after
//     projection, as LIGGGHTS/LAMMPS "history" do, so a rolling pair does not lose spring),
//  2. xi += vt dt,
//  3. F_t = -kappa_t delta^{1/2} xi - gamma_t delta^{1/4} vt,
//  4. if |F_t| > mu f_n: F_t scaled to mu f_n and xi reset so that step 3 reproduces the scaled
//     force (the damping part included), i.e. xi = -(F_t + gamma_t delta^{1/4} vt)/(kappa_t
//     delta^{1/2}).
inline Vec3 tangential_force(Vec3& xi, Vec3 vt, Vec3 n, double delta, double fn, double dt,
                             const ContactParams& p) {
  // Written with selects, not branches: the pair loop runs this one contact per SIMD lane. Every
  // lane computes both sides and keeps the one the branch would have taken (a discarded side may
  // divide by zero; nothing traps), so the values are those of the branching form.
  const double len2 = dot(xi, xi);
  const Vec3 proj = xi - dot(xi, n) * n;
  const double plen2 = dot(proj, proj);
  // A spring exactly along n (only possible after a 90-degree turn in one step) has no tangent
  // direction left: it is dropped. A zero spring stays as it is.
  const double scale = plen2 > 0.0 ? std::sqrt(len2 / plen2) : 0.0;
  const bool rotate = len2 > 0.0;
  xi = Vec3{rotate ? scale * proj.x : xi.x, rotate ? scale * proj.y : xi.y,
            rotate ? scale * proj.z : xi.z};
  xi = xi + dt * vt;
  const double s = std::sqrt(delta);
  const double kt = p.kappa_t * s;
  const double gt = p.gamma_t * std::sqrt(s);
  const Vec3 ft = -(kt * xi) - gt * vt;
  const double fmax = p.mu * fn;
  const double ft2 = dot(ft, ft);
  const bool slip = ft2 > fmax * fmax;
  const Vec3 fslip = (fmax / std::sqrt(ft2)) * ft;
  const Vec3 xslip = (-1.0 / kt) * (fslip + gt * vt);
  xi = Vec3{slip ? xslip.x : xi.x, slip ? xslip.y : xi.y, slip ? xslip.z : xi.z};
  return Vec3{slip ? fslip.x : ft.x, slip ? fslip.y : ft.y, slip ? fslip.z : ft.z};
}

// Elastic energy stored in a contact, for energy balances in tests:
// normal: integral of kappa_n delta^{3/2} d delta = (2/5) kappa_n delta^{5/2};
// tangential: (1/2) kappa_t delta^{1/2} |xi|^2 (the spring at the current stiffness).
inline double normal_elastic_energy(double delta, const ContactParams& p) {
  if (delta <= 0.0) return 0.0;
  return 0.4 * p.kappa_n * delta * delta * std::sqrt(delta);
}
inline double tangential_elastic_energy(Vec3 xi, double delta, const ContactParams& p) {
  if (delta <= 0.0) return 0.0;
  return 0.5 * p.kappa_t * std::sqrt(delta) * dot(xi, xi);
}

// Everything a contact contributes, from its geometry: normal n (i -> partner), overlap, the
// relative surface velocity v, and the contact's spring xi (ignored when tangential == false,
// the bumpy-smooth case: normal force only, no torque).
struct ContactForce {
  Vec3 force;   // on i
  Vec3 n_x_ft;  // n x F_t: torque on i is r_i (n x F_t), on the partner r_j (n x F_t)
};

inline ContactForce contact_force(double delta, Vec3 n, Vec3 v, Vec3& xi, double dt,
                                  const ContactParams& p, bool tangential) {
  const double vn = dot(v, n);
  const double fn = normal_force(delta, vn, p);
  ContactForce c{-(fn * n), Vec3{}};
  if (tangential) {
    const Vec3 vt = v - vn * n;
    const Vec3 ft = tangential_force(xi, vt, n, delta, fn, dt, p);
    c.force = c.force + ft;
    c.n_x_ft = cross(n, ft);
  }
  return c;
}

}  // namespace chutewave
