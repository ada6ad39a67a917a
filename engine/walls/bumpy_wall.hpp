#pragma once
// A bumpy wall (docs/design.md §2, table 2; issues 17, 22): fixed spheres of diameter d_w whose
// centres lie in the wall plane, on a hexagonal or square lattice of spacing a made periodic in the
// box (stretched by the least amount, or compressed, or whichever is nearer), or a disordered dense
// layer (walls/random_layer.hpp), over a backing plane at the centres' plane (the plate the
// spheres are glued to; out of reach unless a hollow is wider than a particle).
// Friction 0 (bumpy-smooth): normal force only. Friction mu_w > 0 (bumpy-rough): the full
// tangential law at each wall sphere, one spring per (particle, wall sphere).
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "contact/vec3.hpp"
#include "walls/random_layer.hpp"

namespace chutewave {

// Layer of wall spheres. A lattice has rows along u (spacing ax), row k at v = k ay, where
// (u, v) = (x, y), or (y, x) for a hex lattice with rows along y (rows_y):
//  hex:    odd rows shifted by ax/2; with fit stretch nx = floor(l_u / a), ny = the largest even
//          number <= l_v / (a sqrt(3)/2), so ax >= a and ay >= a sqrt(3)/2 (ny even: the shift
//          repeats); compress takes the smallest counts >= those quotients (ax <= a, neighbours
//          may overlap), nearest whichever of the two changes each spacing by the smaller factor.
//  square: no shift; nx, ny from l_x / a and l_y / a the same way.
//  random: `layer` holds the spheres (radius = the largest; nx = ny = 0).
struct BumpyLattice {
  int nx = 0, ny = 0;
  double ax = 0.0, ay = 0.0;  // m, in the lattice's own frame (u, v)
  double radius = 0.0;        // d_w / 2 (random: the largest radius)
  WallLattice kind = WallLattice::hex;
  bool rows_y = false;
  std::shared_ptr<const RandomLayer> layer;
  double row_shift(long k) const { return kind == WallLattice::hex && (k & 1L) ? 0.5 : 0.0; }
  int spheres() const { return layer ? layer->spheres() : nx * ny; }
  // Centre x, y and radius of sphere `id` (0 .. spheres() - 1; lattice id = k nx + m).
  std::array<double, 3> sphere(int id) const {
    if (layer) {
      const auto j = static_cast<std::size_t>(id);
      return {layer->x[j], layer->y[j], layer->r[j]};
    }
    const int k = id / nx, m = id % nx;
    const double u = (static_cast<double>(m) + row_shift(k)) * ax;
    const double v = static_cast<double>(k) * ay;
    return rows_y ? std::array<double, 3>{v, u, radius} : std::array<double, 3>{u, v, radius};
  }
};
// Throws InputError naming `key` (e.g. "walls.hi.spacing") when fewer than 2 spheres fit a
// row or fewer than 2 rows fit the box, or (random) the layer cannot be packed.
BumpyLattice make_bumpy_lattice(const Box& box, const BumpySpec& spec,
                                const std::string& key = "bumpy.spacing");

namespace detail {
// The lattice in its own frame: calls f(du, dv, dz, dist, delta, id) for each wall sphere that
// overlaps the sphere (centre (cu, cv, cz), radius r). Unwrapped row and column indices make the
// separation direct (no minimum image); only the row shift comes from the index's parity, and
// ny is even for hex lattices.
template <class F>
void lattice_bumps(const BumpyLattice& lat, double z_w, double cu, double cv, double cz, double r,
                   F&& f) {
  const double reach = r + lat.radius;
  const double dz = z_w - cz;
  if (std::abs(dz) >= reach) return;
  const long k0 = static_cast<long>(std::ceil((cv - reach) / lat.ay));
  const long k1 = static_cast<long>(std::floor((cv + reach) / lat.ay));
  for (long k = k0; k <= k1; ++k) {
    const double dv = static_cast<double>(k) * lat.ay - cv;
    const double off = lat.row_shift(k);
    const long m0 = static_cast<long>(std::ceil((cu - reach) / lat.ax - off));
    const long m1 = static_cast<long>(std::floor((cu + reach) / lat.ax - off));
    for (long m = m0; m <= m1; ++m) {
      const double du = (static_cast<double>(m) + off) * lat.ax - cu;
      const double dist2 = du * du + dv * dv + dz * dz;
      if (dist2 >= reach * reach) continue;
      const double dist = std::sqrt(dist2);
      const long kk = ((k % lat.ny) + lat.ny) % lat.ny, mm = ((m % lat.nx) + lat.nx) % lat.nx;
      f(du, dv, dz, dist, reach - dist, static_cast<int>(kk * lat.nx + mm));
    }
  }
}
}  // namespace detail

// Calls visit(n, delta, id) for every wall sphere of the layer in plane z_w that overlaps the
// sphere (centre c, radius r); n is the unit normal from c to the wall sphere, id the wall
// sphere's index in the periodic layer (0 .. spheres() - 1). Each periodic image is its own
// contact.
template <class Visit>
void for_each_bump(const BumpyLattice& lat, double z_w, Vec3 c, double r, Visit&& visit) {
  if (lat.layer) {
    const RandomLayer& L = *lat.layer;
    const double dz = z_w - c.z;
    if (std::abs(dz) >= r + L.r_max) return;
    for_each_layer_sphere(L, c.x, c.y, r + L.r_max, [&](int j, double dx, double dy) {
      const double reach = r + L.r[static_cast<std::size_t>(j)];
      const double dist2 = dx * dx + dy * dy + dz * dz;
      if (dist2 >= reach * reach) return;
      const double dist = std::sqrt(dist2);
      visit(Vec3{dx / dist, dy / dist, dz / dist}, reach - dist, j);
    });
  } else if (lat.rows_y) {
    detail::lattice_bumps(lat, z_w, c.y, c.x, c.z, r,
                          [&](double du, double dv, double dz, double dist, double delta, int id) {
                            visit(Vec3{dv / dist, du / dist, dz / dist}, delta, id);
                          });
  } else {
    detail::lattice_bumps(lat, z_w, c.x, c.y, c.z, r,
                          [&](double du, double dv, double dz, double dist, double delta, int id) {
                            visit(Vec3{du / dist, dv / dist, dz / dist}, delta, id);
                          });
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

// What a layer means for a particle of radius r (chute validate prints it).
struct HollowGeometry {
  double coverage = 0.0;       // fraction of the wall plane under the spheres' equators (union)
  double rho = 0.0;            // distance from the deepest hollow's centre to its spheres' centres
  double rest_height = 0;      // centre height above the plane of the particle resting there
  double depth = 0.0;          // how far it sinks below a particle resting on top of one sphere
  bool reaches_plane = false;  // the hollow is wide enough for it to rest on the backing plane
  // Nearest-neighbour centre distances (a lattice: all the same), m.
  double nn_mean = 0.0, nn_min = 0.0, nn_max = 0.0;
  // Random layers: statistics over the hollows (the local minima of the height at which a
  // particle held upright rests, sampled every d_w/40, each the lowest point within d_w/5), depth
  // measured from a particle on top of a sphere of the mean radius; the share of the plane where it
  // reaches the backing plane.
  int hollows = 1;
  double depth_mean = 0.0, depth_min = 0.0, depth_max = 0.0;
  double plane_share = 0.0;
};
HollowGeometry hollow_geometry(const BumpyLattice& lat, const Box& box, double r);

}  // namespace chutewave
