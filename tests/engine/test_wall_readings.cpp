// Readings of the paper's bumpy wall (issue 22): the disordered layer (lattice: random), hex rows
// along y, and lattices compressed to fit the box; their keys and messages.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "config/load.hpp"
#include "helpers.hpp"
#include "integrator/simulation.hpp"
#include "walls/walls.hpp"

namespace cw = chutewave;
using cw::testing::Sphere;

namespace {

constexpr double r = 0.001, g = 9.81;

cw::BumpySpec random_spec(unsigned long long seed, double p = 0.1, double cov = 0.82) {
  cw::BumpySpec s;
  s.diameter = 0.002;
  s.lattice = cw::WallLattice::random;
  s.polydispersity = p;
  s.target_coverage = cov;
  s.seed = seed;
  return s;
}

std::string error_of(const std::string& yaml) {
  try {
    cw::Config c = cw::parse_config(yaml, "run.yaml");
    cw::WallSet ws(c, 1);  // the lattice's own checks run when the walls are built
  } catch (const cw::InputError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_MENTIONS(msg, part) \
  EXPECT_NE((msg).find(part), std::string::npos) << "should name '" << (part) << "': " << (msg)

const std::string base = "particles: {phi: 0.3}\nbox: {lx: 0.01, ly: 0.02, lz: 0.02}\n";

}  // namespace

TEST(RandomWallLayer, NoTwoSpheresCloserThanTouchingAndTheCoverageIsReached) {
  const cw::Box box{0.01, 0.02, 0.02};
  for (const auto& [bx, by, seed] : {std::tuple{0.01, 0.02, 1ULL}, std::tuple{0.01, 0.02, 7ULL},
                                     std::tuple{0.03, 0.025, 3ULL}}) {
    const cw::Box b{bx, by, 0.02};
    const cw::BumpySpec spec = random_spec(seed);
    const cw::BumpyLattice lat = cw::make_bumpy_lattice(b, spec);
    const cw::RandomLayer& L = *lat.layer;
    // Every pair by brute force with the minimum image (independent of the layer's cells).
    double min_gap = 1.0, area = 0.0;
    for (int i = 0; i < L.spheres(); ++i) {
      const auto u = static_cast<std::size_t>(i);
      area += std::numbers::pi * L.r[u] * L.r[u];
      EXPECT_GE(L.r[u], 0.0009 * (1 - 1e-12));
      EXPECT_LE(L.r[u], 0.0011 * (1 + 1e-12));
      for (int j = i + 1; j < L.spheres(); ++j) {
        const auto v = static_cast<std::size_t>(j);
        double dx = L.x[v] - L.x[u], dy = L.y[v] - L.y[u];
        dx -= bx * std::round(dx / bx);
        dy -= by * std::round(dy / by);
        min_gap = std::min(min_gap, std::hypot(dx, dy) - L.r[u] - L.r[v]);
      }
    }
    EXPECT_GT(min_gap, 0.0) << "wall spheres overlap";
    EXPECT_NEAR(min_gap, L.min_gap, 1e-15);
    // Within half a sphere of the target, and at least 0.80 of the plane.
    const double cov = area / (bx * by);
    const double half_sphere = 0.5 * std::numbers::pi * 0.0011 * 0.0011 / (bx * by);
    EXPECT_NEAR(cov, 0.82, half_sphere + 1e-12);
    EXPECT_GE(cov, 0.80);
    // Neighbours nearly touch: the mean gap to the nearest neighbour is under 3 % of d_w.
    const cw::HollowGeometry h = cw::hollow_geometry(lat, b, r);
    EXPECT_LT(h.nn_mean, 1.03 * 0.002);
    EXPECT_GE(h.nn_min, 0.0018);
    EXPECT_NEAR(h.coverage, cov, 0.01) << "sampled union against the sum of the equators";
    EXPECT_GT(h.hollows, L.spheres()) << "a dense layer has about two hollows per sphere";
    EXPECT_LT(h.hollows, 3 * L.spheres());
    EXPECT_GT(h.depth_min, 0.0);
    EXPECT_LE(h.depth_min, h.depth_mean);
    EXPECT_LE(h.depth_mean, h.depth_max);
    (void)box;
  }
}

TEST(RandomWallLayer, IsPeriodicAcrossTheBox) {
  const cw::Box box{0.01, 0.02, 0.02};
  const cw::BumpyLattice lat = cw::make_bumpy_lattice(box, random_spec(5));
  int seen = 0;
  for (const auto& [x, y] : {std::pair{0.0003, 0.0002}, std::pair{0.0099, 0.0197},
                             std::pair{0.005, 0.011}, std::pair{0.0001, 0.0151}}) {
    std::vector<std::pair<int, double>> a, b;
    cw::for_each_bump(lat, 0.0, cw::Vec3{x, y, 0.0012}, r,
                      [&](cw::Vec3, double d, int id) { a.emplace_back(id, d); });
    cw::for_each_bump(lat, 0.0, cw::Vec3{x + box.lx, y - 2 * box.ly, 0.0012}, r,
                      [&](cw::Vec3, double d, int id) { b.emplace_back(id, d); });
    ASSERT_EQ(a.size(), b.size()) << x << ", " << y;
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k].first, b[k].first);
      EXPECT_NEAR(a[k].second, b[k].second, 1e-15);
    }
    seen += static_cast<int>(a.size());
  }
  EXPECT_GT(seen, 4) << "test setup: the points should touch wall spheres";
  // Spheres near an edge are found from across it: a point at x = 0 sees the spheres within
  // reach just below x = lx.
  const cw::RandomLayer& L = *lat.layer;
  int near_edge = 0;
  for (int j = 0; j < L.spheres(); ++j) {
    const auto u = static_cast<std::size_t>(j);
    if (L.x[u] < box.lx - 0.0015) continue;
    bool found = false;
    cw::for_each_bump(lat, 0.0, cw::Vec3{0.0, L.y[u], 0.0005}, r,
                      [&](cw::Vec3 n, double, int id) { found = found || (id == j && n.x < 0.0); });
    EXPECT_TRUE(found) << "sphere " << j << " at x = " << L.x[u] << " across the edge";
    ++near_edge;
  }
  EXPECT_GT(near_edge, 0);
}

TEST(RandomWallLayer, IsDeterministicForASeedAndDiffersBetweenSeedsAndSides) {
  const cw::Box box{0.01, 0.02, 0.02};
  const cw::RandomLayer a = *cw::make_bumpy_lattice(box, random_spec(11)).layer;
  const cw::RandomLayer b = *cw::make_bumpy_lattice(box, random_spec(11)).layer;
  const cw::RandomLayer c = *cw::make_bumpy_lattice(box, random_spec(12)).layer;
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.r, b.r);
  EXPECT_NE(a.x, c.x);
  // Through the config: the run's seed by default, a wall seed when given, lo and hi differ.
  cw::Config cfg = cw::parse_config(
      base +
          "seed: 4\nwalls: {lo: {geometry: bumpy, friction: 0, lattice: random}, hi: {geometry: "
          "bumpy, friction: 0, lattice: random, seed: 4}}\n",
      "run.yaml");
  const cw::WallSet ws(cfg, 1);
  EXPECT_NE(ws.side[0].lattice.layer->x, ws.side[1].lattice.layer->x);
  cfg.seed = 5;  // the lo wall follows the run's seed, the hi wall keeps its own
  const cw::WallSet ws5(cfg, 1);
  EXPECT_NE(ws5.side[0].lattice.layer->x, ws.side[0].lattice.layer->x);
  EXPECT_EQ(ws5.side[1].lattice.layer->x, ws.side[1].lattice.layer->x);
}

TEST(RandomWallLayer, ParticleDroppedOnTheLayerIsHeld) {
  const double m = 2500.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  for (const double mu : {0.5, 0.0}) {
    cw::Config c = cw::testing::free_space();
    c.gravity = {0.0, 0.0, -g};
    c.box = {0.01, 0.02, 0.02};
    c.walls.lo = cw::WallSpec(cw::WallKind::custom);
    c.walls.lo.geometry = cw::WallGeometry::bumpy;
    c.walls.lo.lattice = cw::WallLattice::random;
    c.walls.lo.friction = mu;
    c.walls.hi = cw::WallKind::flat_rough;
    const cw::WallSet ws(c, 1);
    const cw::RandomLayer& L = *ws.side[0].lattice.layer;
    // Dropped from 0.1 mm above the top of sphere 3, a little off its centre: it rolls into a
    // hollow and stays there on the spheres (not on the backing plane).
    std::vector<Sphere> s{{L.x[3] + 0.0002, L.y[3] + 0.0001, L.r[3] + r + 0.0001}};
    cw::Simulation sim(c, cw::testing::make_particles(s));
    sim.advance(200000);  // 0.2 s
    // Held: over the next 0.1 s it stays above the plate and below the spheres' tops, and the
    // wall carries its weight on average (a frictionless hollow lets it rock, a rough one not).
    double load = 0.0, z_min = 1.0, z_max = 0.0;
    const int n = 100000;
    for (int k = 0; k < n; ++k) {
      sim.advance(1);
      load += sim.wall_loads().lo[2] / n;
      z_min = std::min(z_min, sim.particles().z[0]);
      z_max = std::max(z_max, sim.particles().z[0]);
    }
    EXPECT_GT(z_min, 1.2 * r) << "mu_w " << mu << ": it should rest on the wall spheres";
    EXPECT_LT(z_max, L.r[3] + r) << "mu_w " << mu;
    // (a rocking particle's mean load differs from its weight by m dv_z / 0.1 s, a few per cent)
    EXPECT_NEAR(load, -m * g, (mu > 0.0 ? 0.02 : 0.1) * m * g)
        << "mu_w " << mu << ": its weight on the wall";
    if (mu > 0.0) {
      const auto& p = sim.particles();
      EXPECT_LT(std::hypot(p.vx[0], p.vy[0], p.vz[0]), 1e-4) << "at rest on a rough layer";
    }
  }
}

TEST(HexRows, RowsAlongYAreTheLatticeTransposed) {
  // rows: y in a box lx x ly is rows: x in the box ly x lx with x and y swapped.
  const cw::Box box{0.01, 0.02, 0.02}, swapped{0.02, 0.01, 0.02};
  cw::BumpySpec y;
  y.rows = cw::LatticeRows::y;
  const cw::BumpyLattice ly = cw::make_bumpy_lattice(box, y);
  const cw::BumpyLattice lx = cw::make_bumpy_lattice(swapped, cw::BumpySpec{});
  ASSERT_EQ(ly.spheres(), lx.spheres());
  EXPECT_EQ(ly.nx, 10);  // 20 mm / 2 mm along the flow
  EXPECT_EQ(ly.ny, 4);   // rows 1.73 mm apart fit 5.77 times across 10 mm: 4 (even), stretched
  for (int id = 0; id < ly.spheres(); ++id) {
    EXPECT_EQ(ly.sphere(id)[0], lx.sphere(id)[1]);
    EXPECT_EQ(ly.sphere(id)[1], lx.sphere(id)[0]);
  }
  // Sphere 1 follows sphere 0 along y: the close-packed rows run along the flow.
  EXPECT_EQ(ly.sphere(1)[0], ly.sphere(0)[0]);
  EXPECT_NEAR(ly.sphere(1)[1] - ly.sphere(0)[1], 0.002, 1e-15);
  for (const auto& [x, yy] : {std::pair{0.0013, 0.0041}, std::pair{0.0091, 0.0188}}) {
    std::vector<std::pair<int, cw::Vec3>> a, b;
    cw::for_each_bump(ly, 0.0, cw::Vec3{x, yy, 0.0012}, r,
                      [&](cw::Vec3 n, double, int id) { a.emplace_back(id, n); });
    cw::for_each_bump(lx, 0.0, cw::Vec3{yy, x, 0.0012}, r,
                      [&](cw::Vec3 n, double, int id) { b.emplace_back(id, n); });
    ASSERT_FALSE(a.empty());
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k].first, b[k].first);
      EXPECT_EQ(a[k].second.x, b[k].second.y);
      EXPECT_EQ(a[k].second.y, b[k].second.x);
      EXPECT_EQ(a[k].second.z, b[k].second.z);
    }
  }
}

TEST(LatticeFit, CompressFillsTheBoxWithOverlappingNeighbours) {
  const cw::Box box{0.01, 0.02, 0.02};
  cw::BumpySpec s;
  s.fit = cw::LatticeFit::compress;
  const cw::BumpyLattice lat = cw::make_bumpy_lattice(box, s);
  EXPECT_EQ(lat.nx, 5);
  EXPECT_EQ(lat.ny, 12);  // 20 / 1.732 = 11.5 rows: 12, even
  EXPECT_NEAR(lat.nx * lat.ax, box.lx, 1e-15);
  EXPECT_NEAR(lat.ny * lat.ay, box.ly, 1e-15);
  EXPECT_LE(lat.ay, 0.002 * std::sqrt(3.0) / 2.0);
  const cw::HollowGeometry h = cw::hollow_geometry(lat, box, r);
  const double nn = std::hypot(0.001, 0.02 / 12);
  EXPECT_NEAR(h.nn_min, nn, 1e-15);
  EXPECT_LT(h.nn_min, 0.002) << "compressed neighbours overlap";
  // Union of the equators: less than the sum (which counts each lens twice), more than stretched.
  const double sum = 60 * std::numbers::pi * r * r / (box.lx * box.ly);
  const double lens =
      2.0 * r * r * std::acos(nn / (2 * r)) - 0.5 * nn * std::sqrt(4 * r * r - nn * nn);
  // Each sphere has 4 neighbours across the rows at nn: 2 lenses per sphere.
  EXPECT_NEAR(h.coverage, sum - 60 * 2 * lens / (box.lx * box.ly), 0.005);
  // nearest: rows 2.0 mm (stretch, factor 1.155) against 1.667 mm (compress, 1.039): compress.
  s.fit = cw::LatticeFit::nearest;
  EXPECT_EQ(cw::make_bumpy_lattice(box, s).ny, 12);
  s.fit = cw::LatticeFit::stretch;
  EXPECT_EQ(cw::make_bumpy_lattice(box, s).ny, 10);
}

TEST(WallReadingsConfig, KeysParseRoundTripAndMisplacedKeysAreNamed) {
  const cw::Config c = cw::parse_config(
      base +
          "walls:\n  lo: {geometry: bumpy, friction: 0, lattice: hex, rows: y, fit: nearest}\n"
          "  hi: {geometry: bumpy, friction: 0, lattice: random, polydispersity: 0.05, "
          "target_coverage: 0.8, seed: 9}\n",
      "run.yaml");
  const cw::WallParams lo = cw::wall_params(c, 0), hi = cw::wall_params(c, 1);
  EXPECT_EQ(lo.bumpy.rows, cw::LatticeRows::y);
  EXPECT_EQ(lo.bumpy.fit, cw::LatticeFit::nearest);
  EXPECT_EQ(hi.bumpy.lattice, cw::WallLattice::random);
  EXPECT_EQ(hi.bumpy.polydispersity, 0.05);
  EXPECT_EQ(hi.bumpy.target_coverage, 0.8);
  EXPECT_EQ(cw::wall_label(c, 0), "bumpy hex d_w=0.002 a=0.002 mu=0 rows=y fit=nearest");
  EXPECT_EQ(cw::wall_label(c, 1), "bumpy random d_w=0.002 p=0.05 target_coverage=0.8 mu=0 seed=9");
  const cw::Config back = cw::parse_config(cw::resolved_yaml(c), "resolved.yaml");
  EXPECT_TRUE(cw::same_settings(c, back));
  EXPECT_EQ(cw::resolved_yaml(back), cw::resolved_yaml(c));
  // The polydispersity of a random wall defaults to the particles'.
  const cw::Config d = cw::parse_config(
      "box: {lx: 0.01, ly: 0.02, lz: 0.02}\n"
      "walls: {lo: flat-rough, hi: {geometry: bumpy, friction: 0, lattice: random}}\n"
      "particles: {phi: 0.3, polydispersity: 0.07}\n",
      "run.yaml");
  EXPECT_EQ(cw::wall_params(d, 1).bumpy.polydispersity, 0.07);

  const std::string bumpy = "walls: {lo: flat-rough, hi: {geometry: bumpy, friction: 0, ";
  EXPECT_MENTIONS(error_of(base + bumpy + "lattice: square, rows: y}}\n"), "walls.hi.rows");
  EXPECT_MENTIONS(error_of(base + bumpy + "lattice: random, fit: compress}}\n"), "walls.hi.fit");
  EXPECT_MENTIONS(error_of(base + bumpy + "lattice: random, spacing: 0.002}}\n"),
                  "walls.hi.spacing");
  EXPECT_MENTIONS(error_of(base + bumpy + "target_coverage: 0.8}}\n"), "walls.hi.target_coverage");
  EXPECT_MENTIONS(error_of(base + bumpy + "rows: z}}\n"),
                  "valid: x, y (which way the close-packed rows run: x (across the flow)");
  EXPECT_MENTIONS(error_of(base + bumpy + "fit: squeeze}}\n"), "valid: stretch, compress, nearest");
  EXPECT_MENTIONS(error_of(base + bumpy + "lattice: random, target_coverage: 0.9}}\n"),
                  "walls.hi.target_coverage = 0.9 is out of range");
  EXPECT_MENTIONS(error_of(base + bumpy + "lattice: random, polydispersity: 1.2}}\n"),
                  "walls.hi.polydispersity = 1.2 is out of range");
  EXPECT_MENTIONS(error_of("walls: {lo: {geometry: flat, friction: 0, rows: y}}\n" + base),
                  "belongs to bumpy walls only");
  // The lattice's own spacing below its diameter is still refused, compressed or not: that is
  // the user asking for overlap, where fit: compress overlaps only to fit the box.
  EXPECT_MENTIONS(error_of(base + bumpy + "spacing: 0.0018, fit: compress}}\n"),
                  "walls.hi.spacing = 0.0018 is out of range");
  // A jammed layer names its key: 0.85 cannot be reached by a disordered monolayer here.
  EXPECT_MENTIONS(error_of(base + bumpy + "lattice: random, target_coverage: 0.85}}\n"),
                  "walls.hi.target_coverage = 0.85");
}
