#pragma once
// A run's files (docs/design.md §3): run.h5 (+ run.xdmf for ParaView) and checkpoints, both HDF5
// through the C API, both written under a temporary name and renamed when complete, so that a
// crash or kill never leaves a file that looks complete and the previous checkpoint survives a
// crash while the next one is written.
//
// run.h5 layout (names are the contract of docs/design.md §3; extras marked +):
//   root attributes  format = "chutewave-run/1", engine_version, git_commit ("<sha>[-dirty]"),
//                    created, host, threads, config_yaml, config_sha256, seed, n_particles,
//                    phi_actual, dt, wall_lo, wall_hi, box [3], d, g (= |gravity|, m/s^2),
//                    + gravity [3], + bumpy_spacing [2] (lo, hi; 0 for a flat wall),
//                    + wall_lo_params, + wall_hi_params (JSON: each wall's parameters and
//                    derived lattice numbers, walls/walls.hpp wall_params_json),
//                    + compiler, + compiler_flags, + started, + finished, + wall_time_s,
//                    + initial_file, + initial_sha256, + initial_time (absent for a CSV
//                    source), + initial_state (JSON: source, operations, chain; see
//                    setup/initial_state.hpp): only for a run whose initial state came from
//                    a file
//   /series/         t [S], com [S,3], vel [S,3], ke, temperature, temperature_lo,
//                    temperature_hi [S], wall_force_lo, wall_force_hi [S,3], contacts [S] int64,
//                    max_overlap [S]
//   /profiles/       z_edges [B+1], t [P], phi, vy, temperature [P,B]
//   /snapshots/<k>/  attribute t; position, velocity, omega [N,3], radius [N]; k = 0, 1, ...
//   + /xdmf/vertices [N,1] int64 0..N-1: the Polyvertex connectivity run.xdmf references
// Strings are variable-length UTF-8 (h5py reads them as str). Times are ISO 8601 UTC.
//
// A checkpoint (<RUN.h5>.checkpoint.h5) has format = "chutewave-checkpoint/1", the same root
// attributes, the same /series, /profiles, /snapshots, plus attributes step, t and
//   /state/          position, velocity, omega, force, torque [N,3]; radius, mass, inertia [N]
//   /history/        i, j [H] int64, xi [H,3]
//   /rng_state       scalar string dataset (std::mt19937_64 operator<< text)
//   /profile_accumulator/  attributes lx, ly, lz, bins, samples; datasets phi_sum, mass_sum,
//                    momentum_y_sum, fluctuation_sum [B]
// Every double is stored as IEEE binary64, so a checkpoint round trip is bit-exact.
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/sha256.hpp"  // sha256_hex, used for config_sha256
#include "observables/observables.hpp"
#include "observables/record.hpp"
#include "particles/particles.hpp"

namespace chutewave {

inline constexpr const char* run_format = "chutewave-run/1";
inline constexpr const char* checkpoint_format = "chutewave-checkpoint/1";

// What the root attributes need that the record does not hold.
struct RunInfo {
  std::string config_yaml;  // the resolved config (every key, defaults filled), verbatim
  std::uint64_t seed = 0;
  std::int64_t n_particles = 0;
  double phi_actual = 0.0;
  double dt = 0.0;
  std::string wall_lo, wall_hi;  // "flat-rough" / "bumpy-smooth" / a custom wall's label
  std::string wall_lo_params, wall_hi_params;  // JSON objects; "" in files written before them
  std::array<double, 3> box{};                 // Lx, Ly, Lz, m
  double d = 0.0;                              // nominal diameter, m
  double g = 0.0;                              // |gravity|, m/s^2
  std::array<double, 3> gravity{};
  std::array<double, 2> bumpy_spacing{};  // stretched lattice spacing used (lo, hi), 0 if flat
  // Each bumpy wall's spheres as rows (x, y, z, d), the layer the run used (lo, hi; empty for a
  // flat wall): a random layer cannot be rebuilt from its parameters outside the engine, and a
  // second engine (bench/wave_compare.py) needs its spheres. Not read back: a run recomputes them.
  std::array<std::vector<double>, 2> wall_spheres;
  int threads = 1;
  std::string created, started, finished;  // ISO 8601 UTC; created filled by the writer if empty
  double wall_time_s = 0.0;
  // Filled by the writer when empty: from chutewave_version.hpp and gethostname().
  std::string engine_version, git_commit, host;
  // Provenance of an initial state read from a file; all empty for a random packing.
  std::string initial_file, initial_sha256;
  std::optional<double> initial_time;  // the source's time, s (none for a CSV source)
  std::string initial_state;           // JSON object
  // time.settle's record (settle/settle.hpp): JSON object; empty for a run without settle, and
  // in checkpoints (a resumed run judges its windows again from the series).
  std::string settle;
};

// Everything a resumed run needs to continue bit-for-bit.
struct Checkpoint {
  RunInfo info;
  Particles particles;  // every array, forces and torques included (velocity Verlet needs them)
  std::vector<ContactHistoryEntry> history;
  std::uint64_t step = 0;
  double t = 0.0;
  std::string rng_state;
  RunRecord record;
  ProfileAccumulator profiles;
  std::string config_yaml;  // the resolved config the run was started with
};

// "<commit>" or "<commit>-dirty" from the build's version header.
std::string engine_git_commit();

// Writes run.h5 atomically and <stem>.xdmf beside it (also atomically; snapshots as point
// clouds referencing the HDF5 datasets). Throws InputError naming the file if it cannot be
// created (e.g. the directory does not exist).
void write_run_file(const std::string& path, const RunInfo& info, const RunRecord& record);

// The XDMF 3 text for the snapshots of record, referencing h5_name (a path relative to the
// .xdmf file) — one Polyvertex grid per snapshot in a temporal collection.
std::string xdmf_text(const std::string& h5_name, const RunRecord& record);

// Path of the checkpoint that belongs to a run file: "<RUN.h5>.checkpoint.h5".
inline std::string checkpoint_path(const std::string& run_path) {
  return run_path + ".checkpoint.h5";
}

void write_checkpoint(const std::string& path, const Checkpoint& cp);
// Throws InputError naming the file and what is wrong (missing, not HDF5, wrong format, ...).
Checkpoint read_checkpoint(const std::string& path);

// Reads a run file back (info + record), for tests and tools. Throws InputError like above.
void read_run_file(const std::string& path, RunInfo& info, RunRecord& record);

// The last snapshot of a run file (the one with the largest t), or the state of a checkpoint,
// as particles of the given density (mass = rho pi d^3/6, inertia = 2/5 m r^2; forces zero).
Particles read_last_snapshot(const std::string& h5_path, double density);

// A state to start a run from, with what it came from: read_last_snapshot's particles, the
// file's root attributes, the time of that state and, for a checkpoint, its contact springs.
struct StoredState {
  bool checkpoint = false;
  RunInfo info;
  double t = 0.0;
  Particles particles;
  std::vector<ContactHistoryEntry> history;  // empty for a run file (snapshots hold no springs)
};
StoredState read_stored_state(const std::string& h5_path, double density);

// Fault injection for the atomicity tests. The writers call the hook at named stages
// ("run:datasets", "checkpoint:state", "checkpoint:record", "checkpoint:before-rename");
// a hook that throws simulates a writer that dies there. In addition, the environment variables
// CHUTEWAVE_TEST_CHECKPOINT_PAUSE=<seconds> and CHUTEWAVE_TEST_RUN_FILE_PAUSE=<seconds> make
// the writers sleep at "checkpoint:record" and "run:datasets" (temporary file half-written), so
// the robustness tests can SIGKILL a real run in the middle of writing either file.
namespace output_testing {
extern std::function<void(std::string_view stage)> fault_hook;
}

}  // namespace chutewave
