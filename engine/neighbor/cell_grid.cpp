#include "neighbor/cell_grid.hpp"

#include <cmath>
#include <numeric>

namespace chutewave {

void CellGrid::reshape(double lx, double ly, double z_lo, double z_hi, double cell, int min_xy) {
  nx = std::max(min_xy, static_cast<int>(std::floor(lx / cell)));
  ny = std::max(min_xy, static_cast<int>(std::floor(ly / cell)));
  nz = std::max(1, static_cast<int>(std::floor((z_hi - z_lo) / cell)));
  wx = lx / nx;
  wy = ly / ny;
  wz = (z_hi - z_lo) / nz;
  z0 = z_lo;
}

CellGrid CellGrid::geometry() const {
  CellGrid g;
  g.nx = nx, g.ny = ny, g.nz = nz;
  g.wx = wx, g.wy = wy, g.wz = wz;
  g.z0 = z0;
  return g;
}

void CellGrid::fill(const double* x, const double* y, const double* z, std::size_t n) {
  cell_of.resize(n);
  for (std::size_t i = 0; i < n; ++i) cell_of[i] = index(cx(x[i]), cy(y[i]), z ? cz(z[i]) : 0);
  start.assign(static_cast<std::size_t>(cells()) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++start[static_cast<std::size_t>(cell_of[i]) + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  items.resize(n);
  std::vector<std::size_t> next(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    items[next[static_cast<std::size_t>(cell_of[i])]++] = static_cast<std::int32_t>(i);
}

}  // namespace chutewave
