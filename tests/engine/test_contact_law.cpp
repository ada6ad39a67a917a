// The pure law of contact/contact_law.hpp against its formulas (docs/design.md §2).
#include <gtest/gtest.h>

#include <cmath>

#include "contact/contact_law.hpp"

namespace cw = chutewave;

TEST(ContactLaw, NormalForceIsHertzPlusDelta14Damping) {
  const cw::ContactParams p;
  const double delta = 3.0e-6, vn = 0.2;
  const double expect = p.kappa_n * std::pow(delta, 1.5) + p.gamma_n * std::pow(delta, 0.25) * vn;
  EXPECT_NEAR(cw::normal_force(delta, vn, p), expect, 1e-12 * expect);
  // Damping opposes the normal motion: more repulsion while approaching (vn > 0) than while
  // separating at the same speed.
  EXPECT_GT(cw::normal_force(delta, vn, p), cw::normal_force(delta, 0.0, p));
  EXPECT_LT(cw::normal_force(delta, -vn, p), cw::normal_force(delta, 0.0, p));
  // Fast separation at small overlap: the contact never pulls.
  EXPECT_EQ(cw::normal_force(1e-9, -10.0, p), 0.0);
}

TEST(ContactLaw, ElasticEnergyIsTheIntegralOfTheSpringForce) {
  const cw::ContactParams p;
  const double delta = 5.0e-6, h = 1e-9;
  const double dE =
      (cw::normal_elastic_energy(delta + h, p) - cw::normal_elastic_energy(delta - h, p)) / (2 * h);
  EXPECT_NEAR(dE, cw::normal_force(delta, 0.0, p), 1e-6 * dE);
  EXPECT_EQ(cw::normal_elastic_energy(-1e-6, p), 0.0);
}

TEST(ContactLaw, SpringIsRotatedIntoTangentPlaneKeepingLength) {
  const cw::ContactParams p;
  const cw::Vec3 n{0.0, 0.0, 1.0};
  cw::Vec3 xi{3e-7, 0.0, 4e-7};         // |xi| = 5e-7, partly along n
  const double delta = 1e-5, fn = 1.0;  // large fn: no slip
  const cw::Vec3 ft = cw::tangential_force(xi, cw::Vec3{}, n, delta, fn, 1e-6, p);
  EXPECT_NEAR(xi.x, 5e-7, 1e-20) << "projected spring must keep its length";
  EXPECT_EQ(xi.z, 0.0);
  EXPECT_NEAR(ft.x, -p.kappa_t * std::sqrt(delta) * 5e-7, 1e-15);
  EXPECT_EQ(cw::dot(ft, n), 0.0) << "tangential force must lie in the tangent plane";
}

TEST(ContactLaw, CoulombSlipCapsForceAndResetsSpring) {
  const cw::ContactParams p;
  const cw::Vec3 n{1.0, 0.0, 0.0};
  cw::Vec3 xi{0.0, 1e-4, 0.0};  // a long spring: far beyond the Coulomb limit
  const cw::Vec3 vt{0.0, 0.3, 0.0};
  const double delta = 2e-6, fn = 0.01, dt = 1e-6;
  const cw::Vec3 ft = cw::tangential_force(xi, vt, n, delta, fn, dt, p);
  EXPECT_NEAR(cw::norm(ft), p.mu * fn, 1e-15) << "|F_t| must equal mu f_n in slip";
  EXPECT_LT(ft.y, 0.0) << "friction must oppose the sliding direction";
  // The reset spring reproduces the capped force through the law's own formula.
  const double s = std::sqrt(delta);
  const cw::Vec3 again = -(p.kappa_t * s * xi) - p.gamma_t * std::sqrt(s) * vt;
  EXPECT_NEAR(again.y, ft.y, 1e-15);
}

TEST(ContactLaw, BelowCoulombLimitSpringGrowsByVtDt) {
  const cw::ContactParams p;
  const cw::Vec3 n{0.0, 1.0, 0.0};
  cw::Vec3 xi{};
  const cw::Vec3 vt{0.01, 0.0, 0.0};
  const double delta = 1e-5, dt = 1e-6;
  const cw::Vec3 ft = cw::tangential_force(xi, vt, n, delta, 1.0, dt, p);
  EXPECT_DOUBLE_EQ(xi.x, 1e-8);
  const double expect =
      -p.kappa_t * std::sqrt(delta) * 1e-8 - p.gamma_t * std::pow(delta, 0.25) * 0.01;
  EXPECT_NEAR(ft.x, expect, 1e-12 * std::abs(expect));
}

TEST(ContactLaw, SmoothContactHasNoTangentialPart) {
  const cw::ContactParams p;
  cw::Vec3 xi{};
  const cw::Vec3 n{0.0, 0.6, 0.8};
  const cw::ContactForce c =
      cw::contact_force(1e-6, n, cw::Vec3{1.0, -2.0, 0.5}, xi, 1e-6, p, false);
  const cw::Vec3 side = cw::cross(c.force, n);
  EXPECT_EQ(cw::norm(side), 0.0);
  EXPECT_EQ(cw::norm(c.n_x_ft), 0.0);
}
