// The time steps of the dt convergence study (issue 36; docs/engine.md, "The time step"): the
// head-on restitution and contact time against the contact ODE, and the energy balance of a
// closed elastic packing, at dt = 1, 2, 4 and 5 us.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "contact/head_on_collision.hpp"
#include "helpers.hpp"
#include "integrator/simulation.hpp"

namespace cw = chutewave;
using cw::testing::Sphere;

namespace {

struct Collision {
  double restitution = 0.0, duration = 0.0;
};

// The law's own restitution and contact time: contact/head_on_collision.hpp integrates the
// contact ODE with RK4 at ~2e4 steps a contact (the engine's steps do not enter).
Collision contact_ode(double m_eff, const cw::ContactParams& law, double v0) {
  const cw::HeadOnCollision h = cw::head_on_collision(m_eff, law.kappa_n, law.gamma_n, v0);
  return {h.restitution, h.duration};
}

// Two nominal spheres meeting head-on at v0 through the whole engine at step dt. The contact
// time is counted in steps with overlap, so it is known to +-dt.
Collision engine_collision(double v0, double dt) {
  cw::Config c = cw::testing::free_space(dt);
  const double r = 0.001, gap = 0.5 * v0 * dt * 3.3;
  std::vector<Sphere> s{{0.02 - r - gap, 0.025, 0.025, 0.5 * v0},
                        {0.02 + r + gap, 0.025, 0.025, -0.5 * v0}};
  cw::Simulation sim(c, cw::testing::make_particles(s));
  std::uint64_t steps = 0;
  for (int k = 0; k < 1'000'000; ++k) {
    sim.step();
    if (sim.contacts() > 0)
      ++steps;
    else if (steps > 0)
      break;
  }
  const auto& p = sim.particles();
  return {(p.vx[1] - p.vx[0]) / v0, static_cast<double>(steps) * dt};
}

const double m_nominal = 2500.0 * std::numbers::pi * 0.002 * 0.002 * 0.002 / 6.0;

struct StepCase {
  double dt, v0;
};

std::string name(const ::testing::TestParamInfo<StepCase>& i) {
  return "dt" + std::to_string(static_cast<int>(i.param.dt * 1e6)) + "us_v" +
         std::to_string(static_cast<int>(i.param.v0)) + "mps";
}

}  // namespace

class StudyTimeStep : public ::testing::TestWithParam<StepCase> {};

// Velocity Verlet resolves a Hertz contact of t_c = 53-84 us with 10-17 steps at 5 us: the
// rebound speed is still the law's to 0.2 %, the duration to one step.
TEST_P(StudyTimeStep, HeadOnRestitutionAndContactTimeAreTheLaws) {
  const auto [dt, v0] = GetParam();
  const Collision ref = contact_ode(0.5 * m_nominal, cw::ContactParams{}, v0);
  const Collision got = engine_collision(v0, dt);
  EXPECT_NEAR(got.restitution, ref.restitution, 0.002 * ref.restitution)
      << "dt = " << dt * 1e6 << " us, v0 = " << v0 << " m/s: restitution " << got.restitution
      << ", the law's " << ref.restitution;
  EXPECT_NEAR(got.duration, ref.duration, dt + 0.01 * ref.duration)
      << "dt = " << dt * 1e6 << " us, v0 = " << v0 << " m/s: contact time " << got.duration * 1e6
      << " us, the law's " << ref.duration * 1e6 << " us";
  RecordProperty("e_law", std::to_string(ref.restitution));
  RecordProperty("e_engine", std::to_string(got.restitution));
  RecordProperty("tc_law_us", std::to_string(ref.duration * 1e6));
  RecordProperty("tc_engine_us", std::to_string(got.duration * 1e6));
}

INSTANTIATE_TEST_SUITE_P(Grid, StudyTimeStep,
                         ::testing::Values(StepCase{1e-6, 1.0}, StepCase{2e-6, 1.0},
                                           StepCase{4e-6, 1.0}, StepCase{5e-6, 1.0},
                                           StepCase{1e-6, 10.0}, StepCase{2e-6, 10.0},
                                           StepCase{4e-6, 10.0}, StepCase{5e-6, 10.0}),
                         name);

namespace {

// A closed packing (walls in z, periodic in x and y, no gravity) of ~700 spheres colliding at
// up to 1 m/s, elastic and frictionless: kinetic plus elastic energy is conserved by the law, so
// what changes over 20 ms is the integrator's error.
double energy_drift(double dt) {
  cw::Config c = cw::testing::free_space(dt);
  c.box = {0.02, 0.02, 0.02};
  c.contact.gamma_n = 0.0;
  c.contact.gamma_t = 0.0;
  c.contact.mu = 0.0;
  cw::Simulation sim(c, cw::testing::lattice(c.box, 0.00205, 1.0, 11, 0.02));
  const double e0 = sim.kinetic_energy() + sim.elastic_energy();
  const auto steps = static_cast<int>(std::lround(0.02 / dt));
  for (int k = 0; k < steps; ++k) sim.step();
  return (sim.kinetic_energy() + sim.elastic_energy() - e0) / e0;
}

}  // namespace

TEST(StudyTimeStep, ClosedElasticPackingKeepsItsEnergy) {
  std::vector<double> drift;
  for (double dt : {1e-6, 2e-6, 4e-6, 5e-6}) {
    drift.push_back(energy_drift(dt));
    RecordProperty("relative_energy_change_dt" + std::to_string(static_cast<int>(dt * 1e6)) + "us",
                   std::to_string(drift.back()));
  }
  for (std::size_t k = 0; k < drift.size(); ++k)
    EXPECT_LT(std::abs(drift[k]), 1e-3)
        << "dt index " << k << ": relative energy change " << drift[k];
}
