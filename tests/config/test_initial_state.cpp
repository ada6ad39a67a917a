// Initial states from another run's state, transformed (particles.initial: file, replicate, phi,
// perturb; issue 21): thinning's count and bits, replication's copies and seams, perturb's
// statistics, the record of where the state came from, and every bad key or value.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "common/sha256.hpp"
#include "config/load.hpp"
#include "config_errors.hpp"
#include "observables/observables.hpp"
#include "output/output.hpp"
#include "setup/initial_state.hpp"
#include "setup/packing.hpp"

namespace cw = chutewave;
using cw::testing::error_of;

namespace {

constexpr double box_side = 0.012;

class InitialState : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("chutewave_initial_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  // A developed-looking source: a random packing at phi 0.45 in a 12 mm cube, given a mean
  // flow and random velocities and spins, written as the last snapshot (t = 0.25 s) of a run.
  std::string write_source(cw::Particles* state = nullptr, const std::string& name = "src.h5") {
    cw::Config c;
    c.seed = 7;
    c.box = {box_side, box_side, box_side};
    c.walls.lo = cw::WallKind::flat_rough;
    c.walls.hi = cw::WallKind::flat_rough;
    c.particles.phi = 0.45;
    cw::Particles p = cw::make_packing(c).particles;
    std::mt19937_64 rng(11);
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.vx[i] = 0.3 * (cw::uniform01(rng) - 0.5);
      p.vy[i] = -2.0 + 0.3 * (cw::uniform01(rng) - 0.5);
      p.vz[i] = 0.3 * (cw::uniform01(rng) - 0.5);
      p.wz[i] = 100.0 * (cw::uniform01(rng) - 0.5);
    }
    cw::RunRecord rec;
    rec.snapshots = {cw::take_snapshot(0.0, p), cw::take_snapshot(0.25, p)};
    cw::RunInfo info;
    info.config_yaml = cw::resolved_yaml(c);
    info.seed = c.seed;
    info.n_particles = static_cast<std::int64_t>(p.size());
    info.box = {c.box.lx, c.box.ly, c.box.lz};
    cw::write_run_file(file(name), info, rec);
    if (state) *state = p;
    return file(name);
  }

  // A run config starting from `source` in a box nx x ny times the source's.
  cw::Config from(const std::string& source, int nx = 1, int ny = 1) const {
    cw::Config c;
    c.seed = 5;
    c.box = {nx * box_side, ny * box_side, box_side};
    c.walls.lo = cw::WallKind::flat_rough;
    c.walls.hi = cw::WallKind::flat_rough;
    c.particles.initial_file = source;
    c.particles.initial_replicate = {nx, ny};
    return c;
  }

  std::filesystem::path dir_;
};

double share(double r, const cw::Box& b) {
  return 4.0 / 3.0 * std::numbers::pi * r * r * r / (b.lx * b.ly * b.lz);
}

bool same_particle(const cw::Particles& a, std::size_t i, const cw::Particles& b, std::size_t j) {
  return a.x[i] == b.x[j] && a.y[i] == b.y[j] && a.z[i] == b.z[j] && a.vx[i] == b.vx[j] &&
         a.vy[i] == b.vy[j] && a.vz[i] == b.vz[j] && a.wx[i] == b.wx[j] && a.wy[i] == b.wy[j] &&
         a.wz[i] == b.wz[j] && a.radius[i] == b.radius[j];
}

// Indices of the source particles that `kept` holds, in order (each bit-identical); empty if
// `kept` is not such a subsequence.
std::vector<std::size_t> subsequence(const cw::Particles& src, const cw::Particles& kept) {
  std::vector<std::size_t> at;
  std::size_t i = 0;
  for (std::size_t k = 0; k < kept.size(); ++k) {
    while (i < src.size() && !same_particle(src, i, kept, k)) ++i;
    if (i == src.size()) return {};
    at.push_back(i++);
  }
  return at;
}

std::string input_error(const cw::Config& c) {
  try {
    cw::validate(c);
    cw::initial_state(c);
  } catch (const cw::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_F(InitialState, ThinningKeepsBitsAndStopsAtTheNearestCountAlongTheSeededOrder) {
  cw::Particles src;
  const std::string path = write_source(&src);
  const double phi0 = cw::solid_fraction(src, {box_side, box_side, box_side});
  ASSERT_GT(src.size(), 150u);
  ASSERT_NEAR(phi0, 0.45, 0.01);

  cw::Config c = from(path);
  c.particles.initial_phi = 0.30;
  cw::validate(c);
  const cw::Packing pk = cw::initial_state(c);
  const cw::Particles& p = pk.particles;
  EXPECT_EQ(pk.phi_actual, cw::solid_fraction(p, c.box));
  const auto at = subsequence(src, p);
  ASSERT_EQ(at.size(), p.size()) << "kept particles must be bit-identical and in source order";

  // The rule, written out independently: removing the first m of the order, the m whose phi is
  // nearest the target (ties to the lower phi).
  const auto order = cw::thinning_order(src.size(), c.seed);
  std::size_t best = 0;
  double phi_m = phi0, best_err = std::abs(phi0 - 0.30);
  for (std::size_t m = 1; m <= src.size(); ++m) {
    phi_m -= share(src.radius[order[m - 1]], c.box);
    if (std::abs(phi_m - 0.30) <= best_err) best_err = std::abs(phi_m - 0.30), best = m;
  }
  EXPECT_EQ(p.size(), src.size() - best);
  std::vector<std::size_t> removed(order.begin(), order.begin() + static_cast<long>(best));
  std::sort(removed.begin(), removed.end());
  for (std::size_t i : at)
    EXPECT_FALSE(std::binary_search(removed.begin(), removed.end(), i)) << "kept " << i;
  const double largest = *std::max_element(src.radius.begin(), src.radius.end());
  EXPECT_LE(std::abs(pk.phi_actual - 0.30), 0.5 * share(largest, c.box) * (1 + 1e-12));

  ASSERT_TRUE(pk.origin);
  ASSERT_EQ(pk.origin->steps.size(), 2u);
  EXPECT_EQ(pk.origin->steps[0].n, src.size());
  EXPECT_EQ(pk.origin->steps[0].phi, phi0);
  EXPECT_EQ(pk.origin->steps[1].n, p.size());
  EXPECT_EQ(pk.origin->steps[1].phi, pk.phi_actual);
}

TEST_F(InitialState, ThinningEqualSpheresKeepsTheCountNearestTheTarget) {
  // 100 equal spheres, each 1 % of the solid: 50.3 % of phi0 keeps 50, 50.7 % keeps 51, and
  // exactly half keeps 50.
  std::ofstream csv(file("equal.csv"));
  csv << "x,y,z,vx,vy,vz,wx,wy,wz,radius\n";
  for (int i = 0; i < 100; ++i)
    csv << 0.001 + 0.002 * (i % 10) << "," << 0.001 + 0.002 * (i / 10) << ",0.005,0,0,0,0,0,0,"
        << "0.0009\n";
  csv.close();
  cw::Config c;
  c.box = {0.02, 0.02, 0.01};
  c.particles.initial_file = file("equal.csv");
  const double phi0 = 100 * share(0.0009, c.box);
  for (auto [fraction, kept] : {std::pair{0.503, 50u}, std::pair{0.507, 51u}, std::pair{0.5, 50u},
                                std::pair{1.0, 100u}, std::pair{0.01, 1u}}) {
    c.particles.initial_phi = fraction * phi0;
    const cw::Packing pk = cw::initial_state(c);
    EXPECT_EQ(pk.particles.size(), kept) << "target " << fraction << " phi0";
    EXPECT_NEAR(pk.phi_actual, kept * share(0.0009, c.box), 1e-15);
  }
  c.particles.initial_phi = 0.004 * phi0;  // nearer zero than one sphere
  EXPECT_MENTIONS(input_error(c), "particles.initial.phi");
  EXPECT_MENTIONS(input_error(c), "would remove every particle");
}

TEST_F(InitialState, ThinningIsDeterministicForASeedAndDiffersForAnother) {
  const std::string path = write_source();
  cw::Config c = from(path);
  c.particles.initial_phi = 0.35;
  const cw::Packing a = cw::initial_state(c), b = cw::initial_state(c);
  ASSERT_EQ(a.particles.size(), b.particles.size());
  EXPECT_EQ(a.particles.x, b.particles.x);
  EXPECT_EQ(a.particles.vy, b.particles.vy);
  c.seed = 6;
  const cw::Packing other = cw::initial_state(c);
  EXPECT_NE(other.particles.x, a.particles.x) << "another seed must remove other particles";
  EXPECT_NEAR(other.phi_actual, 0.35, 0.001);
}

TEST_F(InitialState, ReplicatedStateHasNxNyCopiesTheSameMeanVelocityPhiAndSeams) {
  cw::Particles src;
  const std::string path = write_source(&src);
  cw::Config sc = from(path);
  const cw::OverlapReport src_overlap = cw::measure_overlaps(src, sc);
  ASSERT_GT(src_overlap.pairs_in_contact, 0u) << "the test needs touching pairs at the seams";

  const cw::Config c = from(path, 2, 3);
  cw::validate(c);
  const cw::Packing pk = cw::initial_state(c);
  const cw::Particles& p = pk.particles;
  const std::size_t n = src.size();
  ASSERT_EQ(p.size(), 6 * n);
  for (std::size_t i = 0; i < n; ++i) ASSERT_TRUE(same_particle(src, i, p, i)) << "copy (0,0)";
  for (std::size_t k = 0; k < p.size(); ++k) {
    const std::size_t i = k % n, copy = k / n;
    ASSERT_EQ(p.x[k], src.x[i] + static_cast<double>(copy % 2) * box_side) << k;
    ASSERT_EQ(p.y[k], src.y[i] + static_cast<double>(copy / 2) * box_side) << k;
    ASSERT_EQ(p.vy[k], src.vy[i]) << k;
    ASSERT_EQ(p.wz[k], src.wz[i]) << k;
  }
  const auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
  };
  EXPECT_NEAR(mean(p.vx), mean(src.vx), 1e-14);
  EXPECT_NEAR(mean(p.vy), mean(src.vy), 1e-14);
  EXPECT_NEAR(mean(p.vz), mean(src.vz), 1e-14);
  EXPECT_NEAR(pk.phi_actual, cw::solid_fraction(src, sc.box), 1e-14);
  // Seams: every pair of the tiled box is a pair of the source's periodic box, no new ones.
  const cw::OverlapReport o = cw::measure_overlaps(p, c);
  EXPECT_EQ(o.pairs_in_contact, 6 * src_overlap.pairs_in_contact);
  EXPECT_LE(o.max_pair, src_overlap.max_pair * (1 + 1e-9) + 1e-18);
  ASSERT_TRUE(pk.origin);
  EXPECT_EQ(pk.origin->steps.back().what, "replicate 2 x 3");
  EXPECT_EQ(pk.origin->steps.back().n, 6 * n);
}

TEST_F(InitialState, ReplicateThenThinThenPerturb) {
  cw::Particles src;
  const std::string path = write_source(&src);
  cw::Config c = from(path, 3, 2);
  c.particles.initial_phi = 0.40;
  c.particles.initial_perturb = 0.05;
  const cw::Packing pk = cw::initial_state(c);
  ASSERT_TRUE(pk.origin);
  const auto& st = pk.origin->steps;
  ASSERT_EQ(st.size(), 4u);
  EXPECT_EQ(st[1].n, 6 * src.size());
  EXPECT_NEAR(st[2].phi, 0.40, 0.001);
  EXPECT_EQ(st[3].n, st[2].n);
  EXPECT_EQ(st[3].phi, st[2].phi);
  // Thinning the tiled state takes different particles from each copy.
  std::vector<std::size_t> per_copy(6, 0);
  for (std::size_t k = 0; k < pk.particles.size(); ++k) {
    const int a = static_cast<int>(pk.particles.x[k] / box_side);
    const int b = static_cast<int>(pk.particles.y[k] / box_side);
    ++per_copy[static_cast<std::size_t>(a + 3 * b)];
  }
  EXPECT_NE(*std::min_element(per_copy.begin(), per_copy.end()),
            *std::max_element(per_copy.begin(), per_copy.end()));

  const nlohmann::json j = nlohmann::json::parse(pk.origin->json);
  EXPECT_EQ(j["sha256"], cw::sha256_file(path));
  EXPECT_EQ(j["kind"], "run");
  EXPECT_EQ(j["t"], 0.25);
  EXPECT_EQ(j["n"], src.size());
  ASSERT_EQ(j["operations"].size(), 3u);
  EXPECT_EQ(j["operations"][0]["op"], "replicate");
  EXPECT_EQ(j["operations"][1]["op"], "thin");
  EXPECT_EQ(j["operations"][1]["phi_target"], 0.40);
  EXPECT_EQ(j["operations"][2]["op"], "perturb");
  EXPECT_EQ(j["operations"][2]["scale"], 0.05);
  EXPECT_EQ(j["source"]["kind"], "packing") << "the source was a random packing";
  EXPECT_EQ(j["source"]["phi_target"], 0.45);
  EXPECT_EQ(j["source"]["seed"], 7);
  const std::string text = cw::describe_initial(*pk.origin);
  EXPECT_MENTIONS(text, "t = 0.25 s");
  EXPECT_MENTIONS(text, "1. replicate 3 x 2:");
  EXPECT_MENTIONS(text, "2. thin to 0.4:");
  EXPECT_MENTIONS(text, "3. perturb 0.05 m/s:");
  EXPECT_MENTIONS(text, "they start at zero");
}

TEST_F(InitialState, PerturbAddsUniformVelocitiesOfTheScaleSeededAndMomentumFree) {
  cw::Particles src;
  const std::string path = write_source(&src);
  cw::Config c = from(path, 3, 3);  // ~1700 particles, ~5000 velocity components
  const cw::Packing plain = cw::initial_state(c);
  c.particles.initial_perturb = 0.2;
  const cw::Packing pk = cw::initial_state(c);
  const cw::Particles &a = plain.particles, &b = pk.particles;
  ASSERT_EQ(a.size(), b.size());
  double mom[3] = {0, 0, 0}, mass = 0, sq = 0;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double dv[3] = {b.vx[i] - a.vx[i], b.vy[i] - a.vy[i], b.vz[i] - a.vz[i]};
    for (int k = 0; k < 3; ++k) {
      mom[k] += a.mass[i] * dv[k];
      sq += dv[k] * dv[k];
      lo[k] = std::min(lo[k], dv[k]);
      hi[k] = std::max(hi[k], dv[k]);
    }
    mass += a.mass[i];
    ASSERT_EQ(b.x[i], a.x[i]);
    ASSERT_EQ(b.wz[i], a.wz[i]) << "spins are not perturbed";
  }
  for (double m : mom) EXPECT_LT(std::abs(m / mass), 1e-15) << "mean velocity changed";
  // Uniform in [-s, s], less one common shift per component (the mean removed): each
  // component's range is at most 2 s and nearly 2 s; rms s/sqrt(3) (1.6 % standard error of the
  // mean square here; the shift, ~s/70, adds 0.02 %).
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE(hi[k] - lo[k], 2 * 0.2 * (1 + 1e-12)) << "component " << k;
    EXPECT_GT(hi[k] - lo[k], 2 * 0.2 * 0.99) << "component " << k;
  }
  const double rms = std::sqrt(sq / (3.0 * static_cast<double>(a.size())));
  EXPECT_NEAR(rms, 0.2 / std::sqrt(3.0), 0.05 * 0.2 / std::sqrt(3.0));
  EXPECT_EQ(cw::initial_state(c).particles.vx, b.vx) << "the same seed, the same velocities";
  c.seed = 99;
  EXPECT_NE(cw::initial_state(c).particles.vx, b.vx);
}

TEST_F(InitialState, ParsesAndRoundTripsTheKeys) {
  const cw::Config c = cw::parse_config(
      "particles: {initial: {file: r.h5, phi: 0.5, replicate: [5, 2], perturb: 0.05}}\n", "t");
  EXPECT_EQ(*c.particles.initial_file, "r.h5");
  EXPECT_EQ(*c.particles.initial_phi, 0.5);
  EXPECT_EQ(c.particles.initial_replicate, (std::array<int, 2>{5, 2}));
  EXPECT_EQ(c.particles.initial_perturb, 0.05);
  const cw::Config back = cw::parse_config(cw::resolved_yaml(c), "resolved");
  EXPECT_TRUE(cw::same_settings(c, back));
  EXPECT_EQ(cw::resolved_yaml(back), cw::resolved_yaml(c));
  const cw::Config plain = cw::parse_config("particles: {initial: {file: r.h5}}\n", "t");
  EXPECT_FALSE(plain.particles.initial_phi);
  EXPECT_EQ(plain.particles.initial_replicate, (std::array<int, 2>{1, 1}));
  EXPECT_EQ(plain.particles.initial_perturb, 0.0);
  EXPECT_FALSE(cw::same_settings(c, plain));
}

TEST_F(InitialState, BadKeysAndValuesNameTheKey) {
  const auto msg = [](const std::string& initial) {
    return error_of("particles: {initial: " + initial + "}\n");
  };
  EXPECT_MENTIONS(msg("{file: r.h5, thin: 0.5}"), "unknown key 'particles.initial.thin'");
  EXPECT_MENTIONS(msg("{file: r.h5, thin: 0.5}"), "file, phi, replicate, perturb");
  EXPECT_MENTIONS(msg("{phi: 0.5}"), "particles.initial.file: missing");
  for (const char* bad : {"0", "-0.1"}) {
    const std::string m = msg(std::string("{file: r.h5, phi: ") + bad + "}");
    EXPECT_MENTIONS(m, "particles.initial.phi");
    EXPECT_MENTIONS(m, "out of range");
  }
  EXPECT_MENTIONS(msg("{file: r.h5, phi: high}"), "particles.initial.phi: expected a number");
  for (const char* bad : {"[2]", "[1, 2, 3]", "3", "{nx: 2}"}) {
    const std::string m = msg(std::string("{file: r.h5, replicate: ") + bad + "}");
    EXPECT_MENTIONS(m, "particles.initial.replicate: expected two positive integers");
  }
  EXPECT_MENTIONS(msg("{file: r.h5, replicate: [1.5, 2]}"), "particles.initial.replicate[0]");
  EXPECT_MENTIONS(msg("{file: r.h5, replicate: [2, x]}"), "particles.initial.replicate[1]");
  for (const char* bad : {"[0, 1]", "[2, -1]", "[1001, 1]"}) {
    const std::string m = msg(std::string("{file: r.h5, replicate: ") + bad + "}");
    EXPECT_MENTIONS(m, "particles.initial.replicate[");
    EXPECT_MENTIONS(m, "each 1 to 1000");
  }
  EXPECT_MENTIONS(msg("{file: r.h5, perturb: -0.01}"), "particles.initial.perturb = -0.01");
  EXPECT_MENTIONS(msg("{file: r.h5, perturb: -0.01}"), ">= 0 m/s");
}

TEST_F(InitialState, SourceDependentErrorsNameTheKeyAndBothBoxes) {
  cw::Particles src;
  const std::string path = write_source(&src);
  cw::Config c = from(path);
  c.particles.initial_phi = 0.5;
  std::string m = input_error(c);
  EXPECT_MENTIONS(m, "particles.initial.phi = 0.5 is above the solid fraction");
  EXPECT_MENTIONS(m, "thinning only removes particles");

  c = from(path, 2, 1);
  c.box.lx = 0.025;
  m = input_error(c);
  EXPECT_MENTIONS(m, "box = 0.025 x 0.012 x 0.012 m is not the tiled box");
  EXPECT_MENTIONS(m, "its box 0.012 x 0.012 x 0.012 m");
  EXPECT_MENTIONS(m, "particles.initial.replicate [2, 1] = 0.024 x 0.012 x 0.012 m");
  c = from(path);
  c.box.lz = 0.02;
  EXPECT_MENTIONS(input_error(c), "is not the tiled box");

  c = from(file("absent.h5"));
  m = input_error(c);
  EXPECT_MENTIONS(m, "particles.initial.file");
  EXPECT_MENTIONS(m, file("absent.h5"));
  c = from(file("absent.csv"));
  EXPECT_MENTIONS(input_error(c), file("absent.csv"));
}

TEST_F(InitialState, CsvSourceIsOneTileOfTheRunsBox) {
  std::ofstream csv(file("p.csv"));
  csv << "x,y,z,vx,vy,vz,wx,wy,wz,radius\n"
      << "0.002,0.003,0.005,0,-1,0,0,0,0,0.001\n"
      << "0.0118,0.0005,0.006,0,-1,0,0,0,0,0.001\n";
  csv.close();
  cw::Config c;
  c.box = {0.024, 0.012, 0.012};
  c.particles.initial_file = file("p.csv");
  c.particles.initial_replicate = {2, 1};
  const cw::Packing pk = cw::initial_state(c);
  ASSERT_EQ(pk.particles.size(), 4u);
  EXPECT_EQ(pk.particles.x[2], 0.002 + 0.012);
  ASSERT_TRUE(pk.origin);
  EXPECT_EQ(pk.origin->box.lx, 0.012);
  EXPECT_FALSE(pk.origin->t);
  EXPECT_MENTIONS(cw::describe_initial(*pk.origin), "unknown (a CSV holds no time)");
  const nlohmann::json j = nlohmann::json::parse(pk.origin->json);
  EXPECT_TRUE(j["t"].is_null());
  EXPECT_EQ(j["kind"], "csv");
}
