#pragma once
// A run's initial state from another run's state, transformed (particles.initial, issue 21):
//   particles: {initial: {file: RUN.h5 | CHECKPOINT.h5 | particles.csv,
//                         replicate: [nx, ny], phi: target, perturb: m/s}}
// The operations are applied in this order, each optional:
//  1. replicate: the state tiled nx x ny times across the periodic x and y directions. Copy
//     (a, b) holds the source's particles shifted by (a Lx, b Ly), velocities and spins equal.
//     The source's box is the run file's or checkpoint's `box` attribute; a CSV carries no box,
//     so its box is taken to be the run's box divided by (nx, ny). The run's box must equal the
//     tiled box to a relative 1e-9 in each direction (otherwise InputError naming both).
//  2. phi: thinning at random to the target solid fraction. The particles are put in a random
//     order (a Fisher-Yates shuffle, std::mt19937_64 seeded from the run's seed and the tag
//     "thin"), and particles are removed along that order; the number removed is the one whose
//     solid fraction is nearest the target (on a tie, the lower one). The kept particles keep
//     their bits and their relative order. A target above the solid fraction before thinning,
//     or one that would remove every particle, is an InputError naming particles.initial.phi.
//  3. perturb: each velocity component gains a number uniform in [-perturb, perturb]
//     (std::mt19937_64 from the seed and the tag "perturb"), minus the mass-weighted mean of
//     what was added, so the mean flow (momentum) stays the source's; spins are unchanged.
// Replicating first, then thinning, removes different particles from each copy, so the copies
// differ even without perturb; perturb acts on the final particles only.
//
// Contact springs: a checkpoint holds the tangential springs; a run file's snapshots and a CSV
// do not, and then every spring starts at zero (as for a random packing). From a checkpoint:
// a pair spring is kept when both particles are kept; in a replicated state a pair (i, j) of
// the source becomes, in each copy of i, the pair with the copy of j whose image touched i
// across the source's periodic boundary (the spring negated when the pair's order flips, since
// it is stored for v_i - v_j). Springs with a flat wall follow their particle into every copy
// when the run's wall on that side is flat with friction > 0; springs with the spheres of a
// bumpy wall are kept only without replication and when that wall's parameters and lattice
// equal the source's (a tiled lattice may be stretched differently). The first force evaluation
// of the run advances every kept spring by one step, v_t dt, as it does at every start.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "particles/particles.hpp"

namespace chutewave {

// Particles with their contact springs (ContactHistoryEntry indices into the particles).
struct StateWithSprings {
  Particles particles;
  std::vector<ContactHistoryEntry> history;
};

// Total particle volume / (lx ly lz), summed in index order.
double solid_fraction(const Particles& particles, const Box& box);

// Operation 1 above. Positions must lie in [0, src.lx) x [0, src.ly); copy c = a + nx b holds
// particles c N .. c N + N - 1. Springs with bumpy-wall spheres (entry j <= -3) are dropped.
void replicate(StateWithSprings& state, const Box& src, int nx, int ny);

// Operation 2 above. Returns the number of particles removed. Throws InputError naming
// particles.initial.phi when target > solid_fraction(state, box) or nothing would remain.
std::size_t thin(StateWithSprings& state, const Box& box, double target, std::uint64_t seed);

// The random order of thinning for n particles (exposed for tests).
std::vector<std::size_t> thinning_order(std::size_t n, std::uint64_t seed);

// Operation 3 above.
void perturb(Particles& particles, double scale, std::uint64_t seed);

// What a state from a file came from and what was done to it (for chute validate and for the
// run.h5 attributes initial_file, initial_sha256, initial_time, initial_state).
struct InitialStep {
  std::string what;  // "source", "replicate 5 x 2", "thin to phi 0.5", "perturb 0.05 m/s"
  std::size_t n = 0;
  double phi = 0.0;
};
struct InitialOrigin {
  std::string file;                // as the config resolved it
  std::string kind;                // "run" (its last snapshot), "checkpoint" or "csv"
  std::string sha256;              // of the file's bytes
  std::optional<double> t;         // the source state's time, s (none for a CSV)
  Box box;                         // the source's box (for a CSV: assumed, see above)
  std::vector<InitialStep> steps;  // steps[0] is the source as read
  std::size_t springs_source = 0;  // springs the source holds (checkpoints only)
  std::size_t springs_kept = 0;    // of the final state
  std::string json;                // run.h5 attribute initial_state
};

// Lines for `chute validate`: the source, then N and phi after each operation, and the springs.
std::string describe_initial(const InitialOrigin& origin);

}  // namespace chutewave
