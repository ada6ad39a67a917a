// Parametric walls (issue 17): friction on flat and bumpy walls, the square lattice, the backing
// plane, hollow geometry and the springs of a rough bumpy wall in checkpoints.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "helpers.hpp"
#include "integrator/simulation.hpp"
#include "walls/walls.hpp"

namespace cw = chutewave;
using cw::testing::Sphere;

namespace {

constexpr double r = 0.001, g = 9.81;
const double m = 2500.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;

cw::WallSpec flat(double mu) {
  cw::WallSpec w(cw::WallKind::custom);
  w.geometry = cw::WallGeometry::flat;
  w.friction = mu;
  return w;
}

cw::WallSpec bumpy(double mu, double d_w, double a, cw::WallLattice lat = cw::WallLattice::hex) {
  cw::WallSpec w(cw::WallKind::custom);
  w.geometry = cw::WallGeometry::bumpy;
  w.friction = mu;
  w.diameter = d_w;
  w.spacing = a;
  w.lattice = lat;
  return w;
}

// Gravity presses a sphere onto the lo wall (-z); the box is commensurate with a = 2 mm square.
cw::Config pressed_onto(const cw::WallSpec& lo) {
  cw::Config c = cw::testing::free_space();
  c.gravity = {0.0, 0.0, -g};
  c.walls.lo = lo;
  c.walls.hi = cw::WallKind::flat_rough;
  c.box = {0.02, 0.02, 0.02};
  return c;
}

double static_overlap(const cw::Config& c) {
  return std::pow(m * g / c.contact.kappa_n, 2.0 / 3.0);
}

// Mean deceleration of a sphere sliding at v0 along x on the lo wall, over [0.2, 0.8] of the
// time mu g would take to end sliding.
double sliding_deceleration(const cw::Config& c, double v0, double mu_expected) {
  cw::Simulation sim(
      c, cw::testing::make_particles({Sphere{0.01, 0.01, r - static_overlap(c), v0, 0.0, 0.0}}));
  const double t_roll = 2.0 * v0 / (7.0 * mu_expected * g);
  sim.advance(static_cast<std::uint64_t>(0.2 * t_roll / c.time.dt));
  const double t1 = sim.time(), v1 = sim.particles().vx[0];
  sim.advance(static_cast<std::uint64_t>(0.6 * t_roll / c.time.dt));
  return (v1 - sim.particles().vx[0]) / (sim.time() - t1);
}

// A sphere launched at v0 along x from the hollow above the circumcentre of spheres (0, 0),
// (ax, 0), (ax/2, ay) of the lo wall's hex lattice, no spin; returns its spin after n steps.
cw::Vec3 spin_after_bumpy_slide(const cw::Config& c, double v0, int n) {
  const cw::WallSet ws(c, 1);
  const cw::BumpyLattice& lat = ws.side[0].lattice;
  const double y0 = (lat.ay * lat.ay - 0.25 * lat.ax * lat.ax) / (2.0 * lat.ay);
  const double rc = lat.ay - y0;
  const double rest = std::sqrt(std::pow(r + lat.radius, 2) - rc * rc);
  cw::Simulation sim(c, cw::testing::make_particles({Sphere{0.5 * lat.ax, y0, rest - 1e-7, v0}}));
  sim.advance(static_cast<std::uint64_t>(n));
  const auto& p = sim.particles();
  return {p.wx[0], p.wy[0], p.wz[0]};
}

}  // namespace

TEST(FlatWallFriction, SmoothFlatWallGivesNoTangentialForce) {
  const cw::Config c = pressed_onto(flat(0.0));
  const double v0 = 0.3;
  cw::Simulation sim(c, cw::testing::make_particles(
                            {Sphere{0.01, 0.01, r - static_overlap(c), v0, -0.2, 0.0, 5.0, 0, 0}}));
  sim.advance(20000);
  const auto& p = sim.particles();
  EXPECT_EQ(sim.contacts(), 1) << "the sphere should stay on the wall";
  EXPECT_EQ(p.vx[0], v0) << "no tangential force: the sliding speed is kept exactly";
  EXPECT_EQ(p.vy[0], -0.2);
  EXPECT_EQ(p.wx[0], 5.0) << "no torque: the spin is kept exactly";
  EXPECT_EQ(p.tx[0], 0.0);
  EXPECT_TRUE(sim.export_history().empty()) << "a smooth wall keeps no spring";
}

TEST(FlatWallFriction, SlidingDeceleratesAtTheWallsMuTimesG) {
  for (const double mu_w : {0.2, 0.8}) {
    cw::Config c = pressed_onto(flat(mu_w));
    c.contact.mu = 0.5;  // the particles' own mu must not matter
    const double a = sliding_deceleration(c, 0.5, mu_w);
    EXPECT_NEAR(a, mu_w * g, 0.01 * mu_w * g) << "mu_w = " << mu_w;
    RecordProperty("deceleration_over_mu_w_g_" + std::to_string(mu_w),
                   std::to_string(a / (mu_w * g)));
  }
}

TEST(FlatWallFriction, FlatRoughEqualsFlatWithTheParticlesMu) {
  // The named wall is the mapping {flat, friction: contact.mu}: the same bits.
  cw::Config named = pressed_onto(cw::WallKind::flat_rough);
  cw::Config mapped = pressed_onto(flat(named.contact.mu));
  const Sphere s{0.01, 0.01, r - static_overlap(named), 0.4, 0.1, 0.0, 1.0, 2.0, 3.0};
  cw::Simulation a(named, cw::testing::make_particles({s}));
  cw::Simulation b(mapped, cw::testing::make_particles({s}));
  a.advance(5000);
  b.advance(5000);
  EXPECT_EQ(a.particles().vx[0], b.particles().vx[0]);
  EXPECT_EQ(a.particles().wy[0], b.particles().wy[0]);
  EXPECT_EQ(a.particles().z[0], b.particles().z[0]);
}

TEST(BumpyWallFriction, RoughBumpsSpinASlidingSphereSmoothOnesDoNot) {
  const double v0 = 0.3;
  const cw::Vec3 smooth = spin_after_bumpy_slide(pressed_onto(bumpy(0.0, 0.002, 0.002)), v0, 4000);
  const cw::Vec3 rough = spin_after_bumpy_slide(pressed_onto(bumpy(0.5, 0.002, 0.002)), v0, 4000);
  EXPECT_EQ(smooth.x, 0.0);
  EXPECT_EQ(smooth.y, 0.0);
  EXPECT_EQ(smooth.z, 0.0);
  // Friction against +x sliding at contacts below the centre spins the sphere about +y, towards
  // rolling (w_y = v / r = 300 rad/s); it has picked up a good part of that.
  EXPECT_GT(rough.y, 0.1 * v0 / r) << "rough wall spheres should spin the sphere up";
  RecordProperty("rough_spin_wy_over_v0_r", std::to_string(rough.y * r / v0));
}

TEST(BumpyWallFriction, SpringsSurviveACheckpointBitForBit) {
  const cw::Config c = pressed_onto(bumpy(0.5, 0.002, 0.002));
  const cw::BumpyLattice lat = cw::WallSet(c, 1).side[0].lattice;
  // Two spinning spheres set down in hollows (circumcentres of the hex triangles, see above).
  const double y0 = (lat.ay * lat.ay - 0.25 * lat.ax * lat.ax) / (2.0 * lat.ay);
  const double rest = std::sqrt(std::pow(r + lat.radius, 2) - std::pow(lat.ay - y0, 2)) - 1e-7;
  const std::vector<Sphere> s{{0.5 * lat.ax, y0, rest, 0, 0, 0, 3.0, 0.0, 10.0},
                              {3.5 * lat.ax, y0 + 2.0 * lat.ay, rest, 0, 0, 0, 0.0, -4.0, -6.0}};
  cw::Simulation a(c, cw::testing::make_particles(s));
  a.advance(3000);
  const auto h = a.export_history();
  int bump_springs = 0;
  for (const auto& e : h) bump_springs += e.j <= -3 ? 1 : 0;
  ASSERT_GT(bump_springs, 0) << "test setup: the spheres should rest on rough wall spheres";
  cw::Simulation b(c, a.particles(), /*initial_forces=*/false);  // forces from the checkpoint
  b.set_step(a.step_count());
  b.import_history(h);
  a.advance(3000);
  b.advance(3000);
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(a.particles().vx[i], b.particles().vx[i]) << i;
    EXPECT_EQ(a.particles().wy[i], b.particles().wy[i]) << i;
    EXPECT_EQ(a.particles().z[i], b.particles().z[i]) << i;
  }
}

TEST(BumpyWallLattice, SquareAndStretchedHexLatticesArePeriodic) {
  const cw::Box box{0.02, 0.017, 0.02};
  for (const auto kind : {cw::WallLattice::square, cw::WallLattice::hex}) {
    cw::BumpySpec spec{0.0015, 0.0025, kind};
    const cw::BumpyLattice lat = cw::make_bumpy_lattice(box, spec);
    EXPECT_NEAR(lat.nx * lat.ax, box.lx, 1e-15);
    EXPECT_NEAR(lat.ny * lat.ay, box.ly, 1e-15);
    EXPECT_GE(lat.ax, spec.spacing);
    if (kind == cw::WallLattice::square) {
      EXPECT_EQ(lat.nx, 8);
      EXPECT_EQ(lat.ny, 6);  // 17 / 2.5 = 6.8
    } else {
      EXPECT_EQ(lat.ny % 2, 0) << "hex rows come in pairs so the row shift repeats";
    }
    // Every point of the plane sees the same spheres (ids and overlaps) one period on.
    for (const auto& [x, y] : {std::pair{0.0007, 0.0003}, std::pair{0.0191, 0.0168}}) {
      std::vector<std::pair<int, double>> a, b;
      cw::for_each_bump(lat, 0.0, cw::Vec3{x, y, 0.0012}, r,
                        [&](cw::Vec3, double d, int id) { a.emplace_back(id, d); });
      cw::for_each_bump(lat, 0.0, cw::Vec3{x - box.lx, y + 2 * box.ly, 0.0012}, r,
                        [&](cw::Vec3, double d, int id) { b.emplace_back(id, d); });
      ASSERT_FALSE(a.empty());
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t k = 0; k < a.size(); ++k) {
        EXPECT_EQ(a[k].first, b[k].first);
        EXPECT_NEAR(a[k].second, b[k].second, 1e-15);
      }
    }
  }
}

TEST(BumpyWallLattice, HollowDepthAndCoverageFollowTheGeometry) {
  const cw::Box box{0.02, 0.02, 0.02};
  // Square lattice, a = d_w = d: coverage pi/4; the hollow's spheres sit a/sqrt(2) from its
  // centre, so a particle of radius r rests at sqrt((2r)^2 - 2 r^2) = sqrt(2) r.
  const cw::BumpyLattice sq = cw::make_bumpy_lattice(box, {0.002, 0.002, cw::WallLattice::square});
  const cw::HollowGeometry hs = cw::hollow_geometry(sq, box, r);
  EXPECT_NEAR(hs.coverage, std::numbers::pi / 4.0, 1e-12);
  EXPECT_NEAR(hs.rest_height, std::sqrt(2.0) * r, 1e-12);
  EXPECT_NEAR(hs.depth, (2.0 - std::sqrt(2.0)) * r, 1e-12);
  EXPECT_FALSE(hs.reaches_plane);
  // Small spheres far apart: the particle rests on the backing plane, sunk by d_w / 2.
  const cw::BumpyLattice wide =
      cw::make_bumpy_lattice(box, {0.001, 0.004, cw::WallLattice::square});
  const cw::HollowGeometry hw = cw::hollow_geometry(wide, box, r);
  EXPECT_TRUE(hw.reaches_plane);
  EXPECT_NEAR(hw.depth, 0.0005, 1e-12);
}

TEST(BumpyWallLattice, ParticleInAWideHollowRestsOnTheBackingPlane) {
  const cw::Config c = pressed_onto(bumpy(0.0, 0.001, 0.004, cw::WallLattice::square));
  // Between the spheres at (0, 0) and (4, 4) mm: 2.83 mm from each, out of their reach.
  cw::Simulation sim(c, cw::testing::make_particles({Sphere{0.002, 0.002, 0.00102}}));
  sim.advance(100000);  // 0.1 s: falls 20 um, bounces, settles (e = 0.87)
  const auto& p = sim.particles();
  EXPECT_NEAR(p.z[0], r - static_overlap(c), 0.05 * static_overlap(c))
      << "the sphere should rest on the plane at its static overlap";
  EXPECT_NEAR(sim.wall_loads().lo[2], -m * g, 0.02 * m * g) << "its weight on the wall";
}
