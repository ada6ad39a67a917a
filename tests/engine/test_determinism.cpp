// Determinism (issue 5): identical runs are bit-identical, also across thread counts (the force
// sums run in an order fixed by particle indices), and a run restarted from its state and
// contact history at any step continues bit-for-bit.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstdint>
#include <limits>
#include <memory>

#include "common/errors.hpp"
#include "helpers.hpp"
#include "integrator/simulation.hpp"
#include "run_helpers.hpp"

namespace cw = chutewave;

namespace {

cw::Config chute_cell() {
  cw::Config c;
  c.box = {0.016, 0.016, 0.016};
  c.walls.lo = cw::WallKind::flat_rough;
  c.walls.hi = cw::WallKind::bumpy_smooth;
  c.gravity = {0.0, -9.81, -2.0};
  return c;
}

void expect_identical(const cw::Particles& a, const cw::Particles& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.z, b.z);
  EXPECT_EQ(a.vx, b.vx);
  EXPECT_EQ(a.vy, b.vy);
  EXPECT_EQ(a.vz, b.vz);
  EXPECT_EQ(a.wx, b.wx);
  EXPECT_EQ(a.wy, b.wy);
  EXPECT_EQ(a.wz, b.wz);
}

using cw::testing::ThreadGuard;

// Two runs of the same start on 2 threads, the first with a tuning switch off, the second with
// it on; the switch is restored before the caller's assertions.
struct SwitchedRuns {
  std::unique_ptr<cw::Simulation> off, on;
};
SwitchedRuns run_off_and_on(bool& tuning_switch, const cw::Config& c, const cw::Particles& init,
                            std::uint64_t steps) {
  omp_set_num_threads(2);
  const bool saved = tuning_switch;
  SwitchedRuns r;
  tuning_switch = false;
  r.off = std::make_unique<cw::Simulation>(c, init);
  r.off->advance(steps);
  tuning_switch = true;
  r.on = std::make_unique<cw::Simulation>(c, init);
  r.on->advance(steps);
  tuning_switch = saved;
  return r;
}

// The reference of the thread tests: the same start, run on one thread.
cw::Particles run_on_one_thread(const cw::Config& c, const cw::Particles& init, int steps,
                                std::uint64_t* builds = nullptr) {
  omp_set_num_threads(1);
  cw::Simulation a(c, init);
  a.advance(static_cast<std::uint64_t>(steps));
  if (builds) *builds = a.neighbors().builds();
  EXPECT_GT(a.contacts(), 10) << "test setup: the packing should be colliding";
  return a.particles();
}

}  // namespace

TEST(Determinism, SameInputSameThreadsBitIdentical) {
  ThreadGuard g;
  const cw::Config c = chute_cell();
  const cw::Particles init = cw::testing::lattice(c.box, 0.00205, 1.5, 5, 0.02);
  omp_set_num_threads(2);
  cw::Simulation a(c, init), b(c, init);
  a.advance(1000);
  b.advance(1000);
  ASSERT_GT(a.contacts(), 10) << "test setup: the packing should be colliding";
  expect_identical(a.particles(), b.particles());
}

TEST(Determinism, OneAndTwoThreadsBitIdentical) {
  ThreadGuard g;
  const cw::Config c = chute_cell();
  const cw::Particles init = cw::testing::lattice(c.box, 0.00205, 1.5, 6, 0.02);
  std::uint64_t builds = 0;
  const cw::Particles one = run_on_one_thread(c, init, 1000, &builds);
  omp_set_num_threads(2);
  cw::Simulation b(c, init);
  b.advance(1000);
  EXPECT_GT(builds, 2u) << "test setup: the list should have been rebuilt";
  expect_identical(one, b.particles());
}

TEST(Determinism, UnequalThreadBlocksBitIdentical) {
  // The blocks follow the threads' measured speed (integrator/thread_blocks.hpp): start from a
  // split of 1 : 4, which the balancer then moves while the run goes on.
  ThreadGuard g;
  const cw::Config c = chute_cell();
  const cw::Particles init = cw::testing::lattice(c.box, 0.00205, 1.5, 6, 0.02);
  const cw::Particles one = run_on_one_thread(c, init, 1000);
  omp_set_num_threads(2);
  cw::Simulation b(c, init);
  const std::size_t n = init.size();
  b.thread_blocks().set_bounds({0, n / 5, n});
  b.advance(1000);
  expect_identical(one, b.particles());
}

// advance(n) keeps the threads in one parallel region from rebuild to rebuild
// (Simulation::run_steps); it must give the bits of n single steps, rebuilds included.
TEST(Determinism, AdvanceEqualsSingleStepsBitForBit) {
  ThreadGuard g;
  const cw::Config c = chute_cell();
  const cw::Particles init = cw::testing::lattice(c.box, 0.00205, 1.5, 6, 0.02);
  omp_set_num_threads(2);
  cw::Simulation runs(c, init), singles(c, init);
  runs.advance(1000);
  for (int k = 0; k < 1000; ++k) singles.step();
  EXPECT_GT(singles.neighbors().builds(), 2u) << "test setup: the list should have been rebuilt";
  EXPECT_GT(singles.contacts(), 10) << "test setup: the packing should be colliding";
  EXPECT_EQ(runs.step_count(), 1000u);
  EXPECT_EQ(runs.contacts(), singles.contacts());
  expect_identical(singles.particles(), runs.particles());
}

// A dilute packing: most particles touch nothing at a given step, and the force evaluation gives
// those their gravity and half kick in a vectorised pass first (tuning::free_particle_pass). It
// must not change a bit, for particles in flight, in collision or at a wall.
TEST(Determinism, FreeParticlePassLeavesResultsBitIdentical) {
  ThreadGuard g;
  const cw::Config c = chute_cell();
  const cw::Particles init = cw::testing::lattice(c.box, 0.0026, 1.5, 12, 0.05);
  const SwitchedRuns runs = run_off_and_on(cw::tuning::free_particle_pass, c, init, 1500);
  const cw::Simulation &plain = *runs.off, &split = *runs.on;
  ASSERT_GT(split.contacts(), 0) << "test setup: particles should be colliding";
  ASSERT_LT(4 * split.contacts(), static_cast<std::int64_t>(init.size()) / 2)
      << "test setup: most particles should touch nothing";
  EXPECT_NE(split.wall_loads().lo[2], 0.0) << "test setup: particles should touch a wall";
  expect_identical(plain.particles(), split.particles());
  const cw::Particles &a = plain.particles(), &b = split.particles();
  EXPECT_EQ(a.fx, b.fx);
  EXPECT_EQ(a.fy, b.fy);
  EXPECT_EQ(a.tz, b.tz);
  EXPECT_EQ(plain.contacts(), split.contacts());
}

// The skin adapts at every rebuild (tuning::adaptive_skin), so each list holds different pairs
// from those of a fixed skin and is rebuilt at other steps. Not a bit may change.
TEST(Determinism, AdaptiveSkinLeavesResultsBitIdentical) {
  ThreadGuard g;
  const cw::Config c = chute_cell();
  // Slow enough (0.3 m/s) that a list of the first skin outlasts the target.
  const cw::Particles init = cw::testing::lattice(c.box, 0.00205, 0.3, 8, 0.02);
  const SwitchedRuns runs = run_off_and_on(cw::tuning::adaptive_skin, c, init, 1500);
  const cw::Simulation &fixed = *runs.off, &adaptive = *runs.on;
  const double d = c.particles.diameter;
  ASSERT_EQ(fixed.neighbors().skin, cw::skin_fraction * d);
  ASSERT_LT(adaptive.neighbors().skin, 0.9 * cw::skin_fraction * d)
      << "test setup: the skin should have adapted";
  ASSERT_NE(adaptive.neighbors().builds(), fixed.neighbors().builds())
      << "test setup: the lists should have been rebuilt at other steps";
  ASSERT_GT(adaptive.contacts(), 10) << "test setup: the packing should be colliding";
  expect_identical(fixed.particles(), adaptive.particles());
  EXPECT_EQ(fixed.particles().fx, adaptive.particles().fx);
  EXPECT_EQ(fixed.particles().tz, adaptive.particles().tz);
  EXPECT_EQ(fixed.contacts(), adaptive.contacts());
}

TEST(Determinism, RestartFromStateAndHistoryContinuesBitForBit) {
  const cw::Config c = chute_cell();
  const cw::Particles init = cw::testing::lattice(c.box, 0.00205, 1.5, 8, 0.02);
  cw::Simulation full(c, init);
  cw::Simulation first(c, init);
  full.advance(1000);
  first.advance(777);  // an arbitrary step, not a rebuild step
  const auto hist = first.export_history();
  ASSERT_FALSE(hist.empty()) << "test setup: springs should be loaded at the restart";
  // What a checkpoint holds: the particles with forces and torques, the springs, the step.
  cw::Simulation resumed(c, first.particles(), /*initial_forces=*/false);
  resumed.set_step(first.step_count());
  resumed.import_history(hist);
  resumed.advance(1000 - 777);
  EXPECT_EQ(resumed.step_count(), full.step_count());
  expect_identical(full.particles(), resumed.particles());
  EXPECT_EQ(full.contacts(), resumed.contacts());
}

// Reading the particles of a non-const Simulation must not undo the sort: run_simulation once
// read N through the mutable accessor, and a run that never rebuilt (a jammed packing) then ran
// unsorted, 27 % slower on 1 thread and with one thread holding three times the other's pairs.
TEST(Determinism, ReadingParticlesKeepsTheStorageSorted) {
  const bool saved = cw::tuning::spatial_sort;
  cw::tuning::spatial_sort = true;
  const cw::Config c = chute_cell();
  cw::Simulation s(c, cw::testing::lattice(c.box, 0.00205, 1.5, 11, 0.05));
  ASSERT_FALSE(s.stored_in_original_order()) << "test setup: the constructor sorts";
  EXPECT_GT(s.particles().size(), 100u);
  EXPECT_FALSE(s.stored_in_original_order()) << "particles() must be a read-only view";
  s.edit_particles();
  EXPECT_TRUE(s.stored_in_original_order()) << "edit_particles() restores the original order";
  cw::tuning::spatial_sort = saved;
}

// Spatial sorting (issue 7) stores the particles in cell order at each rebuild; pair roles and
// sum orders follow the original indices, so a sorted run is bit-identical to an unsorted one,
// and the public view, history and contacts are in the original indices.
TEST(Determinism, SpatialSortingLeavesResultsBitIdentical) {
  ThreadGuard g;
  const cw::Config c = chute_cell();
  const cw::Particles init = cw::testing::lattice(c.box, 0.00205, 1.5, 11, 0.05);
  const SwitchedRuns runs = run_off_and_on(cw::tuning::spatial_sort, c, init, 1200);
  const cw::Simulation& plain = *runs.off;
  cw::Simulation& sorted = *runs.on;
  EXPECT_TRUE(plain.stored_in_original_order());
  EXPECT_FALSE(sorted.stored_in_original_order()) << "test setup: the packing should be sorted";
  EXPECT_GT(sorted.neighbors().builds(), 2u) << "test setup: the list should have been rebuilt";
  ASSERT_GT(sorted.contacts(), 10) << "test setup: the packing should be colliding";
  const cw::Simulation& ps = plain;
  const cw::Simulation& ss = sorted;
  expect_identical(ps.particles(), ss.particles());
  EXPECT_EQ(plain.contacts(), sorted.contacts());
  EXPECT_EQ(plain.max_overlap(), sorted.max_overlap());
  EXPECT_EQ(plain.kinetic_energy(), sorted.kinetic_energy());
  EXPECT_EQ(plain.elastic_energy(), sorted.elastic_energy());
  const cw::WallLoads a = plain.wall_loads(), b = sorted.wall_loads();
  EXPECT_EQ(a.lo, b.lo);
  EXPECT_EQ(a.hi, b.hi);
  const auto ha = plain.export_history(), hb = sorted.export_history();
  ASSERT_EQ(ha.size(), hb.size());
  for (std::size_t k = 0; k < ha.size(); ++k) {
    EXPECT_EQ(ha[k].i, hb[k].i) << "history entry " << k;
    EXPECT_EQ(ha[k].j, hb[k].j) << "history entry " << k;
    for (int m = 0; m < 3; ++m) EXPECT_EQ(ha[k].xi[m], hb[k].xi[m]) << "history entry " << k;
  }
  // Resume of a sorted run from what a checkpoint holds (original order) continues bit-for-bit.
  const bool saved = cw::tuning::spatial_sort;
  cw::tuning::spatial_sort = true;
  cw::Simulation resumed(c, ss.particles(), /*initial_forces=*/false);
  resumed.set_step(sorted.step_count());
  resumed.import_history(hb);
  resumed.advance(300);
  sorted.advance(300);
  cw::tuning::spatial_sort = saved;
  const cw::Simulation& rs = resumed;
  expect_identical(ss.particles(), rs.particles());
}

TEST(Guards, HugeTimeStepIsNumericalErrorNamingStepAndParticle) {
  cw::Config c = chute_cell();
  c.time.dt = 2.0e-4;  // above t_c: particles run through each other and the walls
  const cw::Particles init = cw::testing::lattice(c.box, 0.0022, 2.0, 9);
  cw::Simulation s(c, init);
  try {
    s.advance(2000);
    FAIL() << "expected NumericalError";
  } catch (const cw::NumericalError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("at step "), std::string::npos) << m;
    EXPECT_NE(m.find("particle "), std::string::npos) << m;
  }
}

TEST(Guards, ParticleDeepInWallIsNumericalError) {
  cw::Config c = chute_cell();
  c.gravity = {0, 0, 0};
  cw::Simulation s(c, cw::testing::make_particles({{0.008, 0.008, 0.0003}}));  // 0.35 d into lo
  try {
    s.step();
    FAIL() << "expected NumericalError";
  } catch (const cw::NumericalError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("overlap"), std::string::npos) << m;
    EXPECT_NE(m.find("step 1"), std::string::npos) << m;
  }
}

TEST(Guards, NaNInTheStateIsNumericalErrorNamingParticle) {
  cw::Config c = chute_cell();
  cw::Simulation s(c, cw::testing::make_particles({{0.004, 0.004, 0.004}, {0.01, 0.01, 0.01}}));
  s.advance(10);
  s.edit_particles().vy[1] = std::numeric_limits<double>::quiet_NaN();
  try {
    s.step();
    FAIL() << "expected NumericalError";
  } catch (const cw::NumericalError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("particle 1"), std::string::npos) << m;
    EXPECT_NE(m.find("not finite"), std::string::npos) << m;
    EXPECT_NE(m.find("step 11"), std::string::npos) << m;
  }
}

TEST(Guards, OverlapAboveTenPercentWarnsOnceAndRunContinues) {
  // Head-on at 30 m/s: Hertz peak overlap (5 m_eff v^2 / (4 kappa_n))^(2/5) = 0.21 d, between the
  // warning (0.1 d) and the failure bound (0.3 d).
  cw::Config c = cw::testing::free_space();
  cw::Simulation s(c, cw::testing::make_particles({{0.02 - 0.00101, 0.025, 0.025, 15.0},
                                                   {0.02 + 0.00101, 0.025, 0.025, -15.0}}));
  double peak = 0.0;
  for (int k = 0; k < 200; ++k) {
    s.step();
    peak = std::max(peak, s.max_overlap());
  }
  EXPECT_NEAR(peak / 0.002, 0.21, 0.02);
  ASSERT_EQ(s.warnings.size(), 1u) << "exactly one warning expected";
  EXPECT_NE(s.warnings[0].find("largest overlap"), std::string::npos) << s.warnings[0];
  EXPECT_LT(s.particles().vx[0], 0.0) << "the spheres should have bounced";
  // Within one advance() the run of steps ends at the step that crosses the bound, so the
  // warning names the same step.
  cw::Simulation at_once(c, cw::testing::make_particles({{0.02 - 0.00101, 0.025, 0.025, 15.0},
                                                         {0.02 + 0.00101, 0.025, 0.025, -15.0}}));
  at_once.advance(200);
  ASSERT_EQ(at_once.warnings.size(), 1u) << "exactly one warning expected";
  EXPECT_EQ(at_once.warnings[0], s.warnings[0]);
}

// The integrator keeps 1/m and 1/I (issue 7); a mass changed through edit_particles() must take
// effect at the next step. Two overlapping spheres push each other apart: doubling one's mass
// and inertia halves its change of velocity over a step (the forces are those of nearly the same
// positions); a stale inverse would leave it unchanged.
TEST(Integrator, MassEditedBetweenStepsTakesEffect) {
  cw::Config c = cw::testing::free_space();
  c.box = {0.016, 0.016, 0.016};
  const auto pair = cw::testing::make_particles({{0.007, 0.008, 0.008}, {0.00899, 0.008, 0.008}});
  cw::Simulation plain(c, pair), heavy(c, pair);
  heavy.edit_particles().mass[0] *= 2.0;
  heavy.edit_particles().inertia[0] *= 2.0;
  plain.step();
  heavy.step();
  const double dv_plain = plain.particles().vx[0], dv_heavy = heavy.particles().vx[0];
  ASSERT_LT(dv_plain, 0.0) << "the overlap pushes particle 0 towards -x";
  EXPECT_NEAR(dv_heavy / dv_plain, 0.5, 1e-3)  // the damping sees different speeds: 1.4e-4 off
      << "velocity change " << dv_heavy << " m/s with twice the mass, " << dv_plain
      << " m/s without: the integrator used a stale 1/m";
}

// The rebuild test compares displacements with a reference predicted before each drift, the
// centre of their bounding box (NeighborList::predicted_reference). A packing falling as a
// whole, even accelerating, must not rebuild however far it falls; one particle moving against
// the others must, once it has moved the skin relative to them (0.6 mm at the first skin,
// skin_fraction d = 0.3 d): the centre lies halfway between it and the others, so the test's
// bound, twice the largest distance from the centre, is their relative displacement itself. At
// 120 m/s the packing moves 0.12 mm a step: a prediction that lagged by a step would rebuild
// every step.
TEST(Integrator, RebuildsOnMotionRelativeToTheMeanFlowOnly) {
  cw::Config c = cw::testing::free_space();
  c.box = {0.016, 0.016, 0.016};
  c.gravity = {0.0, -9.81, 0.0};
  cw::Particles init = cw::testing::lattice(c.box, 0.004, 0.0, 1, 0.0);  // apart, at rest
  for (double& v : init.vy) v = -120.0;
  cw::Simulation falling(c, init);
  // The first step has no last step to extrapolate from (the reference stays at 0, 0.12 mm
  // off): one rebuild there at most.
  falling.step();
  const std::uint64_t after_first = falling.neighbors().builds();
  ASSERT_LE(after_first, 2u);
  falling.advance(2000);  // 240 mm down (15 periods), 1200 times the skin
  EXPECT_EQ(falling.neighbors().builds(), after_first)
      << "a uniformly falling packing rebuilt its list";
  EXPECT_NEAR(falling.particles().vy[0], -120.0 - 9.81 * 2001e-6, 1e-9);
  init.vx[0] = 0.5;  // 0.5 mm/ms across the others: the skin after 1200 steps
  const double skin_steps = cw::skin_fraction * c.particles.diameter / 0.5 / c.time.dt;
  ASSERT_GT(skin_steps, 200.0) << "test written for a first skin of several steps' motion";
  cw::Simulation drifting(c, init);
  drifting.advance(static_cast<std::uint64_t>(0.9 * skin_steps));
  EXPECT_EQ(drifting.neighbors().builds(), after_first) << "rebuilt before the skin was used up";
  drifting.advance(static_cast<std::uint64_t>(0.2 * skin_steps));
  EXPECT_EQ(drifting.neighbors().builds(), after_first + 1)
      << "no rebuild after the skin of relative motion";
}

// One particle drifts across resting ones at 0.5 m/s, so that a list lasts skin / 0.5 m/s
// = 1200 steps at the first skin of 0.3 d = 0.6 mm. Each rebuild moves the skin by the square root
// of (target_list_steps / steps lasted), at most a factor 2: 0.3 mm, 0.15 mm, 0.087 mm, ...
// converging on the 0.05 mm that lasts 100 steps (within 3 % after about 2800 steps).
TEST(Integrator, AdaptiveSkinSettlesWhereAListLastsTheTargetSteps) {
  cw::Config c = cw::testing::free_space();
  c.box = {0.016, 0.016, 0.016};
  cw::Particles init = cw::testing::lattice(c.box, 0.004, 0.0, 1, 0.0);  // apart, at rest
  const double v = 0.5;                                                  // m/s
  init.vx[0] = v;
  const double d = c.particles.diameter;
  ASSERT_EQ(cw::target_list_steps, 100u) << "test written for a target of 100 steps";
  cw::Simulation drifting(c, init);
  drifting.advance(4000);
  // The skin used up after target_list_steps: skin = v dt target_list_steps.
  const double settled = v * static_cast<double>(cw::target_list_steps) * c.time.dt;
  EXPECT_NEAR(drifting.neighbors().skin, settled, 0.03 * settled)
      << "skin " << drifting.neighbors().skin / d << " d after " << drifting.neighbors().builds()
      << " builds";
  const std::uint64_t builds = drifting.neighbors().builds();
  drifting.advance(1000);  // about ten lists of 100 steps each
  EXPECT_GE(drifting.neighbors().builds() - builds, 9u);
  EXPECT_LE(drifting.neighbors().builds() - builds, 11u);
}

// A packing at rest with gaps of 0.01 d: every neighbour pair is listed and none touches, and
// no displacement ever uses up the skin. After twice target_list_steps the list is rebuilt with
// half the skin, and again each twice target_list_steps: 0.15 d, 0.075 d, 0.0375 d, then the
// smallest, 0.02 d (a build is worth it while the next skin is 30 % smaller), where it stays. A
// packing whose pairs are few (the lattice 2 d apart) keeps its list and skin.
TEST(Integrator, AdaptiveSkinShrinksForAPackingAtRest) {
  cw::Config c = cw::testing::free_space();
  c.box = {0.016, 0.016, 0.016};
  const double d = c.particles.diameter;
  cw::Simulation still(c, cw::testing::lattice(c.box, 1.01 * d, 0.0, 1, 0.0));
  const std::uint64_t first = still.neighbors().builds();
  ASSERT_GT(still.neighbors().size(), 2 * still.particles().size()) << "test setup: pairs listed";
  still.advance(2 * cw::target_list_steps - 1);
  EXPECT_EQ(still.neighbors().builds(), first) << "rebuilt before twice the target";
  still.advance(1);
  EXPECT_EQ(still.neighbors().builds(), first + 1);
  EXPECT_DOUBLE_EQ(still.neighbors().skin, 0.5 * cw::skin_fraction * d);
  still.advance(2 * cw::target_list_steps);
  EXPECT_EQ(still.neighbors().builds(), first + 2);
  EXPECT_DOUBLE_EQ(still.neighbors().skin, 0.25 * cw::skin_fraction * d);
  still.advance(10 * cw::target_list_steps);
  EXPECT_EQ(still.neighbors().builds(), first + 4)
      << "the skin halves down to the smallest, then stays";
  EXPECT_DOUBLE_EQ(still.neighbors().skin, cw::smallest_skin_fraction * d);
  EXPECT_EQ(still.contacts(), 0);
  cw::Simulation sparse(c, cw::testing::lattice(c.box, 2.0 * d, 0.0, 1, 0.0));
  sparse.advance(4 * cw::target_list_steps);
  EXPECT_EQ(sparse.neighbors().builds(), 1u);
  EXPECT_EQ(sparse.neighbors().skin, cw::skin_fraction * d);
}
