// The engine's one cell grid (neighbor/cell_grid.hpp), shared by the neighbour list, the packing
// and the random wall layer: cell counts and widths, binning, the counting sort's order, the
// distinct-cell stencil and around().
#include <gtest/gtest.h>

#include <vector>

#include "neighbor/cell_grid.hpp"

namespace cw = chutewave;

TEST(CellGrid, CountsAndWidthsFromTheBoxAndTheSmallestWidth) {
  // 10 / 3 = 3.33: three cells 3.333 wide in x; 4 / 3: one in y, raised to min_xy = 3 there.
  const cw::CellGrid g(10.0, 4.0, 1.0, 7.0, 3.0, 3);
  EXPECT_EQ(g.nx, 3);
  EXPECT_EQ(g.ny, 3);
  EXPECT_EQ(g.nz, 2);  // (7 - 1) / 3
  EXPECT_DOUBLE_EQ(g.wx, 10.0 / 3.0);
  EXPECT_DOUBLE_EQ(g.wy, 4.0 / 3.0);
  EXPECT_DOUBLE_EQ(g.wz, 3.0);
  EXPECT_EQ(g.cells(), 18);
  // A plane: one layer in z.
  const cw::CellGrid plane(10.0, 4.0, 0.0, 0.0, 3.0);
  EXPECT_EQ(plane.nx, 3);
  EXPECT_EQ(plane.ny, 1);
  EXPECT_EQ(plane.nz, 1);
}

TEST(CellGrid, BinsByDivisionClampedToTheGrid) {
  const cw::CellGrid g(10.0, 10.0, 2.0, 12.0, 2.5);  // 4 x 4 x 4 cells, 2.5 wide
  EXPECT_EQ(g.cx(0.0), 0);
  EXPECT_EQ(g.cx(2.4999), 0);
  EXPECT_EQ(g.cx(2.5), 1);
  EXPECT_EQ(g.cx(9.999), 3);
  EXPECT_EQ(g.cx(10.0), 3);  // clamped
  EXPECT_EQ(g.cz(2.0), 0);   // from z_lo
  EXPECT_EQ(g.cz(4.6), 1);
  EXPECT_EQ(g.cz(1.0), 0);    // below the grid: clamped
  EXPECT_EQ(g.cz(100.0), 3);  // above
  EXPECT_EQ(g.index(1, 2, 3), (3 * 4 + 2) * 4 + 1);
}

TEST(CellGrid, FillIsACountingSortAscendingWithinACell) {
  cw::CellGrid g(4.0, 4.0, 0.0, 4.0, 2.0);  // 2 x 2 x 2
  // Items 0..4: 0, 2 and 4 in cell (1, 0, 0); 1 in (0, 1, 1); 3 in (0, 0, 0).
  const std::vector<double> x{3.0, 1.0, 2.5, 0.5, 3.9}, y{1.0, 3.0, 0.2, 0.5, 1.9},
      z{0.5, 3.0, 1.0, 1.5, 0.0};
  g.fill(x.data(), y.data(), z.data(), x.size());
  EXPECT_EQ(g.cell_of, (std::vector<int>{1, 6, 1, 0, 1}));
  EXPECT_EQ(g.start, (std::vector<std::size_t>{0, 1, 4, 4, 4, 4, 4, 5, 5}));
  EXPECT_EQ(g.items, (std::vector<std::int32_t>{3, 0, 2, 4, 1}));
  // Without z: all in the one layer of a plane.
  cw::CellGrid plane(4.0, 4.0, 0.0, 0.0, 2.0);
  plane.fill(x.data(), y.data(), nullptr, x.size());
  EXPECT_EQ(plane.cell_of, (std::vector<int>{1, 2, 1, 0, 1}));
  EXPECT_EQ(plane.items, (std::vector<std::int32_t>{3, 0, 2, 4, 1}));
}

TEST(CellGrid, StencilVisitsEachDistinctCellOnce) {
  int out[3];
  ASSERT_EQ(cw::CellGrid::stencil(0, 5, true, out), 3);  // periodic: wraps to the last cell
  EXPECT_EQ(out[0], 4);
  EXPECT_EQ(out[1], 0);
  EXPECT_EQ(out[2], 1);
  ASSERT_EQ(cw::CellGrid::stencil(0, 5, false, out), 2);  // bounded: nothing below 0
  EXPECT_EQ(out[0], 0);
  EXPECT_EQ(out[1], 1);
  ASSERT_EQ(cw::CellGrid::stencil(1, 2, true, out), 2);  // two cells: c - 1 and c + 1 coincide
  EXPECT_EQ(out[0], 0);
  EXPECT_EQ(out[1], 1);
  ASSERT_EQ(cw::CellGrid::stencil(0, 1, true, out), 1);
  EXPECT_EQ(out[0], 0);
}

TEST(CellGrid, AroundVisitsTheNeighbourCellsInStencilOrder) {
  cw::CellGrid g(3.0, 3.0, 0.0, 2.0, 1.0);  // 3 x 3 x 2, one item per cell at its centre
  std::vector<double> x, y, z;
  for (int iz = 0; iz < 2; ++iz)
    for (int iy = 0; iy < 3; ++iy)
      for (int ix = 0; ix < 3; ++ix) {
        x.push_back(ix + 0.5);
        y.push_back(iy + 0.5);
        z.push_back(iz + 0.5);
      }
  g.fill(x.data(), y.data(), z.data(), x.size());
  std::vector<std::int32_t> seen;
  g.around(0, 0, 1, [&](std::int32_t j) { seen.push_back(j); });
  // z: 0, 1 (no 2); y: 2, 0, 1; x: 2, 0, 1. Item = cell index here.
  const std::vector<std::int32_t> expected{8,  6,  7,  2,  0, 1,  5,  3,  4,
                                           17, 15, 16, 11, 9, 10, 14, 12, 13};
  EXPECT_EQ(seen, expected);
}
