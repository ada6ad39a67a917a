// Observables of docs/design.md §3 on hand-built particle sets whose answers are known in closed
// form.
#include "observables/observables.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace chutewave {
namespace {

constexpr double pi = std::numbers::pi;

// Adds one particle with every field set (the observables read mass, radius, x, v, omega).
void add(Particles& p, double x, double y, double z, double vx, double vy, double vz,
         double m = 1.0, double r = 0.001) {
  for (auto* v : {&p.wx, &p.wy, &p.wz, &p.fx, &p.fy, &p.fz, &p.tx, &p.ty, &p.tz, &p.inertia})
    v->push_back(0.0);
  p.x.push_back(x), p.y.push_back(y), p.z.push_back(z);
  p.vx.push_back(vx), p.vy.push_back(vy), p.vz.push_back(vz);
  p.mass.push_back(m), p.radius.push_back(r);
}

TEST(Series, CentreOfMassMeanVelocityKineticEnergyAreMassWeighted) {
  Particles p;
  add(p, 0.01, 0.02, 0.01, 1.0, -2.0, 0.0, 1.0);
  add(p, 0.03, 0.02, 0.04, -1.0, -4.0, 2.0, 3.0);
  const Box box{0.05, 0.05, 0.05};
  const SeriesRow row = measure_series(0.25, p, box, OutputSpec{}, 0.002, WallLoads{}, 7, 0.05);
  EXPECT_DOUBLE_EQ(row.t, 0.25);
  // com = (1*x1 + 3*x2)/4
  EXPECT_DOUBLE_EQ(row.com[0], (0.01 + 3 * 0.03) / 4);
  EXPECT_DOUBLE_EQ(row.com[1], 0.02);
  EXPECT_DOUBLE_EQ(row.com[2], (0.01 + 3 * 0.04) / 4);
  EXPECT_DOUBLE_EQ(row.vel[0], (1.0 - 3.0) / 4);
  EXPECT_DOUBLE_EQ(row.vel[1], (-2.0 - 12.0) / 4);
  EXPECT_DOUBLE_EQ(row.vel[2], 6.0 / 4);
  EXPECT_DOUBLE_EQ(row.ke, 0.5 * (1 + 4) + 0.5 * 3 * (1 + 16 + 4));
  // Fluctuations about U = (-0.5, -3.5, 1.5): particle 1 (1.5, 1.5, -1.5), particle 2
  // (-0.5, -0.5, 0.5); T = (1*6.75 + 3*0.75) / (3*4) = 0.75.
  EXPECT_NEAR(row.temperature, 0.75, 1e-15);
  EXPECT_EQ(row.contacts, 7);
  EXPECT_DOUBLE_EQ(row.max_overlap, 0.05);
}

TEST(Series, KineticEnergySplitsIntoMeanFlowAndTemperature) {
  // ke = M |U|^2 / 2 + (3/2) M T holds exactly for mass-weighted averages (König's theorem).
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0), m(0.5, 2.0), z(0.0, 0.05);
  Particles p;
  for (int i = 0; i < 500; ++i)
    add(p, z(rng), z(rng), z(rng), u(rng), -30.0 + u(rng), u(rng), m(rng));
  const SeriesRow row =
      measure_series(0.0, p, Box{0.05, 0.05, 0.05}, OutputSpec{}, 0.002, WallLoads{}, 0, 0.0);
  double mass = 0.0;
  for (double mi : p.mass) mass += mi;
  const double u2 = row.vel[0] * row.vel[0] + row.vel[1] * row.vel[1] + row.vel[2] * row.vel[2];
  EXPECT_NEAR(row.ke, 0.5 * mass * u2 + 1.5 * mass * row.temperature, 1e-12 * row.ke);
  // Uniform(-1, 1) per component has variance 1/3: T is close to 1/3, far from the 900 of vy^2.
  EXPECT_NEAR(row.temperature, 1.0 / 3.0, 0.05);
}

TEST(Series, WallLayerTemperaturesUseOnlyTheirSlabAndTheSlabsOwnMean) {
  OutputSpec out;
  out.wall_layer = 0.004;
  const Box box{0.05, 0.05, 0.05};
  Particles p;
  // lo slab (z <= 4 mm): mean vy = -10, vx = +-a: T_lo = a^2 / 3 with a = 0.3.
  add(p, 0.01, 0.01, 0.001, 0.3, -10.0, 0.0);
  add(p, 0.02, 0.01, 0.0039, -0.3, -10.0, 0.0);
  // hi slab (z >= 46 mm): mean vy = -20, vz = +-b: T_hi = b^2 / 3 with b = 0.6.
  add(p, 0.01, 0.01, 0.049, 0.0, -20.0, 0.6);
  add(p, 0.02, 0.02, 0.0461, 0.0, -20.0, -0.6);
  // Bulk particles, far from both walls, with very different velocities: excluded from both.
  add(p, 0.01, 0.01, 0.025, 5.0, 3.0, -4.0);
  add(p, 0.01, 0.01, 0.0045, -5.0, 3.0, 4.0);
  const SeriesRow row = measure_series(0.0, p, box, out, 0.002, WallLoads{}, 0, 0.0);
  EXPECT_NEAR(row.temperature_lo, 0.09 / 3.0, 1e-15) << "lo slab must hold exactly 2 particles";
  EXPECT_NEAR(row.temperature_hi, 0.36 / 3.0, 1e-15) << "hi slab must hold exactly 2 particles";
  EXPECT_GT(row.temperature, 5.0) << "whole-box T includes the differing slab means and bulk";
}

TEST(Series, EmptySlabReportsZeroAndWallLoadsPassThrough) {
  Particles p;
  add(p, 0.01, 0.01, 0.025, 1.0, 2.0, 3.0);
  WallLoads loads;
  loads.lo = {1.0, -2.0, 3.5};
  loads.hi = {0.0, 4.0, -3.5};
  const SeriesRow row =
      measure_series(0.0, p, Box{0.05, 0.05, 0.05}, OutputSpec{}, 0.002, loads, 0, 0.0);
  EXPECT_EQ(row.temperature_lo, 0.0);
  EXPECT_EQ(row.temperature_hi, 0.0);
  EXPECT_EQ(row.temperature, 0.0) << "a single particle has no fluctuation";
  EXPECT_EQ(row.wall_force_lo, loads.lo);
  EXPECT_EQ(row.wall_force_hi, loads.hi);
}

TEST(SphereSlab, WholeHalfAndCapVolumes) {
  const double r = 0.001, zc = 0.01;
  EXPECT_NEAR(sphere_slab_volume(zc, r, 0.0, 1.0), 4.0 / 3.0 * pi * r * r * r, 1e-24);
  EXPECT_NEAR(sphere_slab_volume(zc, r, zc, 1.0), 2.0 / 3.0 * pi * r * r * r, 1e-24);
  // Spherical cap of height h: pi h^2 (3r - h) / 3.
  const double h = 0.3 * r;
  const double cap = pi * h * h * (3 * r - h) / 3;
  EXPECT_NEAR(sphere_slab_volume(zc, r, zc + r - h, 1.0), cap, 1e-13 * cap);
  EXPECT_EQ(sphere_slab_volume(zc, r, zc + r, 1.0), 0.0);
  EXPECT_EQ(sphere_slab_volume(zc, r, 0.0, zc - r), 0.0);
}

TEST(Profiles, SolidFractionConservesTheTotalSphereVolume) {
  // Bins of 0.5 mm, much narrower than d = 2 mm, so most spheres span several bins.
  const Box box{0.01, 0.01, 0.01};
  ProfileAccumulator acc(box, 20);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> xy(0.0, 0.01), z(0.0011, 0.0089), r(0.0009, 0.0011);
  Particles p;
  double volume = 0.0;
  for (int i = 0; i < 50; ++i) {
    const double ri = r(rng);
    add(p, xy(rng), xy(rng), z(rng), 0, 0, 0, 1.0, ri);
    volume += 4.0 / 3.0 * pi * ri * ri * ri;
  }
  acc.add(p);
  const ProfileWindow w = acc.take_window(0.1);
  ASSERT_EQ(w.phi.size(), 20u);
  double sum = 0.0;
  for (double phi : w.phi) sum += phi * box.lx * box.ly * box.lz / 20;
  EXPECT_NEAR(sum, volume, 1e-12 * volume);
  EXPECT_EQ(w.t, 0.1);
}

TEST(Profiles, SphereAcrossABinEdgeSplitsByCapVolumes) {
  const Box box{0.01, 0.01, 0.01};
  ProfileAccumulator acc(box, 10);  // 1 mm bins
  Particles p;
  const double r = 0.001, zc = 0.0053;  // spans bins 4 (4-5 mm), 5 (5-6 mm), 6 (6-7 mm)
  add(p, 0.005, 0.005, zc, 0, 0, 0, 1.0, r);
  acc.add(p);
  const ProfileWindow w = acc.take_window(1.0);
  const double bin_volume = 1e-4 * 1e-3;
  const auto cap = [&](double h) { return pi * h * h * (3 * r - h) / 3; };
  EXPECT_NEAR(w.phi[4] * bin_volume, cap(0.0007), 1e-22);
  EXPECT_NEAR(w.phi[6] * bin_volume, cap(0.0003), 1e-22);
  EXPECT_NEAR(w.phi[5] * bin_volume, 4.0 / 3.0 * pi * r * r * r - cap(0.0007) - cap(0.0003), 1e-22);
  EXPECT_EQ(w.phi[3], 0.0);
  EXPECT_EQ(w.phi[7], 0.0);
}

TEST(Profiles, VelocityAndTemperatureAreWindowAveragesAboutEachSamplesBinMean) {
  const Box box{0.01, 0.01, 0.01};
  ProfileAccumulator acc(box, 2);  // bins [0, 5 mm), [5, 10 mm]
  // Sample 1: bin 0 moves rigidly at vy = -1; sample 2 at vy = -3. The window mean is -2 and,
  // because fluctuations are taken about each sample's own bin mean, T = 0 (the flow's
  // acceleration during the window is not temperature).
  for (double vy : {-1.0, -3.0}) {
    Particles p;
    add(p, 0.002, 0.002, 0.002, 0.0, vy, 0.0);
    add(p, 0.007, 0.002, 0.003, 0.0, vy, 0.0);
    // Bin 1: vx = +-0.6 about zero, masses 1 and 2 (mean vx = -0.2 mass-weighted).
    add(p, 0.002, 0.002, 0.007, 0.6, 0.0, 0.0, 1.0);
    add(p, 0.006, 0.006, 0.008, -0.6, 0.0, 0.0, 2.0);
    acc.add(p);
  }
  EXPECT_EQ(acc.samples, 2);
  const ProfileWindow w = acc.take_window(0.2);
  EXPECT_DOUBLE_EQ(w.vy[0], -2.0);
  EXPECT_NEAR(w.temperature[0], 0.0, 1e-30);
  EXPECT_DOUBLE_EQ(w.vy[1], 0.0);
  // about U = -0.2: 1*(0.8)^2 + 2*(0.4)^2 = 0.96 per sample; T = 2*0.96 / (3 * 2*3).
  EXPECT_NEAR(w.temperature[1], 2 * 0.96 / 18.0, 1e-15);
  // The window resets: the next one starts from nothing.
  EXPECT_EQ(acc.samples, 0);
  const ProfileWindow empty = acc.take_window(0.3);
  EXPECT_EQ(empty.phi[0], 0.0);
  EXPECT_EQ(empty.vy[0], 0.0);
}

TEST(Profiles, AccumulatorWithoutBinsRefusesSamples) {
  Particles p;
  add(p, 0.01, 0.01, 0.01, 0, 0, 0);
  ProfileAccumulator none;
  EXPECT_THROW(none.add(p), std::logic_error);
  EXPECT_THROW(ProfileAccumulator(Box{}, 0), std::invalid_argument);
}

TEST(Profiles, ZEdgesSpanTheGap) {
  ProfileAccumulator acc(Box{0.05, 0.05, 0.05}, OutputSpec{});
  const auto e = acc.z_edges();
  ASSERT_EQ(e.size(), 26u);
  EXPECT_EQ(e.front(), 0.0);
  EXPECT_DOUBLE_EQ(e.back(), 0.05);
  EXPECT_DOUBLE_EQ(e[1], 0.002);
}

TEST(Snapshot, RowMajorCopyOfTheState) {
  Particles p;
  add(p, 1, 2, 3, 4, 5, 6, 1.0, 0.5);
  add(p, 7, 8, 9, 10, 11, 12, 1.0, 0.25);
  p.wx[1] = 13, p.wy[1] = 14, p.wz[1] = 15;
  const Snapshot s = take_snapshot(0.5, p);
  EXPECT_EQ(s.t, 0.5);
  EXPECT_EQ(s.position, (std::vector<double>{1, 2, 3, 7, 8, 9}));
  EXPECT_EQ(s.velocity, (std::vector<double>{4, 5, 6, 10, 11, 12}));
  EXPECT_EQ(s.omega, (std::vector<double>{0, 0, 0, 13, 14, 15}));
  EXPECT_EQ(s.radius, (std::vector<double>{0.5, 0.25}));
}

}  // namespace
}  // namespace chutewave
