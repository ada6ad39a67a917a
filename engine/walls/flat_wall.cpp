#include "walls/flat_wall.hpp"

#include "contact/contact_law.hpp"

namespace chutewave {

PlaneContact plane_contact(double delta, Vec3 n, Vec3 v, Vec3 om, double r, Vec3& xi, double dt,
                           const ContactParams& law, bool rough) {
  PlaneContact out;
  if (!rough) {
    // Smooth: the normal law alone, from the normal velocity (the spin term (r w x n).n is 0).
    out.force = -(normal_force(delta, dot(v, n), law) * n);
    return out;
  }
  const Vec3 vc = v + r * cross(om, n);
  const ContactForce c = contact_force(delta, n, vc, xi, dt, law, true);
  out.force = c.force;
  out.torque = r * c.n_x_ft;
  return out;
}

}  // namespace chutewave
