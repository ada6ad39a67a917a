// run.h5 / checkpoint files: bit-exact round trips, layout readable by h5py, atomic writes
// that survive a writer dying at any stage, and clear errors for bad files.
#include "output/output.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "common/errors.hpp"

namespace chutewave {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test, removed afterwards. A parameterised test's name holds a '/'
// ("Name/0"): kept, it made a parent directory that the removal left behind in /tmp.
class TempDir {
 public:
  TempDir() {
    std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::replace(name.begin(), name.end(), '/', '_');
    path_ = fs::temp_directory_path() /
            ("chutewave-output-test-" + std::to_string(::getpid()) + "-" + name);
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

// Doubles that catch any lossy conversion: random bits of every exponent, -0, subnormals, inf.
std::vector<double> awkward_doubles(std::size_t n, std::mt19937_64& rng) {
  std::vector<double> v(n);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    switch (i % 6) {
      case 0:
        v[i] = u(rng);
        break;
      case 1:
        v[i] = std::ldexp(u(rng), static_cast<int>(rng() % 600) - 300);
        break;
      case 2:
        v[i] = -0.0;
        break;
      case 3:
        v[i] = std::numeric_limits<double>::denorm_min() * static_cast<double>(rng() % 1000);
        break;
      case 4:
        v[i] = 0.1 * static_cast<double>(i);
        break;
      default:
        v[i] = std::numeric_limits<double>::max() * u(rng);
        break;
    }
  }
  return v;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

RunInfo sample_info() {
  RunInfo info;
  info.config_yaml = "seed: 7\nbox: {lx: 0.01, ly: 0.012, lz: 0.02}\n# ünïcode survives\n";
  info.seed = 18446744073709551615ull;  // the largest seed: stored unsigned
  info.n_particles = 5;
  info.phi_actual = 0.3512345678901234;
  info.dt = 1.0e-6;
  info.wall_lo = "flat-rough";
  info.wall_hi = "bumpy-smooth";
  info.box = {0.01, 0.012, 0.02};
  info.d = 0.002;
  info.g = 9.81;
  info.gravity = {0.0, -9.81, 0.0};
  info.bumpy_spacing = {0.0, 0.0020408163265306};
  info.wall_spheres[1] = {0.0, 0.0,  0.02, 0.002, 0.0020408163265306,
                          0.0, 0.02, 0.002};  // (x, y, z, d)
  info.threads = 2;
  info.started = "2026-12-15T00:00:00Z";
  info.finished = "2026-12-15T00:01:40Z";
  info.wall_time_s = 100.25;
  return info;
}

RunRecord sample_record(std::mt19937_64& rng, std::size_t n = 5, std::size_t rows = 7,
                        std::size_t windows = 3, std::size_t bins = 4, std::size_t snaps = 3) {
  RunRecord r;
  for (std::size_t i = 0; i < rows; ++i) {
    const auto v = awkward_doubles(19, rng);
    SeriesRow s;
    s.t = 1e-3 * static_cast<double>(i);
    s.com = {v[0], v[1], v[2]};
    s.vel = {v[3], v[4], v[5]};
    s.ke = v[6];
    s.temperature = v[7];
    s.temperature_lo = v[8];
    s.temperature_hi = v[9];
    s.wall_force_lo = {v[10], v[11], v[12]};
    s.wall_force_hi = {v[13], v[14], v[15]};
    s.contacts = static_cast<std::int64_t>(rng() >> 1);
    s.max_overlap = v[16];
    r.series.push_back(s);
  }
  for (std::size_t k = 0; k <= bins; ++k)
    r.z_edges.push_back(0.02 * static_cast<double>(k) / static_cast<double>(bins));
  for (std::size_t w = 0; w < windows; ++w)
    r.profiles.push_back({0.1 * static_cast<double>(w + 1), awkward_doubles(bins, rng),
                          awkward_doubles(bins, rng), awkward_doubles(bins, rng)});
  for (std::size_t k = 0; k < snaps; ++k)
    r.snapshots.push_back({0.5 * static_cast<double>(k), awkward_doubles(3 * n, rng),
                           awkward_doubles(3 * n, rng), awkward_doubles(3 * n, rng),
                           std::vector<double>(n, 0.001 + 1e-5 * static_cast<double>(k))});
  return r;
}

void expect_same_record(const RunRecord& a, const RunRecord& b) {
  ASSERT_EQ(a.series.size(), b.series.size());
  for (std::size_t i = 0; i < a.series.size(); ++i) {
    const SeriesRow &x = a.series[i], &y = b.series[i];
    EXPECT_EQ(std::memcmp(&x.t, &y.t, sizeof(double)), 0) << "series row " << i << " t";
    for (int k = 0; k < 3; ++k) {
      EXPECT_TRUE(same_bits(x.com[k], y.com[k])) << "series com row " << i;
      EXPECT_TRUE(same_bits(x.vel[k], y.vel[k])) << "series vel row " << i;
      EXPECT_TRUE(same_bits(x.wall_force_lo[k], y.wall_force_lo[k])) << "wall_force_lo " << i;
      EXPECT_TRUE(same_bits(x.wall_force_hi[k], y.wall_force_hi[k])) << "wall_force_hi " << i;
    }
    EXPECT_TRUE(same_bits(x.ke, y.ke)) << "ke row " << i;
    EXPECT_TRUE(same_bits(x.temperature, y.temperature)) << "temperature row " << i;
    EXPECT_TRUE(same_bits(x.temperature_lo, y.temperature_lo)) << "temperature_lo row " << i;
    EXPECT_TRUE(same_bits(x.temperature_hi, y.temperature_hi)) << "temperature_hi row " << i;
    EXPECT_EQ(x.contacts, y.contacts) << "contacts row " << i;
    EXPECT_TRUE(same_bits(x.max_overlap, y.max_overlap)) << "max_overlap row " << i;
  }
  EXPECT_TRUE(same_bits(a.z_edges, b.z_edges)) << "z_edges";
  ASSERT_EQ(a.profiles.size(), b.profiles.size());
  for (std::size_t w = 0; w < a.profiles.size(); ++w) {
    EXPECT_TRUE(same_bits(a.profiles[w].t, b.profiles[w].t)) << "profile t " << w;
    EXPECT_TRUE(same_bits(a.profiles[w].phi, b.profiles[w].phi)) << "profile phi " << w;
    EXPECT_TRUE(same_bits(a.profiles[w].vy, b.profiles[w].vy)) << "profile vy " << w;
    EXPECT_TRUE(same_bits(a.profiles[w].temperature, b.profiles[w].temperature))
        << "profile T " << w;
  }
  ASSERT_EQ(a.snapshots.size(), b.snapshots.size());
  for (std::size_t k = 0; k < a.snapshots.size(); ++k) {
    EXPECT_TRUE(same_bits(a.snapshots[k].t, b.snapshots[k].t)) << "snapshot t " << k;
    EXPECT_TRUE(same_bits(a.snapshots[k].position, b.snapshots[k].position)) << "position " << k;
    EXPECT_TRUE(same_bits(a.snapshots[k].velocity, b.snapshots[k].velocity)) << "velocity " << k;
    EXPECT_TRUE(same_bits(a.snapshots[k].omega, b.snapshots[k].omega)) << "omega " << k;
    EXPECT_TRUE(same_bits(a.snapshots[k].radius, b.snapshots[k].radius)) << "radius " << k;
  }
}

Checkpoint sample_checkpoint(std::mt19937_64& rng, std::size_t n = 6) {
  Checkpoint cp;
  cp.info = sample_info();
  cp.info.n_particles = static_cast<std::int64_t>(n);
  Particles& p = cp.particles;
  for (auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy, &p.fz,
                  &p.tx, &p.ty, &p.tz, &p.radius, &p.mass, &p.inertia})
    *v = awkward_doubles(n, rng);
  for (std::size_t k = 0; k < 9; ++k) {
    ContactHistoryEntry e;
    e.i = static_cast<std::int64_t>(k % n);
    e.j = k % 3 == 0 ? ContactHistoryEntry::wall_lo
                     : (k % 3 == 1 ? ContactHistoryEntry::wall_hi
                                   : static_cast<std::int64_t>((k + 1) % n));
    const auto xi = awkward_doubles(3, rng);
    for (int c = 0; c < 3; ++c) e.xi[c] = xi[c];
    cp.history.push_back(e);
  }
  cp.step = 123456789012ull;
  cp.t = 0.123456789012;
  std::mt19937_64 engine(42);
  engine.discard(1000);
  std::ostringstream s;
  s << engine;
  cp.rng_state = s.str();
  cp.record = sample_record(rng, n);
  cp.profiles = ProfileAccumulator(Box{0.01, 0.012, 0.02}, 4);
  cp.profiles.samples = 17;
  cp.profiles.phi_sum = awkward_doubles(4, rng);
  cp.profiles.mass_sum = awkward_doubles(4, rng);
  cp.profiles.momentum_y_sum = awkward_doubles(4, rng);
  cp.profiles.fluctuation_sum = awkward_doubles(4, rng);
  cp.config_yaml = "seed: 7\n";
  return cp;
}

void expect_same_checkpoint(const Checkpoint& a, const Checkpoint& b) {
  const Particles &p = a.particles, &q = b.particles;
  EXPECT_TRUE(same_bits(p.x, q.x) && same_bits(p.y, q.y) && same_bits(p.z, q.z)) << "position";
  EXPECT_TRUE(same_bits(p.vx, q.vx) && same_bits(p.vy, q.vy) && same_bits(p.vz, q.vz))
      << "velocity";
  EXPECT_TRUE(same_bits(p.wx, q.wx) && same_bits(p.wy, q.wy) && same_bits(p.wz, q.wz)) << "omega";
  EXPECT_TRUE(same_bits(p.fx, q.fx) && same_bits(p.fy, q.fy) && same_bits(p.fz, q.fz)) << "force";
  EXPECT_TRUE(same_bits(p.tx, q.tx) && same_bits(p.ty, q.ty) && same_bits(p.tz, q.tz)) << "torque";
  EXPECT_TRUE(same_bits(p.radius, q.radius)) << "radius";
  EXPECT_TRUE(same_bits(p.mass, q.mass)) << "mass";
  EXPECT_TRUE(same_bits(p.inertia, q.inertia)) << "inertia";
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t k = 0; k < a.history.size(); ++k) {
    EXPECT_EQ(a.history[k].i, b.history[k].i) << "history " << k;
    EXPECT_EQ(a.history[k].j, b.history[k].j) << "history " << k;
    EXPECT_EQ(std::memcmp(a.history[k].xi, b.history[k].xi, sizeof a.history[k].xi), 0)
        << "history xi " << k;
  }
  EXPECT_EQ(a.step, b.step);
  EXPECT_TRUE(same_bits(a.t, b.t));
  EXPECT_EQ(a.rng_state, b.rng_state);
  EXPECT_EQ(a.config_yaml, b.config_yaml);
  EXPECT_EQ(a.profiles.bins, b.profiles.bins);
  EXPECT_EQ(a.profiles.samples, b.profiles.samples);
  EXPECT_TRUE(same_bits(a.profiles.box.lz, b.profiles.box.lz));
  EXPECT_TRUE(same_bits(a.profiles.phi_sum, b.profiles.phi_sum));
  EXPECT_TRUE(same_bits(a.profiles.mass_sum, b.profiles.mass_sum));
  EXPECT_TRUE(same_bits(a.profiles.momentum_y_sum, b.profiles.momentum_y_sum));
  EXPECT_TRUE(same_bits(a.profiles.fluctuation_sum, b.profiles.fluctuation_sum));
  EXPECT_EQ(a.info.config_yaml, b.info.config_yaml);
  EXPECT_EQ(a.info.seed, b.info.seed);
  expect_same_record(a.record, b.record);
}

// Runs a shell command, returning its exit status and output.
int run(const std::string& cmd, std::string* output = nullptr) {
  FILE* f = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!f) return -1;
  std::string out;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, f)) out += buf;
  const int status = ::pclose(f);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(Sha256, KnownVectorsOfFips180) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, AgreesWithCoreutilsAcrossEveryPaddingBoundary) {
  // Lengths 0..130 cross the 55/56- and 64-byte boundaries of the padding rule twice.
  TempDir dir;
  std::string text, paths;
  std::vector<std::string> messages;
  for (int len = 0; len <= 130; ++len) {
    const std::string path = dir.file(std::to_string(len) + ".msg");
    std::ofstream(path, std::ios::binary) << text;
    paths += " " + path;
    messages.push_back(text);
    text.push_back(static_cast<char>('!' + len % 90));
  }
  std::string out;
  ASSERT_EQ(run("sha256sum" + paths, &out), 0) << out;
  std::istringstream lines(out);
  for (const std::string& m : messages) {
    std::string digest, name;
    ASSERT_TRUE(lines >> digest >> name) << "sha256sum printed too few lines";
    EXPECT_EQ(sha256_hex(m), digest) << "message length " << m.size();
  }
}

TEST(RunFile, RoundTripIsBitExactAndHasEveryRootAttribute) {
  TempDir dir;
  std::mt19937_64 rng(1);
  const RunInfo info = sample_info();
  const RunRecord rec = sample_record(rng);
  const std::string path = dir.file("run.h5");
  write_run_file(path, info, rec);
  EXPECT_FALSE(fs::exists(path + ".tmp")) << "temporary left behind";
  RunInfo back;
  RunRecord rec_back;
  read_run_file(path, back, rec_back);
  expect_same_record(rec, rec_back);
  EXPECT_EQ(back.config_yaml, info.config_yaml);
  EXPECT_EQ(back.seed, info.seed);
  EXPECT_EQ(back.n_particles, info.n_particles);
  EXPECT_TRUE(same_bits(back.phi_actual, info.phi_actual));
  EXPECT_TRUE(same_bits(back.dt, info.dt));
  EXPECT_EQ(back.wall_lo, "flat-rough");
  EXPECT_EQ(back.wall_hi, "bumpy-smooth");
  EXPECT_EQ(back.box, info.box);
  EXPECT_EQ(back.d, info.d);
  EXPECT_EQ(back.g, info.g);
  EXPECT_EQ(back.gravity, info.gravity);
  EXPECT_EQ(back.bumpy_spacing, info.bumpy_spacing);
  EXPECT_EQ(back.threads, 2);
  EXPECT_EQ(back.started, info.started);
  EXPECT_EQ(back.finished, info.finished);
  EXPECT_EQ(back.wall_time_s, info.wall_time_s);
  EXPECT_EQ(back.git_commit, engine_git_commit()) << "writer fills git_commit";
  EXPECT_FALSE(back.host.empty()) << "writer fills host";
  EXPECT_EQ(back.created.size(), 20u)
      << "ISO 8601 UTC, e.g. 2026-12-15T00:12:34Z: " << back.created;
}

TEST(RunFile, H5pyReadsEveryDatasetAndAttributeAndTheXdmfResolves) {
  // An independent reader (h5py under Debian's python) checks names, shapes, dtypes, values and
  // that every DataItem of run.xdmf names a dataset of the stated dimensions.
  TempDir dir;
  std::mt19937_64 rng(2);
  const RunInfo info = sample_info();
  const RunRecord rec = sample_record(rng, 5, 7, 3, 4, 3);
  const std::string path = dir.file("run.h5");
  write_run_file(path, info, rec);
  ASSERT_TRUE(fs::exists(dir.file("run.xdmf")));
  std::string out;
  const int rc = run(std::string("/usr/bin/python3 ") + CHUTEWAVE_CHECK_SCRIPT + " " + path +
                         " --rows 7 --windows 3 --bins 4 --snapshots 3 --particles 5 --sha256 " +
                         sha256_hex(info.config_yaml),
                     &out);
  EXPECT_EQ(rc, 0) << out;
}

TEST(RunFile, InitialStateRecordRoundTripsAndH5pyChecksIt) {
  // A run started from a file (issue 21) carries initial_file, initial_sha256, initial_time and
  // the JSON record initial_state; checkpoints carry them too, so a resumed run keeps them.
  TempDir dir;
  std::mt19937_64 rng(21);
  RunInfo info = sample_info();
  info.initial_file = "/runs/FR-FR/phi0.52/seed2/run.h5";
  info.initial_sha256 = std::string(64, 'a');
  info.initial_time = 4.0;
  info.initial_state =
      "{\"file\": \"/runs/FR-FR/phi0.52/seed2/run.h5\", \"kind\": \"run\", "
      "\"sha256\": \"" +
      info.initial_sha256 +
      "\", \"t\": 4.0, "
      "\"operations\": [{\"op\": \"thin\", \"phi_target\": 0.5}]}";
  const std::string path = dir.file("run.h5");
  write_run_file(path, info, sample_record(rng, 5, 7, 3, 4, 3));
  RunInfo back;
  RunRecord rec;
  read_run_file(path, back, rec);
  EXPECT_EQ(back.initial_file, info.initial_file);
  EXPECT_EQ(back.initial_sha256, info.initial_sha256);
  ASSERT_TRUE(back.initial_time);
  EXPECT_EQ(*back.initial_time, 4.0);
  EXPECT_EQ(back.initial_state, info.initial_state);
  std::string out;
  EXPECT_EQ(run(std::string("/usr/bin/python3 ") + CHUTEWAVE_CHECK_SCRIPT + " " + path, &out), 0)
      << out;

  Checkpoint cp = sample_checkpoint(rng, 3);
  cp.info = info;
  write_checkpoint(dir.file("c.h5"), cp);
  EXPECT_EQ(read_checkpoint(dir.file("c.h5")).info.initial_state, info.initial_state);

  // A record whose hash disagrees with its attribute is refused by the checker.
  info.initial_sha256 = std::string(64, 'b');
  write_run_file(dir.file("bad.h5"), info, sample_record(rng, 5, 7, 3, 4, 3));
  EXPECT_NE(
      run(std::string("/usr/bin/python3 ") + CHUTEWAVE_CHECK_SCRIPT + " " + dir.file("bad.h5"),
          &out),
      0);
  EXPECT_NE(out.find("initial_sha256"), std::string::npos) << out;
}

TEST(RunFile, EmptyRecordStillWritesEveryDataset) {
  TempDir dir;
  RunRecord rec;
  rec.z_edges = {0.0, 0.5, 1.0};
  const std::string path = dir.file("run.h5");
  write_run_file(path, sample_info(), rec);
  std::string out;
  const int rc = run(std::string("/usr/bin/python3 ") + CHUTEWAVE_CHECK_SCRIPT + " " + path +
                         " --rows 0 --windows 0 --bins 2 --snapshots 0 --particles 0",
                     &out);
  EXPECT_EQ(rc, 0) << out;
}

TEST(RunFile, XdmfDescribesEachSnapshotAsAPointCloud) {
  std::mt19937_64 rng(3);
  const RunRecord rec = sample_record(rng, 4, 1, 0, 2, 2);
  const std::string x = xdmf_text("run.h5", rec);
  EXPECT_NE(x.find("<Xdmf Version=\"3.0\">"), std::string::npos);
  EXPECT_NE(x.find("CollectionType=\"Temporal\""), std::string::npos);
  EXPECT_NE(x.find("TopologyType=\"Polyvertex\" NumberOfElements=\"4\""), std::string::npos);
  EXPECT_NE(x.find("run.h5:/snapshots/1/position"), std::string::npos);
  EXPECT_NE(x.find("<Time Value=\"0.5\"/>"), std::string::npos);
}

TEST(RunFile, WriterDyingMidFileLeavesNoFinalFile) {
  TempDir dir;
  std::mt19937_64 rng(4);
  const std::string path = dir.file("run.h5");
  output_testing::fault_hook = [](std::string_view stage) {
    if (stage == "run:datasets") throw std::runtime_error("injected fault");
  };
  EXPECT_THROW(write_run_file(path, sample_info(), sample_record(rng)), std::runtime_error);
  output_testing::fault_hook = nullptr;
  EXPECT_FALSE(fs::exists(path)) << "a half-written run.h5 must not appear under its final name";
  EXPECT_FALSE(fs::exists(path + ".tmp")) << "the temporary is cleaned up";
  EXPECT_FALSE(fs::exists(dir.file("run.xdmf")));
}

TEST(RunFile, UnwritableDirectoryIsAnInputErrorNamingTheFile) {
  try {
    write_run_file("/nonexistent-dir-chutewave/run.h5", sample_info(), RunRecord{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir-chutewave/run.h5"), std::string::npos)
        << e.what();
  }
}

TEST(Checkpoint, RoundTripIsBitExact) {
  TempDir dir;
  std::mt19937_64 rng(5);
  const Checkpoint cp = sample_checkpoint(rng);
  const std::string path = checkpoint_path(dir.file("run.h5"));
  EXPECT_EQ(path, dir.file("run.h5.checkpoint.h5"));
  write_checkpoint(path, cp);
  const Checkpoint back = read_checkpoint(path);
  expect_same_checkpoint(cp, back);
  // The restored RNG continues the same sequence.
  std::mt19937_64 a(42), b;
  a.discard(1000);
  std::istringstream(back.rng_state) >> b;
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a(), b());
}

TEST(Checkpoint, RestoredProfileAccumulatorContinuesIdentically) {
  TempDir dir;
  Particles p;
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(0.001, 0.009), v(-1.0, 1.0);
  for (auto* col : {&p.wx, &p.wy, &p.wz, &p.fx, &p.fy, &p.fz, &p.tx, &p.ty, &p.tz, &p.inertia})
    col->assign(30, 0.0);
  for (int i = 0; i < 30; ++i) {
    p.x.push_back(u(rng)), p.y.push_back(u(rng)), p.z.push_back(u(rng));
    p.vx.push_back(v(rng)), p.vy.push_back(v(rng) - 3), p.vz.push_back(v(rng));
    p.radius.push_back(0.001), p.mass.push_back(1e-5 * (1 + 0.1 * v(rng)));
  }
  ProfileAccumulator straight(Box{0.01, 0.01, 0.01}, 5);
  straight.add(p);
  Checkpoint cp = sample_checkpoint(rng);
  cp.profiles = straight;
  write_checkpoint(dir.file("c.h5"), cp);
  ProfileAccumulator resumed = read_checkpoint(dir.file("c.h5")).profiles;
  straight.add(p);
  resumed.add(p);
  const ProfileWindow a = straight.take_window(1.0), b = resumed.take_window(1.0);
  EXPECT_TRUE(same_bits(a.phi, b.phi));
  EXPECT_TRUE(same_bits(a.vy, b.vy));
  EXPECT_TRUE(same_bits(a.temperature, b.temperature));
}

class CheckpointCrash : public ::testing::TestWithParam<const char*> {};

TEST_P(CheckpointCrash, PreviousCheckpointSurvivesAWriterDyingMidWrite) {
  TempDir dir;
  std::mt19937_64 rng(7);
  const std::string path = dir.file("run.h5.checkpoint.h5");
  const Checkpoint first = sample_checkpoint(rng, 6);
  write_checkpoint(path, first);
  Checkpoint second = sample_checkpoint(rng, 8);
  second.step = 2 * first.step;
  const std::string stage = GetParam();
  output_testing::fault_hook = [&](std::string_view s) {
    if (s == stage) throw std::runtime_error("injected fault at " + stage);
  };
  EXPECT_THROW(write_checkpoint(path, second), std::runtime_error);
  output_testing::fault_hook = nullptr;
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  const Checkpoint back = read_checkpoint(path);
  EXPECT_EQ(back.step, first.step) << "the previous checkpoint must be the one on disk";
  expect_same_checkpoint(first, back);
}

INSTANTIATE_TEST_SUITE_P(Stages, CheckpointCrash,
                         ::testing::Values("checkpoint:state", "checkpoint:record",
                                           "checkpoint:before-rename"));

TEST(Checkpoint, StaleTemporaryOfAKilledWriterIsReplaced) {
  TempDir dir;
  std::mt19937_64 rng(8);
  const std::string path = dir.file("run.h5.checkpoint.h5");
  std::ofstream(path + ".tmp") << "half a checkpoint from a writer that got SIGKILL";
  const Checkpoint cp = sample_checkpoint(rng);
  write_checkpoint(path, cp);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  expect_same_checkpoint(cp, read_checkpoint(path));
}

void expect_input_error(const std::function<void()>& f, const std::string& file,
                        const std::string& what) {
  try {
    f();
    FAIL() << "expected InputError mentioning " << what;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(file), std::string::npos) << "message should name the file: " << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << "message should say '" << what << "': " << msg;
  }
}

TEST(BadFiles, MissingTextTruncatedUnformattedAndWrongKindAreInputErrors) {
  TempDir dir;
  const std::string missing = dir.file("missing.h5");
  expect_input_error([&] { read_checkpoint(missing); }, missing, "not an HDF5 file");
  expect_input_error([&] { read_last_snapshot(missing, 2500); }, missing, "does not exist");

  const std::string text = dir.file("text.h5");
  std::ofstream(text) << "x,y,z\n1,2,3\n";
  expect_input_error([&] { read_last_snapshot(text, 2500); }, text, "not an HDF5 file");

  const std::string plain = dir.file("plain.h5");
  H5Fclose(H5Fcreate(plain.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  expect_input_error([&] { read_last_snapshot(plain, 2500); }, plain, "no 'format' attribute");

  std::mt19937_64 rng(9);
  const std::string run_path = dir.file("run.h5");
  write_run_file(run_path, sample_info(), sample_record(rng));
  expect_input_error([&] { read_checkpoint(run_path); }, run_path, "not a checkpoint");

  // A checkpoint cut short (as a copy interrupted by a full disk would be): an error, no crash.
  const std::string cp_path = dir.file("c.h5");
  write_checkpoint(cp_path, sample_checkpoint(rng, 2000));
  const auto size = fs::file_size(cp_path);
  const std::string cut = dir.file("cut.h5");
  fs::copy_file(cp_path, cut);
  fs::resize_file(cut, size / 2);
  EXPECT_THROW(read_checkpoint(cut), InputError);

  RunRecord no_snapshots;
  no_snapshots.z_edges = {0.0, 1.0};
  const std::string empty = dir.file("empty.h5");
  write_run_file(empty, sample_info(), no_snapshots);
  expect_input_error([&] { read_last_snapshot(empty, 2500); }, empty, "no /snapshots");
}

TEST(LastSnapshot, TakesTheLatestSnapshotOfARunAndTheStateOfACheckpoint) {
  TempDir dir;
  std::mt19937_64 rng(10);
  RunRecord rec = sample_record(rng, 3, 1, 0, 1, 3);
  for (auto& s : rec.snapshots) s.radius = {0.001, 0.0011, 0.0009};
  std::swap(rec.snapshots[1].t, rec.snapshots[2].t);  // largest t is snapshot 1
  const std::string path = dir.file("run.h5");
  write_run_file(path, sample_info(), rec);
  const Particles p = read_last_snapshot(path, 2500.0);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_TRUE(same_bits(p.x[2], rec.snapshots[1].position[6]));
  EXPECT_TRUE(same_bits(p.vz[1], rec.snapshots[1].velocity[5]));
  EXPECT_TRUE(same_bits(p.wy[0], rec.snapshots[1].omega[1]));
  const double m = 2500.0 * 4.0 / 3.0 * M_PI * 0.0011 * 0.0011 * 0.0011;
  EXPECT_NEAR(p.mass[1], m, 1e-15 * m);
  EXPECT_NEAR(p.inertia[1], 0.4 * m * 0.0011 * 0.0011, 1e-15 * m * 1e-6);
  EXPECT_EQ(p.fx[0], 0.0);

  Checkpoint cp = sample_checkpoint(rng, 4);
  cp.particles.radius = {0.001, 0.001, 0.001, 0.001};
  write_checkpoint(dir.file("c.h5"), cp);
  const Particles q = read_last_snapshot(dir.file("c.h5"), 1000.0);
  ASSERT_EQ(q.size(), 4u);
  EXPECT_TRUE(same_bits(q.z, cp.particles.z));
  EXPECT_TRUE(same_bits(q.vy, cp.particles.vy));
}

}  // namespace
}  // namespace chutewave
