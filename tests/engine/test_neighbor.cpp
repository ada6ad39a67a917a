// Neighbour search against brute force (issue 2): the same contacting pairs on random packings
// at phi 0.2 and 0.6, completeness while the rebuild criterion says the list is valid.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <utility>

#include "common/errors.hpp"
#include "helpers.hpp"
#include "neighbor/neighbor_list.hpp"

namespace cw = chutewave;

namespace {

using PairSet = std::set<std::pair<int, int>>;

double min_image(double d, double l) { return d - l * std::nearbyint(d / l); }

// Random centres (overlaps allowed: we want many contacts) filling phi of the box.
std::vector<cw::testing::Sphere> random_spheres(const cw::Box& box, double phi, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<cw::testing::Sphere> s;
  double vol = 0.0;
  while (vol < phi * box.lx * box.ly * box.lz) {
    const double r = 0.001 * (0.9 + 0.2 * u(rng));
    s.push_back({u(rng) * box.lx, u(rng) * box.ly, r + u(rng) * (box.lz - 2 * r)});
    s.back().r = r;
    vol += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  return s;
}

cw::Particles random_packing(const cw::Box& box, double phi, unsigned seed) {
  return cw::testing::make_particles(random_spheres(box, phi, seed));
}

PairSet brute(const cw::Particles& p, const cw::Box& box, double extra) {
  PairSet out;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double dx = min_image(p.x[j] - p.x[i], box.lx), dy = min_image(p.y[j] - p.y[i], box.ly),
                   dz = p.z[j] - p.z[i];
      const double c = p.radius[i] + p.radius[j] + extra;
      if (dx * dx + dy * dy + dz * dz < c * c) out.insert({int(i), int(j)});
    }
  return out;
}

PairSet touching_in_list(const cw::NeighborList& nl, const cw::Particles& p, const cw::Box& box) {
  PairSet out;
  for (std::size_t i = 0; i + 1 < nl.row_start.size(); ++i)
    for (std::size_t q = nl.row_start[i]; q < nl.row_start[i + 1]; ++q) {
      const auto j = static_cast<std::size_t>(nl.partner[q]);
      const double dx = min_image(p.x[j] - p.x[i], box.lx), dy = min_image(p.y[j] - p.y[i], box.ly),
                   dz = p.z[j] - p.z[i];
      const double c = p.radius[i] + p.radius[j];
      if (dx * dx + dy * dy + dz * dz < c * c) out.insert({int(i), int(j)});
    }
  return out;
}

}  // namespace

class NeighborVsBrute : public ::testing::TestWithParam<double> {};

TEST_P(NeighborVsBrute, SameContactsAndSameListAsBruteForce) {
  const double phi = GetParam();
  const cw::Box box{0.02, 0.02, 0.02};
  cw::Particles p = random_packing(box, phi, 7);
  const double skin = 0.0004;
  cw::NeighborList nl(box, 0.0022, skin);
  nl.build(p);
  const PairSet want = brute(p, box, 0.0);
  ASSERT_GT(want.size(), p.size() / 4) << "test setup: too few contacts";
  EXPECT_EQ(touching_in_list(nl, p, box), want) << "phi = " << phi;
  // The whole list is exactly the brute-force set within r_i + r_j + skin, rows sorted.
  PairSet listed;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t q = nl.row_start[i]; q < nl.row_start[i + 1]; ++q) {
      listed.insert({int(i), nl.partner[q]});
      if (q > nl.row_start[i]) {
        EXPECT_LT(nl.partner[q - 1], nl.partner[q]);
      }
    }
  }
  EXPECT_EQ(listed, brute(p, box, skin));
  EXPECT_EQ(listed.size(), nl.size()) << "duplicate pairs in the list";

  // The whole packing falls far (as the chute's mean flow does) while each particle moves
  // relative to the mean by less than skin/2: no rebuild needed and no contact missed.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  const double fall = 0.37;  // m, many periods
  for (std::size_t i = 0; i < p.size(); ++i) {
    double d[3] = {g(rng), g(rng), g(rng)};
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const double s = 0.49 * skin * std::uniform_real_distribution<double>(0, 1)(rng) / len;
    const double dx = s * d[0], dy = s * d[1] - fall, dz = s * d[2];
    p.x[i] += dx;
    p.y[i] += dy;
    p.z[i] += dz;
    p.x[i] -= box.lx * std::floor(p.x[i] / box.lx);
    p.y[i] -= box.ly * std::floor(p.y[i] / box.ly);
    nl.disp_x[i] += dx;
    nl.disp_y[i] += dy;
    nl.disp_z[i] += dz;
  }
  EXPECT_FALSE(nl.needs_rebuild()) << "mean-flow displacement must not trigger a rebuild";
  EXPECT_EQ(touching_in_list(nl, p, box), brute(p, box, 0.0)) << "contact missed, phi = " << phi;
  // One particle moving a further 1.1 skin (so at least 0.61 skin off the mean) does.
  nl.disp_x[0] += 1.1 * skin;
  EXPECT_TRUE(nl.needs_rebuild());
}

INSTANTIATE_TEST_SUITE_P(SolidFractions, NeighborVsBrute, ::testing::Values(0.2, 0.6));

TEST(NeighborList, HistoryCarriedAcrossRebuildAndExported) {
  const cw::Box box{0.02, 0.02, 0.02};
  cw::Particles p = random_packing(box, 0.3, 11);
  cw::NeighborList nl(box, 0.0022, 0.0004);
  nl.build(p);
  // Mark every pair with a spring derived from its indices.
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t q = nl.row_start[i]; q < nl.row_start[i + 1]; ++q) {
      nl.xi_x[q] = 1e-9 * double(i);
      nl.xi_y[q] = 1e-9 * double(nl.partner[q]);
      nl.xi_z[q] = 1.0;
    }
  std::vector<cw::ContactHistoryEntry> h;
  nl.export_history(h);
  ASSERT_EQ(h.size(), nl.size());
  nl.build(p);  // same positions: same pairs, springs kept
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t q = nl.row_start[i]; q < nl.row_start[i + 1]; ++q) {
      ASSERT_EQ(nl.xi_x[q], 1e-9 * double(i));
      ASSERT_EQ(nl.xi_y[q], 1e-9 * double(nl.partner[q]));
    }
  cw::NeighborList fresh(box, 0.0022, 0.0004);
  fresh.build(p);
  fresh.import_history(h);
  EXPECT_EQ(fresh.xi_x, nl.xi_x);
  EXPECT_EQ(fresh.xi_y, nl.xi_y);
  h.push_back({0, 0, {1, 1, 1}});
  EXPECT_THROW(fresh.import_history(h), cw::InputError);
}

TEST(NeighborList, BoxNarrowerThanTwoCutoffsIsInputError) {
  EXPECT_THROW(cw::NeighborList(cw::Box{0.004, 0.05, 0.05}, 0.0022, 0.0004), cw::InputError);
}

// Stored in cell order, as the integrator stores them, the particles of a cell are built one
// after another and share one copy of their stencil's candidates (neighbor_list.cpp,
// search_rows). The list is still exactly brute force's: in a cube, and in the thin chute's
// box, whose three cells across x make every stencil wrap around the period.
TEST(NeighborList, CellOrderSharingStencilCandidatesListsExactlyTheBruteForcePairs) {
  const double skin = 0.0006, d_max = 0.0022;
  for (const cw::Box box : {cw::Box{0.02, 0.02, 0.02}, cw::Box{0.01, 0.02, 0.05}}) {
    const auto spheres = random_spheres(box, 0.5, 11);
    const cw::NeighborList probe(box, d_max, skin);
    const auto order = probe.spatial_order(cw::testing::make_particles(spheres));
    std::vector<cw::testing::Sphere> sorted;
    for (const std::int32_t k : order) sorted.push_back(spheres[static_cast<std::size_t>(k)]);
    const cw::Particles p = cw::testing::make_particles(sorted);
    const double cell = d_max + skin;
    const double cells =
        std::floor(box.lx / cell) * std::floor(box.ly / cell) * std::floor(box.lz / cell);
    ASSERT_GT(static_cast<double>(p.size()), 2.0 * cells)
        << "test setup: cells must hold several particles to share their candidates";
    cw::NeighborList nl(box, d_max, skin);
    nl.build(p);
    PairSet listed;
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t q = nl.row_start[i]; q < nl.row_start[i + 1]; ++q) {
        listed.insert({int(i), nl.partner[q]});
        if (q > nl.row_start[i]) {
          EXPECT_LT(nl.partner[q - 1], nl.partner[q]);
        }
      }
    EXPECT_EQ(listed, brute(p, box, skin)) << "box " << box.lx << " x " << box.ly;
    EXPECT_EQ(listed.size(), nl.size()) << "duplicate pairs in the list";
  }
}
