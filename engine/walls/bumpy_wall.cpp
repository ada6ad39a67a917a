#include "walls/bumpy_wall.hpp"

#include <algorithm>
#include <numbers>
#include <sstream>

#include "common/errors.hpp"
#include "contact/contact_law.hpp"

namespace chutewave {

BumpyLattice make_bumpy_lattice(const Box& box, const BumpySpec& spec, const std::string& key) {
  BumpyLattice lat;
  lat.radius = 0.5 * spec.diameter;
  lat.kind = spec.lattice;
  const bool hex = spec.lattice == WallLattice::hex;
  const double row = hex ? spec.spacing * std::sqrt(3.0) / 2.0 : spec.spacing;
  lat.nx = static_cast<int>(std::floor(box.lx / spec.spacing * (1.0 + 1e-12)));
  lat.ny = hex ? 2 * static_cast<int>(std::floor(box.ly / (2.0 * row) * (1.0 + 1e-12)))
               : static_cast<int>(std::floor(box.ly / row * (1.0 + 1e-12)));
  if (lat.nx < 2 || lat.ny < 2 || spec.spacing <= 0.0) {
    std::ostringstream m;
    m << key << " = " << spec.spacing << ": a " << to_string(spec.lattice)
      << " wall lattice needs at least 2 spheres per row and 2 rows in the box (" << box.lx << " x "
      << box.ly << " m), so the spacing must be in (0, "
      << std::min(box.lx / 2.0, hex ? box.ly / std::sqrt(3.0) : box.ly / 2.0) << "]";
    throw InputError(m.str());
  }
  lat.ax = box.lx / lat.nx;
  lat.ay = box.ly / lat.ny;
  return lat;
}

void bumpy_contacts(const BumpyLattice& lat, double z_w, Vec3 c, Vec3 v, double r,
                    const ContactParams& law, std::vector<BumpyContact>& out) {
  for_each_bump(lat, z_w, c, r, [&](Vec3 n, double delta, int) {
    // Smooth: normal force only, from the particle's own velocity (wall at rest; the spin term
    // (r w x n).n vanishes).
    const double fn = normal_force(delta, dot(v, n), law);
    out.push_back({n, delta, -(fn * n)});
  });
}

HollowGeometry hollow_geometry(const BumpyLattice& lat, const Box& box, double r) {
  HollowGeometry h;
  h.coverage = lat.spheres() * std::numbers::pi * lat.radius * lat.radius / (box.lx * box.ly);
  if (lat.kind == WallLattice::hex) {
    // Circumcentre of the triangle (0, 0), (ax, 0), (ax/2, ay): at (ax/2, y0) with
    // (ax/2)^2 + y0^2 = (ay - y0)^2.
    const double y0 = (lat.ay * lat.ay - 0.25 * lat.ax * lat.ax) / (2.0 * lat.ay);
    h.rho = std::hypot(0.5 * lat.ax, y0);
  } else {
    h.rho = 0.5 * std::hypot(lat.ax, lat.ay);  // centre of a cell
  }
  const double touch = lat.radius + r;
  const double on_spheres = touch > h.rho ? std::sqrt(touch * touch - h.rho * h.rho) : 0.0;
  h.reaches_plane = on_spheres <= r;
  h.rest_height = std::max(on_spheres, r);
  h.depth = touch - h.rest_height;
  return h;
}

}  // namespace chutewave
