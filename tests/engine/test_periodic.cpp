// A colliding, sliding pair across the periodic x and y boundaries feels the same forces as the
// same pair inside the box, and its tangential spring survives the crossing (docs/design.md §2).
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"
#include "integrator/simulation.hpp"

namespace cw = chutewave;
using cw::testing::Sphere;

namespace {

// Pair approaching along `axis` (0 = x, 1 = y) at 0.2 m/s, sliding across each other in z at
// 0.05 m/s, both drifting along the axis at 5 m/s so that particle 0 crosses the boundary during
// the contact. centre: where particle 0 starts on the axis.
cw::Simulation pair(int axis, double centre) {
  cw::Config c = cw::testing::free_space();
  const double r = 0.001, gap = 2e-7;
  Sphere a{0.02, 0.02, 0.025, 0, 0, 0.025, 0, 0, 0, r};
  Sphere b{0.02, 0.02, 0.025, 0, 0, -0.025, 0, 0, 0, r};
  double* pa = axis == 0 ? &a.x : &a.y;
  double* pb = axis == 0 ? &b.x : &b.y;
  double* va = axis == 0 ? &a.vx : &a.vy;
  double* vb = axis == 0 ? &b.vx : &b.vy;
  *pa = centre;
  *pb = centre + 2 * r + gap;
  *va = 5.0 + 0.1;
  *vb = 5.0 - 0.1;
  const double l = axis == 0 ? c.box.lx : c.box.ly;
  *pb -= l * std::floor(*pb / l);
  return cw::Simulation(c, cw::testing::make_particles({a, b}));
}

void same_forces_across(int axis) {
  const double l = 0.05;
  // Particle 0 starts 0.3 mm before the boundary: it crosses about 60 us into a ~110 us contact.
  cw::Simulation edge = pair(axis, l - 0.0003);
  cw::Simulation mid = pair(axis, 0.5 * l - 0.0003);
  bool crossed_in_contact = false;
  int contact_steps = 0, torque_steps = 0;
  for (int k = 0; k < 400; ++k) {
    const double before = axis == 0 ? edge.particles().x[0] : edge.particles().y[0];
    edge.step();
    mid.step();
    // particles() is a view refreshed by each call (the storage may be sorted): fetch it anew.
    const auto& pe = edge.particles();
    const auto& pm = mid.particles();
    const double after = axis == 0 ? pe.x[0] : pe.y[0];
    ASSERT_EQ(edge.contacts(), mid.contacts()) << "step " << k;
    if (edge.contacts() == 0) continue;
    ++contact_steps;
    const double scale = std::abs(pm.fx[0]) + std::abs(pm.fy[0]) + std::abs(pm.fz[0]);
    ASSERT_NEAR(pe.fx[0], pm.fx[0], 1e-9 * scale) << "axis " << axis << " step " << k;
    ASSERT_NEAR(pe.fy[0], pm.fy[0], 1e-9 * scale) << "axis " << axis << " step " << k;
    ASSERT_NEAR(pe.fz[0], pm.fz[0], 1e-9 * scale) << "axis " << axis << " step " << k;
    const double tscale = std::abs(pm.tx[0]) + std::abs(pm.ty[0]) + std::abs(pm.tz[0]);
    torque_steps += tscale > 0.0 ? 1 : 0;
    ASSERT_NEAR(pe.tx[0], pm.tx[0], 1e-9 * tscale);
    ASSERT_NEAR(pe.ty[0], pm.ty[0], 1e-9 * tscale);
    ASSERT_NEAR(pe.tz[0], pm.tz[0], 1e-9 * tscale);
    if (after < before) {  // wrapped this step
      crossed_in_contact = true;
      const auto he = edge.export_history(), hm = mid.export_history();
      ASSERT_EQ(he.size(), 1u) << "spring lost at the crossing";
      ASSERT_EQ(hm.size(), 1u);
      for (int q = 0; q < 3; ++q)
        EXPECT_NEAR(he[0].xi[q], hm[0].xi[q], 1e-9 * std::abs(hm[0].xi[2]));
      EXPECT_GT(std::abs(he[0].xi[2]), 0.0);
    }
  }
  EXPECT_TRUE(crossed_in_contact) << "test setup: particle 0 should cross during contact";
  EXPECT_GT(contact_steps, 50);
  // Friction acts throughout except where f_n = 0 at the very end (the law never pulls).
  EXPECT_GT(torque_steps, 0.9 * contact_steps) << "the sliding pair should feel friction torque";
  const auto& pe = edge.particles();
  const auto& pm = mid.particles();
  for (int q = 0; q < 2; ++q) {
    EXPECT_NEAR(pe.vz[q], pm.vz[q], 1e-12);
    EXPECT_NEAR(pe.wx[q], pm.wx[q], 1e-9 * std::abs(pm.wx[q]) + 1e-12);
    EXPECT_NEAR(pe.wy[q], pm.wy[q], 1e-9 * std::abs(pm.wy[q]) + 1e-12);
  }
}

}  // namespace

TEST(Periodic, PairAcrossXFeelsSameForcesAndKeepsHistory) { same_forces_across(0); }
TEST(Periodic, PairAcrossYFeelsSameForcesAndKeepsHistory) { same_forces_across(1); }
