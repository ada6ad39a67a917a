// Head-on collisions through the whole engine (neighbour list, pair loop, velocity Verlet)
// against an independent integration of the contact ODE (docs/design.md §2, issue 2 tests).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "helpers.hpp"
#include "integrator/simulation.hpp"

namespace cw = chutewave;
using cw::testing::Sphere;

namespace {

struct Outcome {
  double restitution = 0.0, duration = 0.0;
};

// Independent reference: m_eff delta'' = -max(0, kn delta^1.5 + gn delta^0.25 delta'), RK4 at
// 1/20000 of the Hertz time scale, contact ends when delta returns to 0 (the spheres then fly
// apart at constant speed, so the rebound speed is delta' at that moment).
Outcome ode(double m_eff, double kn, double gn, double v0) {
  auto acc = [&](double d, double v) {
    if (d <= 0.0) return 0.0;
    const double f = kn * d * std::sqrt(d) + gn * std::sqrt(std::sqrt(d)) * v;
    return -std::max(0.0, f) / m_eff;
  };
  const double tc = 3.2 * std::pow(m_eff * m_eff / (kn * kn * v0), 0.2);  // Hertz time, estimate
  const double h = tc / 20000.0;
  double d = 0.0, v = v0, t = 0.0;
  do {
    const double k1d = v, k1v = acc(d, v);
    const double k2d = v + 0.5 * h * k1v, k2v = acc(d + 0.5 * h * k1d, v + 0.5 * h * k1v);
    const double k3d = v + 0.5 * h * k2v, k3v = acc(d + 0.5 * h * k2d, v + 0.5 * h * k2v);
    const double k4d = v + h * k3v, k4v = acc(d + h * k3d, v + h * k3v);
    const double dn = d + h / 6.0 * (k1d + 2 * k2d + 2 * k3d + k4d);
    const double vn = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (dn <= 0.0 && t > 0.0) {
      t += h * d / (d - dn);  // linear interpolation of the zero crossing
      return {-vn / v0, t};
    }
    d = dn;
    v = vn;
    t += h;
  } while (t < 100 * tc);
  return {};
}

// Two nominal spheres (d = 2 mm, rho = 2500) approaching along x at relative speed v0.
Outcome engine(double v0, double dt, const cw::ContactParams& law) {
  cw::Config c = cw::testing::free_space(dt);
  c.contact = law;
  const double r = 0.001, gap = 0.5 * v0 * dt * 3.3;  // touch within a few steps
  std::vector<Sphere> s{{0.02 - r - gap, 0.025, 0.025, 0.5 * v0},
                        {0.02 + r + gap, 0.025, 0.025, -0.5 * v0}};
  cw::Simulation sim(c, cw::testing::make_particles(s));
  std::uint64_t touching = 0, first = 0, last = 0;
  for (int k = 0; k < 10'000'000; ++k) {
    sim.step();
    if (sim.contacts() > 0) {
      if (touching == 0) first = sim.step_count();
      last = sim.step_count();
      ++touching;
    } else if (touching > 0) {
      break;
    }
  }
  const auto& p = sim.particles();
  // Contact from the first to the last step with overlap, +-1 step: the duration is resolved to
  // dt, so the tests use dt well below t_c / 100.
  return {(p.vx[1] - p.vx[0]) / v0, static_cast<double>(last - first + 1) * dt};
}

std::string sci(double x) {
  std::ostringstream o;
  o.precision(3);
  o << std::scientific << x;
  return o.str();
}

const double m_nominal = 2500.0 * std::numbers::pi * 0.002 * 0.002 * 0.002 / 6.0;

}  // namespace

class HeadOn : public ::testing::TestWithParam<double> {};

TEST_P(HeadOn, RestitutionAndDurationMatchTheOde) {
  const double v0 = GetParam();
  const cw::ContactParams law;
  const Outcome ref = ode(0.5 * m_nominal, law.kappa_n, law.gamma_n, v0);
  ASSERT_GT(ref.restitution, 0.85) << "reference ODE failed";
  ASSERT_LT(ref.restitution, 0.89);
  // At the default dt = 1 us (what runs use) and at a fine dt for the duration.
  const Outcome run = engine(v0, 1.0e-6, law);
  EXPECT_NEAR(run.restitution, ref.restitution, 0.005 * ref.restitution)
      << "v0 = " << v0 << " m/s, dt = 1 us";
  const double fine = ref.duration / 1234.5;  // not a divisor of t_c: steps do not fit it exactly
  const Outcome f = engine(v0, fine, law);
  EXPECT_NEAR(f.restitution, ref.restitution, 0.005 * ref.restitution) << "v0 = " << v0;
  EXPECT_NEAR(f.duration, ref.duration, 0.02 * ref.duration) << "v0 = " << v0 << " m/s";
  // The measured numbers, in the XML report (--gtest_output=xml).
  RecordProperty("e_ode", std::to_string(ref.restitution));
  RecordProperty("e_engine_dt1us", std::to_string(run.restitution));
  RecordProperty("e_engine_fine", std::to_string(f.restitution));
  RecordProperty("tc_ode_us", std::to_string(ref.duration * 1e6));
  RecordProperty("tc_engine_us", std::to_string(f.duration * 1e6));
}

INSTANTIATE_TEST_SUITE_P(ImpactSpeeds, HeadOn, ::testing::Values(0.1, 1.0, 10.0));

TEST(HeadOn, ReferenceMatchesDesignNumbers) {
  // docs/design.md §2: t_c ~ 84 us at 1 m/s, ~ 53 us at 10 m/s; e ~ 0.87.
  const cw::ContactParams law;
  const Outcome a = ode(0.5 * m_nominal, law.kappa_n, law.gamma_n, 1.0);
  const Outcome b = ode(0.5 * m_nominal, law.kappa_n, law.gamma_n, 10.0);
  EXPECT_NEAR(a.duration, 84e-6, 3e-6);
  EXPECT_NEAR(b.duration, 53e-6, 2e-6);
  // With the design's max(0, .) the contact never pulls: e = 0.8730. The "about 0.8695"
  // is the same ODE without the clamp (an attractive tail at the end of the contact).
  EXPECT_NEAR(a.restitution, 0.8730, 0.0005);
  EXPECT_NEAR(b.restitution, a.restitution, 1e-4) << "e of this law is speed-independent";
}

TEST(HeadOn, WithoutDampingKineticEnergyIsConserved) {
  cw::ContactParams law;
  law.gamma_n = 0.0;
  law.gamma_t = 0.0;
  for (double v0 : {0.1, 1.0, 10.0}) {
    // Verlet's energy error scales as (dt / t_c)^2: 1e-5 at the default dt, so t_c / 1000 here.
    const double dt = ode(0.5 * m_nominal, law.kappa_n, 0.0, v0).duration / 1000.0;
    const Outcome o = engine(v0, dt, law);
    // Equal masses: KE after / KE before = e^2.
    EXPECT_NEAR(o.restitution * o.restitution, 1.0, 1e-6) << "v0 = " << v0 << " m/s";
    RecordProperty("ke_ratio_minus_1_at_" + std::to_string(v0),
                   sci(o.restitution * o.restitution - 1.0));
  }
}

TEST(HeadOn, MomentumIsConservedExactlyAndForcesAreOpposite) {
  cw::Config c = cw::testing::free_space();
  std::vector<Sphere> s{{0.02, 0.025, 0.025, 0.3, 0.1, 0.0, 0, 0, 50.0, 0.0011},
                        {0.0221, 0.0251, 0.0249, -0.4, 0.0, 0.05, 10.0, 0, 0, 0.00095}};
  cw::Simulation sim(c, cw::testing::make_particles(s));
  const double px0 = sim.particles().mass[0] * sim.particles().vx[0] +
                     sim.particles().mass[1] * sim.particles().vx[1];
  bool touched = false;
  for (int k = 0; k < 400; ++k) {
    sim.step();
    const auto& p = sim.particles();  // a view refreshed by each call: fetch it after each step
    if (sim.contacts() > 0) {
      touched = true;
      EXPECT_EQ(p.fx[0], -p.fx[1]);
      EXPECT_EQ(p.fy[0], -p.fy[1]);
      EXPECT_EQ(p.fz[0], -p.fz[1]);
    }
  }
  ASSERT_TRUE(touched);
  const auto& p = sim.particles();
  EXPECT_NEAR(p.mass[0] * p.vx[0] + p.mass[1] * p.vx[1], px0, 1e-15 * std::abs(px0) + 1e-20);
}
