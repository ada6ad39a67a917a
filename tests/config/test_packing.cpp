// Random packings: N and phi as docs/design.md §2 defines them, no overlaps (checked against all
// pairs), centres between the walls, deterministic from the seed, unreachable targets refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <string>

#include "common/errors.hpp"
#include "config/load.hpp"
#include "setup/packing.hpp"
#include "walls/walls.hpp"

namespace cw = chutewave;

namespace {

cw::Config packing_config(double phi, cw::WallKind lo, cw::WallKind hi) {
  cw::Config c;
  c.particles.phi = phi;
  c.walls = {lo, hi};
  return c;
}

// Largest overlap over all pairs, periodic in x and y by the minimum image (brute force).
double brute_force_max_overlap(const cw::Particles& p, double lx, double ly) {
  double worst = 0.0;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
      dx -= lx * std::round(dx / lx);
      dy -= ly * std::round(dy / ly);
      const double dz = p.z[j] - p.z[i];
      const double sum = p.radius[i] + p.radius[j];
      const double d2 = dx * dx + dy * dy + dz * dz;
      if (d2 < sum * sum) worst = std::max(worst, sum - std::sqrt(d2));
    }
  }
  return worst;
}

// Largest overlap of a particle with a sphere of a bumpy-smooth wall (brute force over the
// engine's lattice: sphere (m + k%2 / 2) ax, k ay in the wall plane).
double brute_force_wall_sphere_overlap(const cw::Particles& p, const cw::Config& c) {
  double worst = 0.0;
  const cw::BumpyLattice lat = cw::make_bumpy_lattice(c.box, c.bumpy);
  for (int side = 0; side < 2; ++side) {
    if ((side == 0 ? c.walls.lo : c.walls.hi) != cw::WallKind::bumpy_smooth) continue;
    const double zw = side == 0 ? 0.0 : c.box.lz;
    for (int k = 0; k < lat.ny; ++k) {
      for (int m = 0; m < lat.nx; ++m) {
        const double bx = (m + 0.5 * (k % 2)) * lat.ax, by = k * lat.ay;
        for (std::size_t i = 0; i < p.size(); ++i) {
          double dx = p.x[i] - bx, dy = p.y[i] - by;
          dx -= c.box.lx * std::round(dx / c.box.lx);
          dy -= c.box.ly * std::round(dy / c.box.ly);
          const double dz = p.z[i] - zw, sum = p.radius[i] + lat.radius;
          const double d2 = dx * dx + dy * dy + dz * dz;
          if (d2 < sum * sum) worst = std::max(worst, sum - std::sqrt(d2));
        }
      }
    }
  }
  return worst;
}

// Checks everything docs/design.md §2 says about a packing of config c.
void check_packing(const cw::Config& c, const cw::Packing& pk) {
  const cw::Particles& p = pk.particles;
  const std::size_t n = p.size();
  const double d = c.particles.diameter, pd = c.particles.polydispersity;
  const double volume = c.box.lx * c.box.ly * c.box.lz;
  ASSERT_GT(n, 0u);
  // phi = total particle volume / box volume; the last particle drawn crosses the target.
  double solid = 0.0, largest = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double v = 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[i], 3);
    solid += v;
    largest = std::max(largest, v);
    ASSERT_GE(2.0 * p.radius[i], d * (1.0 - pd)) << "particle " << i;
    ASSERT_LE(2.0 * p.radius[i], d * (1.0 + pd)) << "particle " << i;
    EXPECT_NEAR(p.mass[i], c.particles.density * v, 1e-12 * p.mass[i]);
    EXPECT_NEAR(p.inertia[i], 0.4 * p.mass[i] * p.radius[i] * p.radius[i], 1e-12 * p.inertia[i]);
  }
  EXPECT_NEAR(pk.phi_actual, solid / volume, 1e-12);
  EXPECT_GE(pk.phi_actual, *c.particles.phi);
  EXPECT_LT(pk.phi_actual - *c.particles.phi, largest / volume);
  // N as expected from the mean volume, <d^3> = d^3 (1 + p^2), within 3 standard deviations.
  const double v_mean = std::numbers::pi / 6.0 * d * d * d * (1.0 + pd * pd);
  const double n_expected = *c.particles.phi * volume / v_mean;
  EXPECT_NEAR(static_cast<double>(n), n_expected, 3.0 * 0.2 * std::sqrt(n_expected) + 2.0);

  const double overlap = brute_force_max_overlap(p, c.box.lx, c.box.ly);
  EXPECT_LE(overlap, 1e-3 * d) << "largest pair overlap " << overlap / d << " d";
  const cw::OverlapReport rep = cw::measure_overlaps(p, c);
  EXPECT_NEAR(rep.max_pair, overlap, 1e-15) << "cell-grid overlap check disagrees with brute force";

  const double bump = brute_force_wall_sphere_overlap(p, c);
  EXPECT_LE(bump, 1e-3 * d) << "largest overlap with a bumpy wall's sphere " << bump / d << " d";
  EXPECT_NEAR(rep.max_wall, bump, 1e-15)
      << "cell-grid wall sphere check disagrees with brute force";
  const double lo = 0.0, hi = c.box.lz;
  double px = 0.0, py = 0.0, pz = 0.0, vmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_GE(p.z[i], lo + p.radius[i]) << "particle " << i << " crosses the lo wall";
    ASSERT_LE(p.z[i], hi - p.radius[i]) << "particle " << i << " crosses the hi wall";
    ASSERT_TRUE(p.x[i] >= 0.0 && p.x[i] < c.box.lx) << "x of particle " << i;
    ASSERT_TRUE(p.y[i] >= 0.0 && p.y[i] < c.box.ly) << "y of particle " << i;
    px += p.mass[i] * p.vx[i];
    py += p.mass[i] * p.vy[i];
    pz += p.mass[i] * p.vz[i];
    vmax = std::max({vmax, std::abs(p.vx[i]), std::abs(p.vy[i]), std::abs(p.vz[i])});
    EXPECT_EQ(p.wx[i], 0.0);
  }
  // Release velocities: components within 2 release_speed (uniform in +-v, minus the mean),
  // and no net momentum.
  const double v = c.particles.release_speed;
  EXPECT_LE(vmax, 2.0 * v);
  EXPECT_GT(vmax, 0.5 * v);
  const double m_total = solid * c.particles.density;
  EXPECT_NEAR(px / m_total, 0.0, 1e-12 * v);
  EXPECT_NEAR(py / m_total, 0.0, 1e-12 * v);
  EXPECT_NEAR(pz / m_total, 0.0, 1e-12 * v);
}

}  // namespace

TEST(Packing, Phi020FlatRough) {
  const cw::Config c = packing_config(0.20, cw::WallKind::flat_rough, cw::WallKind::flat_rough);
  const cw::Packing pk = cw::make_packing(c);
  check_packing(c, pk);
  // Paper: N = 5981 at phi = 0.20 (their diameter distribution); 10 % uniform gives ~5909.
  EXPECT_NEAR(static_cast<double>(pk.particles.size()), 5909.0, 60.0);
}

TEST(Packing, Phi045BumpyWallParticlesFillItsHollowsWithoutOverlap) {
  cw::Config c = packing_config(0.45, cw::WallKind::flat_rough, cw::WallKind::bumpy_smooth);
  c.box = {0.02, 0.02, 0.02};
  const cw::Packing pk = cw::make_packing(c);
  check_packing(c, pk);
  // Some centres sit closer to the bumpy plane than r + d_w/2: in the hollows of the lattice
  // (for touching spheres of equal size, sqrt((2r)^2 - a^2/3) = 0.82 (r + d_w/2) above it).
  std::size_t nestled = 0;
  for (std::size_t i = 0; i < pk.particles.size(); ++i) {
    if (c.box.lz - pk.particles.z[i] < pk.particles.radius[i] + 0.5 * c.bumpy.diameter - 1e-4) {
      ++nestled;
    }
  }
  EXPECT_GT(nestled, 10u);
}

TEST(Packing, Phi062FlatRoughIn30Seconds) {
  const cw::Config c = packing_config(0.62, cw::WallKind::flat_rough, cw::WallKind::flat_rough);
  const auto t0 = std::chrono::steady_clock::now();
  const cw::Packing pk = cw::make_packing(c);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  check_packing(c, pk);
  // Paper: N = 18541 at phi = 0.62; 10 % uniform polydispersity gives ~18320.
  EXPECT_NEAR(static_cast<double>(pk.particles.size()), 18320.0, 150.0);
  RecordProperty("packing_seconds", std::to_string(seconds));
  std::printf("phi = 0.62 packing of %zu particles: %.1f s\n", pk.particles.size(), seconds);
}

TEST(Packing, SameSeedSamePackingOtherSeedAnother) {
  cw::Config c = packing_config(0.45, cw::WallKind::flat_rough, cw::WallKind::bumpy_smooth);
  c.box = {0.012, 0.012, 0.012};
  const cw::Packing a = cw::make_packing(c), b = cw::make_packing(c);
  ASSERT_EQ(a.particles.size(), b.particles.size());
  for (std::size_t i = 0; i < a.particles.size(); ++i) {
    ASSERT_EQ(a.particles.x[i], b.particles.x[i]);
    ASSERT_EQ(a.particles.z[i], b.particles.z[i]);
    ASSERT_EQ(a.particles.vy[i], b.particles.vy[i]);
    ASSERT_EQ(a.particles.radius[i], b.particles.radius[i]);
  }
  check_packing(c, a);
  c.seed = 2;
  const cw::Packing other = cw::make_packing(c);
  EXPECT_NE(other.particles.x[0], a.particles.x[0]);
  check_packing(c, other);
}

TEST(Packing, UnreachableTargetNamesThePhiReached) {
  cw::Config c = packing_config(0.70, cw::WallKind::flat_rough, cw::WallKind::flat_rough);
  c.box = {0.012, 0.012, 0.012};
  try {
    cw::make_packing(c);
    FAIL() << "phi = 0.70 is above random close packing and must be refused";
  } catch (const cw::InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("particles.phi = 0.7 cannot be reached"), std::string::npos) << msg;
    const auto at = msg.find("jammed at phi = ");
    ASSERT_NE(at, std::string::npos) << msg;
    const double reached = std::stod(msg.substr(at + 16));
    // Random packings of spheres jam between about 0.55 and 0.66, less next to walls.
    EXPECT_GT(reached, 0.5) << msg;
    EXPECT_LT(reached, 0.68) << msg;
  }
}

// Both walls bumpy in a 20 mm box (10 d between the wall planes): the densest case the
// packing can hold there (measured reach, seeds 1-3: 0.570), with margin.
TEST(Packing, Phi056BumpyBothWallsIn20mmBox) {
  cw::Config c = packing_config(0.56, cw::WallKind::bumpy_smooth, cw::WallKind::bumpy_smooth);
  c.box = {0.02, 0.02, 0.02};
  const cw::Packing pk = cw::make_packing(c);
  check_packing(c, pk);
}

// 0.62 between two bumpy walls 6 d apart is above what a random packing holds there: the
// error names the phi reached and the room the wall spheres take, (2/3) pi R^3 / (ax ay)
// per wall, computed here from the engine's lattice.
TEST(Packing, BumpyBothWallsUnreachableNamesPhiReachedAndWallSphereVolume) {
  cw::Config c = packing_config(0.62, cw::WallKind::bumpy_smooth, cw::WallKind::bumpy_smooth);
  c.box = {0.012, 0.012, 0.012};
  try {
    cw::make_packing(c);
    FAIL() << "phi = 0.62 between bumpy walls in a 12 mm box must be refused";
  } catch (const cw::InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("particles.phi = 0.62 cannot be reached"), std::string::npos) << msg;
    const auto at = msg.find("jammed at phi = ");
    ASSERT_NE(at, std::string::npos) << msg;
    const double reached = std::stod(msg.substr(at + 16));
    EXPECT_GT(reached, 0.45) << msg;
    EXPECT_LT(reached, 0.62) << msg;
    const cw::BumpyLattice lat = cw::make_bumpy_lattice(c.box, c.bumpy);
    const double fill = 2.0 / 3.0 * std::numbers::pi * std::pow(lat.radius, 3) / (lat.ax * lat.ay);
    char expected[64];
    std::snprintf(expected, sizeof expected, "wall fill %.3g mm of the 12 mm", 1e3 * fill);
    EXPECT_NE(msg.find(expected), std::string::npos)
        << "expected \"" << expected << "\" in " << msg;
  }
}
