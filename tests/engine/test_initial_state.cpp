// Runs that start from another run's state (particles.initial, issue 21), in process: the
// springs of a checkpoint follow their pairs into thinned and replicated states (the forces of
// every copy equal the source's), a run started from a file and stopped and resumed ends
// bit-for-bit equal to one that never stopped, and run.h5 records where its state came from.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "common/sha256.hpp"
#include "config/load.hpp"
#include "integrator/simulation.hpp"
#include "output/output.hpp"
#include "run_helpers.hpp"
#include "setup/packing.hpp"

namespace cw = chutewave;
namespace fs = std::filesystem;

namespace {

// Dense and agitated, so that a checkpoint holds many springs, with both walls rough.
const char* source_yaml = R"(seed: 4
box: {lx: 0.012, ly: 0.012, lz: 0.012}
walls: {lo: flat-rough, hi: flat-rough}
particles: {phi: 0.45, release_speed: 0.5}
time: {dt: 1.0e-6, t_end: 0.003}
output: {sample_every: 2.0e-4, profile_every: 1.0e-3, profile_bins: 6, snapshots: [0.0, 0.003]}
)";

struct TempDir : cw::testing::TempDir {
  TempDir() : cw::testing::TempDir("chutewave-initial-test-") {}
};

cw::RunStatus run(const cw::Config& c, const fs::path& out, std::uint64_t stop_after = 0,
                  bool resume = false) {
  return cw::testing::run_until(c, out, stop_after, resume);
}

std::string source_checkpoint(const TempDir& d, std::uint64_t steps = 1500) {
  const fs::path out = d.path / "source.h5";
  EXPECT_EQ(run(cw::parse_config(source_yaml, "source"), out, steps), cw::RunStatus::signalled);
  return cw::checkpoint_path(out.string());
}

cw::Config from(const std::string& file, int nx, int ny, const std::string& extra = "") {
  const std::string yaml =
      "seed: 4\nbox: {lx: " + std::to_string(0.012 * nx) + ", ly: " + std::to_string(0.012 * ny) +
      ", lz: 0.012}\n"
      "walls: {lo: flat-rough, hi: flat-rough}\n"
      "particles: {initial: {file: '" +
      file + "', replicate: [" + std::to_string(nx) + ", " + std::to_string(ny) + "]" + extra +
      "}}\n"
      "time: {dt: 1.0e-6, t_end: 0.002}\n"
      "output: {sample_every: 2.0e-4, profile_every: 1.0e-3, profile_bins: "
      "6, snapshots: [0.0, 0.001, 0.002]}\n";
  return cw::parse_config(yaml, "from");
}

std::size_t pair_springs(const std::vector<cw::ContactHistoryEntry>& h) {
  return static_cast<std::size_t>(
      std::count_if(h.begin(), h.end(), [](const auto& e) { return e.j >= 0; }));
}

}  // namespace

TEST(InitialState, SpringsOfACheckpointFollowTheirPairsIntoEveryCopy) {
  TempDir d;
  const std::string cp_path = source_checkpoint(d);
  const cw::Checkpoint cp = cw::read_checkpoint(cp_path);
  const std::size_t n = cp.particles.size(), pairs = pair_springs(cp.history);
  const std::size_t walls = cp.history.size() - pairs;
  ASSERT_GT(pairs, 20u) << "the source must hold pair springs";
  ASSERT_GT(walls, 0u) << "the source must hold springs with the flat-rough walls";

  const cw::Config one = from(cp_path, 1, 1);
  const cw::Packing a = cw::initial_state(one);
  ASSERT_EQ(a.history.size(), cp.history.size()) << "every spring of the checkpoint is kept";
  ASSERT_TRUE(a.origin);
  EXPECT_EQ(a.origin->kind, "checkpoint");
  EXPECT_EQ(*a.origin->t, cp.t);
  EXPECT_EQ(a.origin->springs_kept, cp.history.size());

  const cw::Config two = from(cp_path, 2, 3);
  const cw::Packing b = cw::initial_state(two);
  ASSERT_EQ(b.particles.size(), 6 * n);
  ASSERT_EQ(b.history.size(), 6 * cp.history.size());
  for (const auto& e : b.history) ASSERT_TRUE(e.j < 0 || e.i < e.j);

  // With the springs mapped right (partner copy across the seam, sign when the order flips),
  // every copy feels the source's forces and torques; torques come from the springs alone.
  const cw::Simulation sa(one, a.particles, true, a.history);
  const cw::Simulation sb(two, b.particles, true, b.history);
  const cw::Simulation none(one, a.particles, true, {});
  const cw::Particles &pa = sa.particles(), &pb = sb.particles(), &p0 = none.particles();
  double f_scale = 0.0, t_scale = 0.0, t_without = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    f_scale = std::max({f_scale, std::abs(pa.fx[i]), std::abs(pa.fy[i]), std::abs(pa.fz[i])});
    t_scale = std::max({t_scale, std::abs(pa.tx[i]), std::abs(pa.ty[i]), std::abs(pa.tz[i])});
    t_without = std::max(t_without, std::abs(pa.tx[i] - p0.tx[i]));
  }
  ASSERT_GT(t_scale, 0.0);
  ASSERT_GT(t_without, 1e-3 * t_scale) << "the springs must change the torques for this test";
  for (std::size_t k = 0; k < pb.size(); ++k) {
    const std::size_t i = k % n;
    ASSERT_NEAR(pb.fx[k], pa.fx[i], 1e-12 * f_scale) << "particle " << k;
    ASSERT_NEAR(pb.fy[k], pa.fy[i], 1e-12 * f_scale) << "particle " << k;
    ASSERT_NEAR(pb.fz[k], pa.fz[i], 1e-12 * f_scale) << "particle " << k;
    ASSERT_NEAR(pb.tx[k], pa.tx[i], 1e-12 * t_scale) << "particle " << k;
    ASSERT_NEAR(pb.ty[k], pa.ty[i], 1e-12 * t_scale) << "particle " << k;
    ASSERT_NEAR(pb.tz[k], pa.tz[i], 1e-12 * t_scale) << "particle " << k;
  }
  EXPECT_EQ(sb.contacts(), 6 * sa.contacts());
}

TEST(InitialState, ThinnedCheckpointKeepsTheSpringsOfKeptPairsAndSmoothWallsDropTheirs) {
  TempDir d;
  const std::string cp_path = source_checkpoint(d);
  const cw::Checkpoint cp = cw::read_checkpoint(cp_path);
  const cw::Packing pk = cw::initial_state(from(cp_path, 1, 1, ", phi: 0.35"));
  // Map source index -> kept index through the bits (kept particles are bit-identical, in order).
  const cw::Particles& src = cp.particles;
  std::vector<std::int64_t> kept(src.size(), -1);
  for (std::size_t i = 0, k = 0; i < src.size() && k < pk.particles.size(); ++i)
    if (src.x[i] == pk.particles.x[k] && src.vy[i] == pk.particles.vy[k])
      kept[i] = static_cast<std::int64_t>(k++);
  std::vector<cw::ContactHistoryEntry> want;
  for (auto e : cp.history) {
    if (kept[static_cast<std::size_t>(e.i)] < 0) continue;
    if (e.j >= 0 && kept[static_cast<std::size_t>(e.j)] < 0) continue;
    e.i = kept[static_cast<std::size_t>(e.i)];
    if (e.j >= 0) e.j = kept[static_cast<std::size_t>(e.j)];
    want.push_back(e);
  }
  ASSERT_LT(want.size(), cp.history.size());
  ASSERT_GT(want.size(), 0u);
  ASSERT_EQ(pk.history.size(), want.size());
  for (std::size_t k = 0; k < want.size(); ++k) {
    EXPECT_EQ(pk.history[k].i, want[k].i);
    EXPECT_EQ(pk.history[k].j, want[k].j);
    EXPECT_EQ(pk.history[k].xi[0], want[k].xi[0]);
    EXPECT_EQ(pk.history[k].xi[2], want[k].xi[2]);
  }

  // A bumpy-smooth hi wall holds no springs: those with the hi plane are dropped.
  cw::Config c = from(cp_path, 1, 1);
  c.walls.hi = cw::WallKind::bumpy_smooth;
  const cw::Packing bumpy = cw::initial_state(c);
  const auto hi = static_cast<std::size_t>(
      std::count_if(cp.history.begin(), cp.history.end(),
                    [](const auto& e) { return e.j == cw::ContactHistoryEntry::wall_hi; }));
  EXPECT_EQ(bumpy.history.size(), cp.history.size() - hi);
  const cw::Simulation s(c, bumpy.particles, true, bumpy.history);  // imports without error
  EXPECT_GT(s.contacts(), 0);
}

TEST(InitialState, RunFromATransformedFileResumesBitForBitAndRecordsItsOrigin) {
  TempDir d;
  const fs::path source = d.path / "source.h5";
  ASSERT_EQ(run(cw::parse_config(source_yaml, "source"), source), cw::RunStatus::done);
  const cw::Config c = from(source.string(), 2, 1, ", phi: 0.4, perturb: 0.05");

  const fs::path full = d.path / "full.h5", part = d.path / "part.h5";
  ASSERT_EQ(run(c, full), cw::RunStatus::done);
  ASSERT_EQ(run(c, part, 777), cw::RunStatus::signalled);
  ASSERT_EQ(run(c, part, 0, true), cw::RunStatus::done);

  cw::RunInfo ia, ib;
  cw::RunRecord ra, rb;
  cw::read_run_file(full.string(), ia, ra);
  cw::read_run_file(part.string(), ib, rb);
  ASSERT_EQ(ra.series.size(), 11u);
  ASSERT_EQ(rb.series.size(), ra.series.size());
  for (std::size_t k = 0; k < ra.series.size(); ++k) {
    EXPECT_EQ(ra.series[k].com, rb.series[k].com) << "row " << k;
    EXPECT_EQ(ra.series[k].vel, rb.series[k].vel) << "row " << k;
    EXPECT_EQ(ra.series[k].ke, rb.series[k].ke) << "row " << k;
    EXPECT_EQ(ra.series[k].contacts, rb.series[k].contacts) << "row " << k;
  }
  ASSERT_EQ(ra.snapshots.size(), 3u);
  EXPECT_EQ(ra.snapshots[2].position, rb.snapshots[2].position);
  EXPECT_EQ(ra.snapshots[2].velocity, rb.snapshots[2].velocity);

  for (const cw::RunInfo* info : {&ia, &ib}) {
    EXPECT_EQ(info->initial_file, source.string());
    EXPECT_EQ(info->initial_sha256, cw::sha256_file(source.string()));
    ASSERT_TRUE(info->initial_time);
    EXPECT_EQ(*info->initial_time, 0.003);
    const nlohmann::json j = nlohmann::json::parse(info->initial_state);
    EXPECT_EQ(j["kind"], "run");
    EXPECT_EQ(j["operations"].size(), 3u);
    EXPECT_EQ(j["source"]["kind"], "packing");
    EXPECT_EQ(static_cast<std::size_t>(info->n_particles), ra.snapshots[0].radius.size());
  }
  EXPECT_EQ(ia.initial_state, ib.initial_state) << "the resumed run keeps the record";

  // A chain: a run from the run above embeds that run's record as its source.
  cw::Config next = from(full.string(), 2, 1, ", phi: 0.35");
  next.particles.initial_replicate = {1, 1};  // the same 24 x 12 mm box as that run
  const cw::Packing pk = cw::initial_state(next);
  const nlohmann::json j = nlohmann::json::parse(pk.origin->json);
  EXPECT_EQ(j["sha256"], cw::sha256_file(full.string()));
  EXPECT_EQ(j["source"], nlohmann::json::parse(ia.initial_state));
  EXPECT_EQ(j["source"]["source"]["kind"], "packing");
}

TEST(InitialState, SpringsWithRoughWallSpheresAreKeptOnTheSameLatticeOnly) {
  TempDir d;
  std::string yaml = source_yaml;
  const std::string flat = "walls: {lo: flat-rough, hi: flat-rough}";
  const std::string rough_bumpy =
      "walls: {lo: flat-rough, hi: {geometry: bumpy, friction: 0.5, spacing: 0.002}}";
  yaml.replace(yaml.find(flat), flat.size(), rough_bumpy);
  const fs::path out = d.path / "source.h5";
  ASSERT_EQ(run(cw::parse_config(yaml, "source"), out, 1500), cw::RunStatus::signalled);
  const std::string cp_path = cw::checkpoint_path(out.string());
  const cw::Checkpoint cp = cw::read_checkpoint(cp_path);
  const auto spheres = static_cast<std::size_t>(
      std::count_if(cp.history.begin(), cp.history.end(), [](const auto& e) { return e.j <= -3; }));
  ASSERT_GT(spheres, 0u) << "the source must hold springs with the wall's spheres";

  const auto with_walls = [&](int nx) {
    cw::Config c = from(cp_path, nx, 1);
    c.walls.hi = cw::parse_config(rough_bumpy + "\nparticles: {phi: 0.3}\n", "walls").walls.hi;
    return c;
  };
  const cw::Config same = with_walls(1);
  const cw::Packing kept = cw::initial_state(same);
  EXPECT_EQ(kept.history.size(), cp.history.size()) << "same wall, same lattice: all kept";
  const cw::Simulation s(same, kept.particles, true, kept.history);  // imports without error
  const cw::Packing tiled = cw::initial_state(with_walls(2));
  EXPECT_EQ(tiled.history.size(), 2 * (cp.history.size() - spheres))
      << "a tiled lattice may differ: the sphere springs start at zero, the others are copied";
  cw::Config other = with_walls(1);
  other.walls.hi.friction = 0.3;  // another wall: its spheres' springs are not the source's
  EXPECT_EQ(cw::initial_state(other).history.size(), cp.history.size() - spheres);
}
