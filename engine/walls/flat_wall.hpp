#pragma once
// A flat wall (docs/design.md §2, table 2; issue 17): the plane itself, at rest. Friction mu_w > 0
// (flat-rough: mu_w = the particles' mu): normal and tangential law with lever arm r_i and one
// spring per (particle, wall). Friction 0 (flat-smooth): normal force only.
#include "config/config.hpp"
#include "contact/vec3.hpp"

namespace chutewave {

// The plane's contribution to a particle (radius r, velocity v, spin om) at overlap delta > 0
// with n the unit normal from the particle to the plane; advances the spring xi when rough.
struct PlaneContact {
  Vec3 force;   // on the particle
  Vec3 torque;  // on the particle
};
PlaneContact plane_contact(double delta, Vec3 n, Vec3 v, Vec3 om, double r, Vec3& xi, double dt,
                           const ContactParams& law, bool rough);

}  // namespace chutewave
