#pragma once
// Time integration and the run loop (docs/design.md §2-3).
//
// Simulation: velocity Verlet for translation and rotation (spheres: no orientation needed).
// One step: half kick (F(t), tau(t)) -> drift -> neighbour rebuild if the skin requires it ->
// forces at the new positions with the half-step velocities (as LIGGGHTS does) -> half kick.
//
// Determinism: force sums do not depend on the neighbour list's build history. Pair forces are
// computed per pair (in parallel over contiguous blocks of rows, thread_blocks.hpp), then each
// particle sums its pairs in a fixed order: as first member by ascending partner, then as second
// member by ascending first member; a pair out of contact contributes an exact zero. The sums are
// therefore also independent of the thread count and of how the blocks are split, and a run may
// be checkpointed at any step: on resume the list is rebuilt from the stored positions and the
// stored springs are put back.
//
// Spatial sorting: at every neighbour rebuild the particles are stored in cell order (memory
// locality of the force loop). The list keys pairs and sum orders by the particles' original
// indices (neighbor_list.hpp), so every result is bit for bit that of the unsorted engine; the
// public view particles() and everything exported (checkpoints, history, diagnostics) use the
// original order and indices.
//
// run_simulation: samples /series every output.sample_every, accumulates profiles at each sample
// and closes a window every output.profile_every, snapshots at output.snapshots, checkpoints
// every output.checkpoint_every wall seconds and on SIGTERM/SIGINT, progress on stderr.
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "integrator/team_barrier.hpp"
#include "integrator/thread_blocks.hpp"
#include "neighbor/neighbor_list.hpp"
#include "observables/observables.hpp"
#include "particles/particles.hpp"
#include "walls/walls.hpp"

namespace chutewave {

// Verlet skin as a fraction of the nominal diameter: the first list's, and the largest (the box
// check is made for it). The list is rebuilt when a particle has moved skin/2 relative to the
// mean flow. Every pair within the skin is tested at every step, and a build costs 10-25 steps
// of work: with tuning::adaptive_skin each rebuild sets the skin that would have made the last
// list last target_list_steps, within [smallest_skin_fraction, skin_fraction] d, and a list
// that outlives twice that while holding many pairs that do not touch (a jammed packing) is
// rebuilt with a smaller skin. Measured (bench/ states, 2026-12-17, in-process A/B): 1.11-1.16x
// faster than a fixed 0.1 d on 1 thread, 1.09-1.14x on 2, builds included; a target of 100
// steps beat 200 by 3-8 % and 400 by 17 %; a smallest skin of 0.01 d gained nothing. Results do
// not depend on the skin (forces are bit-identical whatever the list's build history). The
// largest skin was 0.1 d until issue 36: in the thin chute's sheared band (FR-FR 0.50) the skin
// sat at that cap and list builds took 31 % of a run's samples (perf, dt = 2 us); with 0.3 d they
// take 20 %, and a run 1.2x less CPU time at 2 us, 1.4x at 4 us; 0.5 d gained no more
// (docs/benchmarks.md, 2026-12-25).
inline constexpr double skin_fraction = 0.3;
inline constexpr double smallest_skin_fraction = 0.02;
inline constexpr std::uint64_t target_list_steps = 100;
// Numerical guard (docs/design.md §3): overlap beyond this fraction of d stops the run; above the
// warning fraction the run warns once.
inline constexpr double overlap_fail_fraction = 0.30;
inline constexpr double overlap_warn_fraction = 0.10;

class Simulation {
 public:
  // Takes the particles (positions inside the box, masses and inertia filled). Forces of the
  // initial state are computed unless initial_forces is false (resume: they are in the
  // checkpoint, and recomputing would advance the springs a second time). initial_springs
  // (a state from a checkpoint, setup/initial_state.hpp) are imported before those forces.
  Simulation(const Config& cfg, Particles particles, bool initial_forces = true,
             const std::vector<ContactHistoryEntry>& initial_springs = {});
  // The geometry checks of the constructor without particles (for `chute validate`): the
  // periodic box must hold the neighbour cutoff twice, a bumpy wall its lattice. InputError.
  static void check_geometry(const Config& cfg, double max_diameter);

  // n velocity Verlet steps; throws NumericalError with a diagnostic at the step that failed.
  // The same bits as n calls of step(), faster: the threads stay in one parallel region
  // between neighbour rebuilds.
  void advance(std::uint64_t n);
  void step() { advance(1); }

  // The particles in their original order: while the storage is sorted, a copy refreshed by
  // each call, so fetch it again after stepping rather than keeping the reference.
  const Particles& particles() const;
  // Mutable access (tests): puts the storage back into the original order first, which undoes
  // the spatial sort until the next rebuild. A name of its own, so that no read goes through it
  // by accident (a run once did, and ran unsorted).
  Particles& edit_particles();
  std::uint64_t step_count() const { return steps; }
  double time() const { return static_cast<double>(steps) * cfg.time.dt; }
  void set_step(std::uint64_t s) { steps = s; }

  // Of the last force evaluation: contacts (particle-particle and particle-wall), the largest
  // overlap (m) and the force of the particles on each wall (summed in index order).
  std::int64_t contacts() const { return n_contacts; }
  double max_overlap() const { return max_delta; }
  WallLoads wall_loads() const;

  // Springs of every touching contact (pairs and flat-rough walls), for checkpoints.
  std::vector<ContactHistoryEntry> export_history() const;
  void import_history(const std::vector<ContactHistoryEntry>& h);  // throws InputError

  const NeighborList& neighbors() const { return nl; }
  // Each thread's particle slots in the parallel regions; tests set an uneven split.
  ThreadBlocks& thread_blocks() { return blocks; }
  const WallSet& walls() const { return ws; }
  const Config& config() const { return cfg; }
  // False while the storage is sorted (spatial sorting, above); for tests.
  bool stored_in_original_order() const { return identity; }
  // Total energy: translational + rotational kinetic + elastic energy of every contact (J); the
  // potential energy of gravity is -sum m g.x. For energy balances in tests.
  double kinetic_energy() const;
  double elastic_energy() const;

  // Messages for the user (the overlap warning), collected here and printed by the run loop.
  mutable std::vector<std::string> warnings;

 private:
  // Up to max_steps steps (at least one) in one parallel region, ending early after a step
  // that needs a neighbour rebuild or whose overlap the run must report; returns the steps done.
  std::uint64_t run_steps(std::uint64_t max_steps);
  // Forces and torques at the current positions; kick: then the second half kick of a step.
  void compute_forces(bool kick);
  // The parts of a step for thread t's slots [b, e), called by every thread of a region:
  // first half kick and drift with the stored forces (drift_results, disp_sums), after what
  // the last step's gather left to it: nothing, the free particles (their forces and second
  // half kick), or every particle's second half kick;
  enum class Pending { none, free_particles, kick };
  void drift_block(int t, std::size_t b, std::size_t e, Pending pending = Pending::none);
  // pass 1: forces of the pairs of rows [b, e), and of the walls on particles [b, e) (stored in
  // wall_push); each adds its contacts and largest overlap to the arguments;
  void pair_forces(int t, std::size_t b, std::size_t e, std::int64_t& count, double& worst);
  void wall_forces(std::size_t b, std::size_t e, std::int64_t& count, double& worst);
  void wall_terms(std::size_t i, std::int64_t& count, double& worst);  // one particle's walls
  // pass 2, after a barrier: each particle's forces summed and stored, then (kick) its second
  // half kick; contacts: those pass 1 found in these rows. drift_thread >= 0 (with kick only):
  // then the next step's drift_block of [b, e) as that thread, which takes over part of the
  // kick (Pending).
  void gather_forces(std::size_t b, std::size_t e, bool kick, std::int64_t contacts,
                     int drift_thread);
  // InputError for particle i of the initial state without positive radius, mass and inertia;
  // NumericalError when it lies outside the walls or is not finite (guards.cpp).
  void check_initial_particle(std::size_t i) const;
  // NumericalError naming the first particle that a drift found bad, if any.
  void throw_if_bad() const;
  // A step with this largest overlap ends a run of steps: check_overlap() fails or warns.
  bool overlap_stops(double worst) const;
  // Threads for the step's regions; their blocks and force scratch sized for them.
  int prepare_team();
  // After the drift of the list's age-th step: no particle is bad, the skin still guarantees
  // the list, and no smaller skin is due (next_skin).
  bool list_holds(std::size_t n, std::uint64_t age) const;
  // tuning::adaptive_skin: the skin for the next build, from the age of the list and the
  // largest squared deviation from the mean displacement reached (target_list_steps).
  double next_skin(std::uint64_t age, double max_dev2) const;
  void check_overlap() const;
  // Stores the particles in the order of slots `order` (new slot k = old slot order[k]) and
  // rebuilds the neighbour list.
  void reorder_and_build(const std::vector<std::int32_t>& order);
  // Neighbour rebuild, sorting first when tuning::spatial_sort is on.
  void rebuild();
  void refresh_inverses();  // inv_mass, inv_inertia from the stored particles

  Config cfg;
  Particles p;
  NeighborList nl;
  WallSet ws;
  std::uint64_t steps = 0;
  std::uint64_t list_age = 0;  // steps since the last neighbour build
  double list_dev2 = 0.0;      // largest squared deviation at the last rebuild test
  std::int64_t n_contacts = 0;
  double max_delta = 0.0;
  std::vector<double> load_lo[3], load_hi[3];  // per original index, summed in order on demand
  std::vector<std::uint8_t> near_wall[2];      // per slot: within reach of side s last time
  std::vector<double> disp_sums;               // step(): per-thread displacement sums
  struct alignas(64) DriftResult {             // step(): per thread, one cache line each
    double max_dev2 = 0.0;                     // rebuild test of its block
    std::size_t bad = 0;                       // smallest original index of a bad particle, or N
    double lo[3] = {0.0, 0.0, 0.0}, hi[3] = {0.0, 0.0, 0.0};  // its displacements' bounding box
  };
  std::vector<DriftResult> drift_results;
  struct alignas(64) ForceResult {  // run_steps(): per thread, this step's pass 1
    std::int64_t count = 0;         // contacts
    double worst = 0.0;             // largest overlap
  };
  std::vector<ForceResult> force_results;
  double drift_ref[3] = {0.0, 0.0, 0.0};  // the next drift's NeighborList::predicted_reference
  // Per slot, per side: the wall's force and torque on the particle in this step (wall_forces),
  // read by the gather where near_wall is set.
  std::vector<double> wall_push[2][6];
  ThreadBlocks blocks;  // each thread's slots in the parallel regions
  TeamBarrier barrier;  // between the phases of run_steps()
  // compute_forces() scratch, per thread: its rows' touch flags and touching pairs.
  struct PairScratch {
    std::vector<std::uint8_t> on;
    std::vector<std::int32_t> hot;
  };
  std::vector<PairScratch> pair_scratch;
  std::vector<std::int32_t> id;               // original index of the particle at each slot
  std::vector<double> inv_mass, inv_inertia;  // per slot: 1/m, 1/I
  bool inverses_stale = false;                // edit_particles() was called
  bool identity = true;                       // storage in the original order
  mutable Particles view;                     // particles() when the storage is sorted
  mutable bool view_valid = false;
  mutable bool warned_overlap = false;
};

struct RunOptions {
  std::string out_path;  // RUN.h5; the checkpoint is <RUN.h5>.checkpoint.h5
  int threads = 1;
  bool resume = false;
  std::ostream* progress = nullptr;  // stderr in the app; nullptr: silent
  bool progress_tty = false;         // rewrite one line (terminal) or print plain lines
};

enum class RunStatus { done, signalled };

// The whole run: initial state (or checkpoint), stepping, records, files. Throws InputError
// (bad input, before any file is written) and NumericalError (the last checkpoint is kept, no
// run file is written). Returns signalled after writing a checkpoint on SIGTERM/SIGINT.
RunStatus run_simulation(const Config& cfg, const RunOptions& opt);

// SIGTERM/SIGINT set a flag that the run loop polls once per step.
void install_signal_handlers();
bool stop_requested();
void clear_stop_request();
// Test hook: makes the run loop behave as if a signal arrived after step n (0: never).
void request_stop_after_step(std::uint64_t n);

}  // namespace chutewave
