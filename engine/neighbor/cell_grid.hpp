#pragma once
// The engine's one cell grid: the neighbour list (neighbor_list.hpp), the random packing
// (setup/packing.cpp) and the random wall layer (walls/random_layer.hpp) bin their spheres in it.
//
// Cells over [0, lx) x [0, ly) x [z_lo, z_hi], periodic in x and y. A position's cell is
// (v - origin) / width, truncated and clamped to the grid, so every user bins the same position
// into the same cell. fill() is a counting sort: the items of a cell in ascending index, cells in
// index order (z, then y, then x), so a grid's order is a function of the positions alone.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace chutewave {

struct CellGrid {
  int nx = 1, ny = 1, nz = 1;
  double wx = 0.0, wy = 0.0, wz = 0.0;  // cell widths, m
  double z0 = 0.0;                      // the grid's lowest z
  // After fill(): the items of cell c are items[start[c]] .. items[start[c + 1] - 1].
  std::vector<std::size_t> start;
  std::vector<std::int32_t> items;
  std::vector<int> cell_of;  // each item's cell

  CellGrid() = default;
  // Cells at least `cell` wide (as many as fit), at least min_xy across x and y and one in z.
  // z_hi == z_lo: a plane (one cell in z; fill() without z).
  CellGrid(double lx, double ly, double z_lo, double z_hi, double cell, int min_xy = 1) {
    reshape(lx, ly, z_lo, z_hi, cell, min_xy);
  }
  // The same with the grid's storage kept (a rebuild with a new skin allocates nothing).
  void reshape(double lx, double ly, double z_lo, double z_hi, double cell, int min_xy = 1);

  int cx(double x) const { return std::clamp(static_cast<int>(x / wx), 0, nx - 1); }
  int cy(double y) const { return std::clamp(static_cast<int>(y / wy), 0, ny - 1); }
  int cz(double z) const { return std::clamp(static_cast<int>((z - z0) / wz), 0, nz - 1); }
  int index(int ix, int iy, int iz) const { return (iz * ny + iy) * nx + ix; }
  int cells() const { return nx * ny * nz; }
  // The same cells, empty.
  CellGrid geometry() const;

  // Bins items 0..n-1 at (x[i], y[i], z[i]); z == nullptr: all in the plane's one layer.
  void fill(const double* x, const double* y, const double* z, std::size_t n);

  // Distinct cell indices of c-1, c, c+1 along a direction with n cells (periodic or not), in
  // that order: with fewer than three cells the stencil would otherwise visit a cell twice.
  static int stencil(int c, int n, bool periodic, int out[3]) {
    int m = 0;
    for (int o = -1; o <= 1; ++o) {
      int k = c + o;
      if (periodic) {
        k += k < 0 ? n : 0;  // no division: this runs for every particle of every build
        k -= k >= n ? n : 0;
      } else if (k < 0 || k >= n) {
        continue;
      }
      bool seen = false;
      for (int q = 0; q < m; ++q) seen = seen || out[q] == k;
      if (!seen) out[m++] = k;
    }
    return m;
  }

  // Calls f(j) for every item j in the distinct cells around cell (ix, iy, iz) (periodic in x
  // and y, bounded in z): cells in z, y, x order of the stencil, items ascending in each.
  template <class F>
  void around(int ix, int iy, int iz, F&& f) const {
    int sx[3], sy[3], sz[3];
    const int mx = stencil(ix, nx, true, sx), my = stencil(iy, ny, true, sy),
              mz = stencil(iz, nz, false, sz);
    for (int a = 0; a < mz; ++a)
      for (int b = 0; b < my; ++b)
        for (int k = 0; k < mx; ++k) {
          const auto c = static_cast<std::size_t>(index(sx[k], sy[b], sz[a]));
          for (std::size_t q = start[c]; q < start[c + 1]; ++q) f(items[q]);
        }
  }
};

}  // namespace chutewave
