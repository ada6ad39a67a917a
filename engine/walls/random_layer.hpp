#pragma once
// A disordered bumpy wall (issue 22): a monolayer of fixed spheres, diameters uniform in
// [d_w(1-p), d_w(1+p)], centres in the wall plane, periodic in x and y, packed to a target
// area fraction by random insertion and soft 2D overlap relaxation while the radii grow
// (a Lubachevsky-Stillinger-like compression with FIRE; see docs/walls.md).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "neighbor/cell_grid.hpp"

namespace chutewave {

struct RandomLayer {
  double lx = 0.0, ly = 0.0;    // periodic box, m
  std::vector<double> x, y, r;  // sphere centres (in [0, lx) x [0, ly)) and radii, by cell
  // Lookup cells over the box (each at least 2 r_max wide, one layer in z): the spheres of
  // cell (ix, iy) are grid.start[iy nx + ix] .. next, and a sphere's id is its grid position.
  CellGrid grid;
  double r_max = 0.0;    // largest sphere radius
  double min_gap = 0.0;  // smallest surface gap between two spheres, m (> 0)
  int spheres() const { return static_cast<int>(x.size()); }
};

// Draws diameters from `seed` until their equators cover `coverage` of lx ly (the last one
// crosses it), places them at random and relaxes. Deterministic for a seed (one thread, fixed
// order). No two spheres overlap (checked: NumericalError otherwise). Throws InputError naming
// `key` (e.g. "walls.hi.target_coverage") when the layer jams before it reaches the coverage.
RandomLayer make_random_layer(double lx, double ly, double d_w, double polydispersity,
                              double coverage, std::uint64_t seed, const std::string& key);

// Smallest surface gap |x_i - x_j| - r_i - r_j over pairs and periodic images, m.
double smallest_gap(const RandomLayer& layer);

// Nearest-neighbour centre distances of a layer, one per sphere (periodic images included).
std::vector<double> nearest_neighbour_distances(const RandomLayer& layer);

// A layer's spheres in a periodic neighbourhood of (cx, cy): calls f(j, dx, dy) for each
// sphere j and image with |dx|, |dy| < reach (dx, dy from the point to the sphere's centre).
// Each (sphere, image) pair is visited once; the order is fixed.
template <class F>
void for_each_layer_sphere(const RandomLayer& L, double cx, double cy, double reach, F&& f) {
  const auto floor_div = [](long a, long n) { return a >= 0 ? a / n : -((-a + n - 1) / n); };
  const CellGrid& g = L.grid;
  const long iy0 = static_cast<long>(std::floor((cy - reach) / g.wy));
  const long iy1 = static_cast<long>(std::floor((cy + reach) / g.wy));
  const long ix0 = static_cast<long>(std::floor((cx - reach) / g.wx));
  const long ix1 = static_cast<long>(std::floor((cx + reach) / g.wx));
  for (long iy = iy0; iy <= iy1; ++iy) {
    const long qy = floor_div(iy, g.ny);
    const long cyi = iy - qy * g.ny;
    const double sy = static_cast<double>(qy) * L.ly;
    for (long ix = ix0; ix <= ix1; ++ix) {
      const long qx = floor_div(ix, g.nx);
      const long cxi = ix - qx * g.nx;
      const double sx = static_cast<double>(qx) * L.lx;
      const auto cell = static_cast<std::size_t>(cyi * g.nx + cxi);
      for (std::size_t u = g.start[cell]; u < g.start[cell + 1]; ++u) {
        const int j = static_cast<int>(u);
        const double dx = L.x[u] + sx - cx, dy = L.y[u] + sy - cy;
        if (std::abs(dx) < reach && std::abs(dy) < reach) f(j, dx, dy);
      }
    }
  }
}

}  // namespace chutewave
