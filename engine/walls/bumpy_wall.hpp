#pragma once
// A bumpy wall (design §2, table 2; issue 17): fixed spheres of diameter d_w whose centres lie
// in the wall plane, on a hexagonal or square lattice of spacing a stretched by the least
// amount that makes it periodic in the box, over a backing plane at the centres' plane (the
// plate the spheres are glued to; out of reach unless a hollow is wider than a particle).
// Friction 0 (bumpy-smooth): normal force only. Friction mu_w > 0 (bumpy-rough): the full
// tangential law at each wall sphere, one spring per (particle, wall sphere).
#include <cmath>
#include <vector>

#include "config/config.hpp"
#include "contact/vec3.hpp"

namespace chutewave {

// Lattice of wall spheres: rows along x (spacing ax), row k at y = k ay.
//  hex:    odd rows shifted by ax/2; nx = floor(lx / a), ny = the largest even number
//          <= ly / (a sqrt(3)/2), so ax >= a and ay >= a sqrt(3)/2 (ny even: the shift repeats).
//  square: no shift; nx = floor(lx / a), ny = floor(ly / a).
struct BumpyLattice {
  int nx = 0, ny = 0;
  double ax = 0.0, ay = 0.0;  // m
  double radius = 0.0;        // d_w / 2
  WallLattice kind = WallLattice::hex;
  double row_shift(long k) const { return kind == WallLattice::hex && (k & 1L) ? 0.5 : 0.0; }
  int spheres() const { return nx * ny; }
};
// Throws InputError naming `key` (e.g. "walls.hi.spacing") when fewer than 2 spheres fit a
// row or fewer than 2 rows fit the box.
BumpyLattice make_bumpy_lattice(const Box& box, const BumpySpec& spec,
                                const std::string& key = "bumpy.spacing");

// Calls visit(n, delta, id) for every wall sphere of the lattice in plane z_w that overlaps
// the sphere (centre c, radius r); n is the unit normal from c to the wall sphere, id the
// wall sphere's index in the periodic lattice (0 .. nx ny - 1). Unwrapped row and column
// indices make the separation direct (no minimum image); only the row shift comes from the
// index's parity, and ny is even for hex lattices.
template <class Visit>
void for_each_bump(const BumpyLattice& lat, double z_w, Vec3 c, double r, Visit&& visit) {
  const double reach = r + lat.radius;
  const double dz = z_w - c.z;
  if (std::abs(dz) >= reach) return;
  const long k0 = static_cast<long>(std::ceil((c.y - reach) / lat.ay));
  const long k1 = static_cast<long>(std::floor((c.y + reach) / lat.ay));
  for (long k = k0; k <= k1; ++k) {
    const double dy = static_cast<double>(k) * lat.ay - c.y;
    const double off = lat.row_shift(k);
    const long m0 = static_cast<long>(std::ceil((c.x - reach) / lat.ax - off));
    const long m1 = static_cast<long>(std::floor((c.x + reach) / lat.ax - off));
    for (long m = m0; m <= m1; ++m) {
      const double dx = (static_cast<double>(m) + off) * lat.ax - c.x;
      const double dist2 = dx * dx + dy * dy + dz * dz;
      if (dist2 >= reach * reach) continue;
      const double dist = std::sqrt(dist2);
      const long kk = ((k % lat.ny) + lat.ny) % lat.ny, mm = ((m % lat.nx) + lat.nx) % lat.nx;
      visit(Vec3{dx / dist, dy / dist, dz / dist}, reach - dist,
            static_cast<int>(kk * lat.nx + mm));
    }
  }
}

// Contacts of a sphere (centre c, velocity v, radius r) with a smooth bumpy lattice in plane
// z_w: the normal force of each. Exposed for tests (they check each force lies along its n).
struct BumpyContact {
  Vec3 n;  // unit normal from the particle to the wall sphere
  double delta = 0.0;
  Vec3 force;  // on the particle
};
void bumpy_contacts(const BumpyLattice& lat, double z_w, Vec3 c, Vec3 v, double r,
                    const ContactParams& law, std::vector<BumpyContact>& out);

// What a lattice means for a particle of radius r (chute validate prints it).
struct HollowGeometry {
  double coverage = 0.0;       // fraction of the wall plane under the spheres' equators
  double rho = 0.0;            // distance from the deepest hollow's centre to its spheres' centres
  double rest_height = 0;      // centre height above the plane of the particle resting there
  double depth = 0.0;          // how far it sinks below a particle resting on top of one sphere
  bool reaches_plane = false;  // the hollow is wide enough for it to rest on the backing plane
};
HollowGeometry hollow_geometry(const BumpyLattice& lat, const Box& box, double r);

}  // namespace chutewave
