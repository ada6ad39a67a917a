// Walls (docs/design.md §2, table 2): a sphere sliding on a flat-rough wall, spheres on a
// bumpy-smooth wall, the bumpy lattice.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/errors.hpp"
#include "helpers.hpp"
#include "integrator/simulation.hpp"
#include "walls/walls.hpp"

namespace cw = chutewave;
using cw::testing::Sphere;

namespace {

// Gravity presses the sphere onto the lo wall (-z); it starts at its static overlap.
cw::Config pressed_onto(cw::WallKind lo) {
  cw::Config c = cw::testing::free_space();
  c.gravity = {0.0, 0.0, -9.81};
  c.walls.lo = lo;
  c.walls.hi = cw::WallKind::flat_rough;
  c.box = {0.02, 0.02 * std::sqrt(3.0) / 2.0 * 1.02, 0.02};  // bumpy rows stretched by 2 %
  return c;
}

double static_overlap(const cw::Config& c, double m) {
  return std::pow(m * 9.81 / c.contact.kappa_n, 2.0 / 3.0);
}

}  // namespace

TEST(FlatRoughWall, SlidingSphereDeceleratesAtMuGThenRollsAtFiveSevenths) {
  const cw::Config c = pressed_onto(cw::WallKind::flat_rough);
  const double r = 0.001, v0 = 0.5;
  const double m = 2500.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  cw::Simulation sim(
      c, cw::testing::make_particles({Sphere{0.01, 0.01, r - static_overlap(c, m), v0, 0.0, 0.0}}));
  const double mu_g = c.contact.mu * 9.81;
  const double t_roll = 2.0 * v0 / (7.0 * mu_g);  // sliding ends: v = v0 - mu g t = 5/7 v0
  const auto& p = sim.particles();
  // Deceleration measured over the middle of the sliding phase.
  sim.advance(static_cast<std::uint64_t>(0.2 * t_roll / c.time.dt));
  const double t1 = sim.time(), v1 = p.vx[0];
  sim.advance(static_cast<std::uint64_t>(0.6 * t_roll / c.time.dt));
  const double t2 = sim.time(), v2 = p.vx[0];
  const double decel = (v1 - v2) / (t2 - t1);
  EXPECT_NEAR(decel, mu_g, 0.01 * mu_g) << "sliding deceleration should be mu g";
  RecordProperty("deceleration_over_mu_g", std::to_string(decel / mu_g));
  // Spin-up while sliding: friction -x at the contact point (0, 0, -r) gives a torque along +y.
  EXPECT_GT(p.wy[0], 0.0);
  sim.advance(static_cast<std::uint64_t>(1.0 * t_roll / c.time.dt));
  EXPECT_NEAR(p.vx[0], 5.0 / 7.0 * v0, 0.01 * 5.0 / 7.0 * v0) << "rolling speed should be 5/7 v0";
  RecordProperty("rolling_speed_over_5_7_v0", std::to_string(p.vx[0] / (5.0 / 7.0 * v0)));
  // Rolling without slipping: the contact point v + w x (0, 0, -r) is at rest, vx = wy r.
  EXPECT_NEAR(p.vx[0] - p.wy[0] * r, 0.0, 0.01 * v0);
  EXPECT_NEAR(p.vy[0], 0.0, 1e-12);
  EXPECT_EQ(sim.contacts(), 1);
  // The particle pushes the wall down with its weight and drags it along +x.
  const cw::WallLoads w = sim.wall_loads();
  EXPECT_NEAR(w.lo[2], -m * 9.81, 0.01 * m * 9.81);
}

// A spinning sphere on the bumpy wall, pressed by gravity: set down at rest in the hollow of the
// bumps (0, 0), (ax, 0), (ax/2, ay) (above their circumcentre (ax/2, y0), at the height where it
// touches all three), or launched sliding from there at v0 along x across the bumps.
class BumpyLaunch : public ::testing::TestWithParam<double> {};

TEST_P(BumpyLaunch, NoTangentialForceOrTorqueAtAnyContact) {
  const double v0 = GetParam();
  const cw::Config c = pressed_onto(cw::WallKind::bumpy_smooth);
  const cw::WallSet ws(c, 1);
  const cw::BumpyLattice& lat = ws.side[0].lattice;
  const double r = 0.001;
  const double y0 = (lat.ay * lat.ay - 0.25 * lat.ax * lat.ax) / (2.0 * lat.ay);
  const double rc = lat.ay - y0;
  const double rest = std::sqrt(std::pow(r + lat.radius, 2) - rc * rc);
  Sphere s{0.5 * lat.ax, y0, rest - 1e-7, v0, 0.0, 0.0, 20.0, -7.0, 3.0, r};
  cw::Simulation sim(c, cw::testing::make_particles({s}));
  const auto& p = sim.particles();
  int touching_steps = 0, max_contacts = 0;
  for (int k = 0; k < 20000; ++k) {
    sim.step();
    std::vector<cw::BumpyContact> bc;
    cw::bumpy_contacts(lat, 0.0, cw::Vec3{p.x[0], p.y[0], p.z[0]},
                       cw::Vec3{p.vx[0], p.vy[0], p.vz[0]}, r, c.contact, bc);
    for (const auto& b : bc) {
      const double f = cw::norm(b.force);
      EXPECT_LE(cw::norm(cw::cross(b.force, b.n)), 1e-14 * f) << "force off the normal";
      EXPECT_LE(cw::dot(b.force, b.n), 0.0) << "the wall sphere must push the particle away";
    }
    touching_steps += bc.empty() ? 0 : 1;
    max_contacts = std::max(max_contacts, static_cast<int>(bc.size()));
    ASSERT_EQ(p.tx[0], 0.0) << "step " << k;
    ASSERT_EQ(p.ty[0], 0.0) << "step " << k;
    ASSERT_EQ(p.tz[0], 0.0) << "step " << k;
  }
  if (v0 == 0.0) {
    EXPECT_EQ(touching_steps, 20000) << "a sphere at rest in a hollow stays in contact";
    EXPECT_EQ(max_contacts, 3) << "the sphere should sit in a hollow between three bumps";
  } else {
    EXPECT_GT(touching_steps, 100);
    EXPECT_GT(p.x[0] - s.x, lat.ax) << "the launched sphere should cross a bump";
  }
  // No torque at all: the spin is exactly what it was.
  EXPECT_EQ(p.wx[0], 20.0);
  EXPECT_EQ(p.wy[0], -7.0);
  EXPECT_EQ(p.wz[0], 3.0);
}

INSTANTIATE_TEST_SUITE_P(RestingAndSliding, BumpyLaunch, ::testing::Values(0.0, 0.3));

TEST(FlatRoughWall, HiWallSlidingAlsoEndsRollingAtFiveSevenths) {
  cw::Config c = pressed_onto(cw::WallKind::flat_rough);
  c.gravity = {0.0, 0.0, 9.81};  // pressed onto the hi wall
  const double r = 0.001, v0 = 0.4, m = 2500.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  cw::Simulation sim(c, cw::testing::make_particles({Sphere{
                            0.01, 0.01, c.box.lz - r + static_overlap(c, m), 0.0, v0, 0.0}}));
  sim.advance(static_cast<std::uint64_t>(2.0 * v0 / (7.0 * 0.5 * 9.81) * 2.0 / c.time.dt));
  const auto& p = sim.particles();
  EXPECT_NEAR(p.vy[0], 5.0 / 7.0 * v0, 0.01 * 5.0 / 7.0 * v0);
  // Contact point (0, 0, +r) at rest: vy + (w x r z)_y = vy - wx r = 0.
  EXPECT_NEAR(p.vy[0] - p.wx[0] * r, 0.0, 0.01 * v0);
  EXPECT_NEAR(sim.wall_loads().hi[2], m * 9.81, 0.01 * m * 9.81) << "weight on the hi wall";
}

TEST(BumpySmoothWall, LatticeIsStretchedLeastAndPeriodic) {
  cw::Box box;               // 50 mm
  const cw::BumpySpec spec;  // d_w = a = 2 mm
  const cw::BumpyLattice lat = cw::make_bumpy_lattice(box, spec);
  EXPECT_EQ(lat.nx, 25);
  EXPECT_EQ(lat.ny, 28);  // 50 / (2 sqrt(3)/2) = 28.87 -> largest even 28
  EXPECT_DOUBLE_EQ(lat.ax, 0.002);
  EXPECT_NEAR(lat.ay, 0.05 / 28, 1e-15);
  EXPECT_GE(lat.ay, spec.spacing * std::sqrt(3.0) / 2.0);
  // One more row would compress the lattice (ny even keeps the row shift periodic).
  EXPECT_LT(box.ly / (lat.ny + 2), spec.spacing * std::sqrt(3.0) / 2.0);
  // A sphere resting on the lattice feels the same contacts one period further on.
  std::vector<cw::BumpyContact> a, b;
  // Above the circumcentre of bumps (0, 0), (ax, 0), (ax/2, ay), low enough to touch all three.
  const double y0 = (lat.ay * lat.ay - 0.25 * lat.ax * lat.ax) / (2.0 * lat.ay);
  cw::bumpy_contacts(lat, 0.0, cw::Vec3{0.5 * lat.ax, y0, 0.0015}, cw::Vec3{0, 0, -0.1}, 0.001,
                     cw::ContactParams{}, a);
  cw::bumpy_contacts(lat, 0.0, cw::Vec3{0.5 * lat.ax + box.lx, y0 - box.ly, 0.0015},
                     cw::Vec3{0, 0, -0.1}, 0.001, cw::ContactParams{}, b);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), 3u);
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k].delta, b[k].delta, 1e-15);
}

TEST(BumpySmoothWall, BoxTooSmallForLatticeIsInputError) {
  cw::Box box{0.003, 0.05, 0.05};
  cw::BumpySpec spec;
  try {
    cw::make_bumpy_lattice(box, spec);
    FAIL() << "expected InputError";
  } catch (const cw::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bumpy.spacing"), std::string::npos) << e.what();
  }
}

TEST(FlatRoughWall, WallHistoryRoundTripsThroughEntries) {
  const cw::Config c = pressed_onto(cw::WallKind::flat_rough);
  const double r = 0.001, m = 2500.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  cw::Simulation sim(c, cw::testing::make_particles(
                            {Sphere{0.01, 0.01, r - static_overlap(c, m), 0.2, 0.1, 0.0}}));
  sim.advance(100);
  const auto h = sim.export_history();
  ASSERT_EQ(h.size(), 1u);
  EXPECT_EQ(h[0].j, cw::ContactHistoryEntry::wall_lo);
  EXPECT_GT(std::hypot(h[0].xi[0], h[0].xi[1]), 0.0);
  EXPECT_EQ(h[0].xi[2], 0.0) << "spring must lie in the wall plane";
}
