#include "walls/bumpy_wall.hpp"

#include <algorithm>
#include <numbers>
#include <sstream>

#include "common/errors.hpp"
#include "contact/contact_law.hpp"

namespace chutewave {

namespace {

// How many lattice periods of length L/n fit a length L for a spacing of L/q (q = L / spacing).
// The factors 1 +- 1e-12 keep a commensurate q from rounding the wrong way.
int fit_count(double q, LatticeFit fit) {
  const int stretched = static_cast<int>(std::floor(q * (1.0 + 1e-12)));
  const int compressed = static_cast<int>(std::ceil(q * (1.0 - 1e-12)));
  switch (fit) {
    case LatticeFit::stretch:
      return stretched;
    case LatticeFit::compress:
      return compressed;
    case LatticeFit::nearest:
      // The count whose spacing differs from the one asked by the smaller factor (ties: stretch).
      if (stretched < 1) return compressed;
      return q / stretched <= compressed / q ? stretched : compressed;
  }
  return stretched;
}

}  // namespace

BumpyLattice make_bumpy_lattice(const Box& box, const BumpySpec& spec, const std::string& key) {
  BumpyLattice lat;
  lat.kind = spec.lattice;
  if (spec.lattice == WallLattice::random) {
    lat.layer = std::make_shared<const RandomLayer>(
        make_random_layer(box.lx, box.ly, spec.diameter, spec.polydispersity, spec.target_coverage,
                          spec.seed, key.substr(0, key.rfind('.')) + ".target_coverage"));
    lat.radius = lat.layer->r_max;
    return lat;
  }
  lat.radius = 0.5 * spec.diameter;
  const bool hex = spec.lattice == WallLattice::hex;
  lat.rows_y = hex && spec.rows == LatticeRows::y;
  // Lengths along the rows and across them.
  const double lu = lat.rows_y ? box.ly : box.lx, lv = lat.rows_y ? box.lx : box.ly;
  const double row = hex ? spec.spacing * std::sqrt(3.0) / 2.0 : spec.spacing;
  lat.nx = fit_count(lu / spec.spacing, spec.fit);
  lat.ny = hex ? 2 * fit_count(lv / (2.0 * row), spec.fit) : fit_count(lv / row, spec.fit);
  if (lat.nx < 2 || lat.ny < 2 || spec.spacing <= 0.0) {
    std::ostringstream m;
    m << key << " = " << spec.spacing << ": a " << to_string(spec.lattice)
      << " wall lattice needs at least 2 spheres per row and 2 rows in the box (" << box.lx << " x "
      << box.ly << " m), so the spacing must be in (0, "
      << std::min(lu / 2.0, hex ? lv / std::sqrt(3.0) : lv / 2.0) << "]";
    throw InputError(m.str(), key);
  }
  lat.ax = lu / lat.nx;
  lat.ay = lv / lat.ny;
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

namespace {

// Random layers (and overlapping lattices): the layer sampled on a grid of spacing d_w/40 for
// the union coverage, and the height h(x, y) at which a particle of radius r, held upright
// above (x, y), rests on the spheres or the backing plane; its strict local minima are the
// hollows.
void sampled_geometry(const BumpyLattice& lat, const Box& box, double r, double d_w,
                      HollowGeometry& h) {
  const int nx = std::max(8, static_cast<int>(std::ceil(40.0 * box.lx / d_w)));
  const int ny = std::max(8, static_cast<int>(std::ceil(40.0 * box.ly / d_w)));
  const double hx = box.lx / nx, hy = box.ly / ny;
  std::vector<double> height(static_cast<std::size_t>(nx * ny));
  long covered = 0, plane = 0;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const Vec3 c{(i + 0.5) * hx, (j + 0.5) * hy, 0.0};
      bool under = false;
      double rest = r;  // on the backing plane
      // Every sphere whose centre is within r + r_w in the plane: z = 0 makes dz = 0, so the
      // contacts of a particle centred in the plane are exactly those.
      for_each_bump(lat, 0.0, c, r, [&](Vec3 n, double delta, int id) {
        const double rw = lat.sphere(id)[2];
        const double rho = (r + rw - delta) * std::hypot(n.x, n.y);
        if (rho < rw) under = true;
        rest = std::max(rest, std::sqrt((r + rw) * (r + rw) - rho * rho));
      });
      covered += under ? 1 : 0;
      plane += rest == r ? 1 : 0;
      height[static_cast<std::size_t>(j * nx + i)] = rest;
    }
  }
  h.coverage = static_cast<double>(covered) / (nx * ny);
  h.plane_share = static_cast<double>(plane) / (nx * ny);
  if (!lat.layer) return;  // a lattice's hollows have their closed form
  double mean_r = 0.0;
  for (const double rw : lat.layer->r) mean_r += rw;
  mean_r /= lat.layer->spheres();
  const double top = r + mean_r;
  h.hollows = 0;
  h.depth_min = top;
  h.depth_max = h.depth_mean = 0.0;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const double v = height[static_cast<std::size_t>(j * nx + i)];
      bool minimum = v > r;  // a hollow reaching the plane is a plateau, counted in plane_share
      for (int oy = -1; oy <= 1 && minimum; ++oy) {
        for (int ox = -1; ox <= 1 && minimum; ++ox) {
          if (ox == 0 && oy == 0) continue;
          const int ii = (i + ox + nx) % nx, jj = (j + oy + ny) % ny;
          minimum = v < height[static_cast<std::size_t>(jj * nx + ii)];
        }
      }
      // A strict minimum of the 8 neighbours on a crease between two spheres can be an artefact
      // of the grid: a hollow is also the lowest point within d_w/5 (neighbouring hollows of a
      // dense layer lie about d_w/sqrt(3) apart).
      const int w = 8;
      for (int oy = -w; oy <= w && minimum; ++oy) {
        for (int ox = -w; ox <= w && minimum; ++ox) {
          if (ox == 0 && oy == 0) continue;
          const int ii = ((i + ox) % nx + nx) % nx, jj = ((j + oy) % ny + ny) % ny;
          minimum = v < height[static_cast<std::size_t>(jj * nx + ii)];
        }
      }
      if (!minimum) continue;
      ++h.hollows;
      h.depth_mean += top - v;
      h.depth_min = std::min(h.depth_min, top - v);
      h.depth_max = std::max(h.depth_max, top - v);
    }
  }
  if (h.plane_share > 0.0) h.depth_max = std::max(h.depth_max, top - r);
  if (h.hollows > 0) h.depth_mean /= h.hollows;
  h.depth = h.depth_max;
  h.rest_height = top - h.depth_max;
  h.reaches_plane = h.plane_share > 0.0;
}

}  // namespace

HollowGeometry hollow_geometry(const BumpyLattice& lat, const Box& box, double r) {
  HollowGeometry h;
  if (lat.layer) {
    const std::vector<double> nn = nearest_neighbour_distances(*lat.layer);
    h.nn_min = *std::min_element(nn.begin(), nn.end());
    h.nn_max = *std::max_element(nn.begin(), nn.end());
    for (const double v : nn) h.nn_mean += v / static_cast<double>(nn.size());
    double mean_r = 0.0;
    for (const double rw : lat.layer->r) mean_r += rw / lat.layer->spheres();
    sampled_geometry(lat, box, r, 2.0 * mean_r, h);
    return h;
  }
  h.coverage = lat.spheres() * std::numbers::pi * lat.radius * lat.radius / (box.lx * box.ly);
  h.nn_min = h.nn_max = h.nn_mean = lat.kind == WallLattice::hex
                                        ? std::min(lat.ax, std::hypot(0.5 * lat.ax, lat.ay))
                                        : std::min(lat.ax, lat.ay);
  // Overlapping neighbours (a compressed lattice): the union of the equators, sampled.
  if (h.nn_min < 2.0 * lat.radius) {
    HollowGeometry s;
    sampled_geometry(lat, box, r, 2.0 * lat.radius, s);
    h.coverage = s.coverage;
  }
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
  h.depth_mean = h.depth_min = h.depth_max = h.depth;
  return h;
}

}  // namespace chutewave
