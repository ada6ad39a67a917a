#pragma once
// Cell list + Verlet skin neighbour list, periodic in x and y, walls in z (docs/design.md §2).
//
// Half list in CSR form over the particles' storage slots, keyed by their original indices
// (id): row i holds the partners j with id[j] > id[i] within r_i + r_j + skin, sorted by id[j].
// Pair roles and sum orders therefore follow the original indices, and the forces are bit for bit
// the same however the particles are stored (the integrator sorts them spatially for locality).
// Beside each pair: its tangential spring xi (contact history) and the pair's force of the last
// evaluation (scratch for the gather pass, one cache line a pair). A rebuild carries xi over by
// merging the sorted old and new rows; pairs are keyed by particle index, never by periodic image,
// so a pair keeps its history when one of them crosses a periodic boundary.
//
// Rebuild criterion (docs/design.md §2 speed notes): displacement relative to the mean flow. With
// d_i the displacement of particle i since the last build and m their mean, a pair's separation
// changed by at most |d_i - d_j| <= |d_i - m| + |d_j - m|, so the list stays complete while 2 max_i
// |d_i - m| < skin, however fast the whole packing falls.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "config/config.hpp"
#include "neighbor/cell_grid.hpp"
#include "particles/particles.hpp"

namespace chutewave {

namespace tuning {
// Below this many particles the loops run on one thread: a fork/join and the barriers cost
// microseconds (far more on a loaded machine), more than a small system's step gains. Measured
// in the thin chute's wave (docs/benchmarks.md, AMD host): two threads 0.82x of one at 709
// particles, 0.93x at 941, 1.07x at 1179, 1.26x at 2357. Results do not depend on it (see
// integrator/simulation.hpp); tests set it to 0 to exercise the threaded paths.
inline std::size_t parallel_min_particles = 1100;
// Store the particles in cell order at every rebuild (integrator/simulation.hpp). Results do not
// depend on it either; tests switch it off to compare.
inline bool spatial_sort = true;
// In a force evaluation with few contacts, give the particles that touch nothing their gravity
// and half kick in a vectorised pass first (integrator/step_kernels.hpp). Results do not depend
// on it; tests and benchmarks compare the two.
inline bool free_particle_pass = true;
// Adapt the Verlet skin at each rebuild so that a list lasts about target_list_steps (integrator/
// simulation.hpp). Results do not depend on it; tests compare the two.
inline bool adaptive_skin = true;
}  // namespace tuning

class NeighborList {
 public:
  NeighborList() = default;
  // max_diameter: largest particle diameter; skin: the Verlet skin (m). Throws InputError when
  // the periodic box is too narrow for the minimum-image convention (lx, ly >= 2 cutoff).
  NeighborList(const Box& box, double max_diameter, double skin);

  // Rebuilds the list from the current (wrapped) positions, carrying contact history over, and
  // zeroes the displacement accumulators. Linear in N.
  void build(const Particles& p);  // particles in their original order (id = slot)
  // id[slot]: the original index of the particle stored at slot (a permutation of 0..N-1).
  void build(const Particles& p, const std::vector<std::int32_t>& id);
  // Slots in cell order (z, then y, then x; slot order within a cell): storing the particles in
  // this order keeps neighbours close in memory.
  std::vector<std::int32_t> spatial_order(const Particles& p) const;
  // True when the skin no longer guarantees completeness (criterion above, with the exact mean).
  bool needs_rebuild() const;
  // The same test as the integrator runs it, inside its drift (integrator/step_kernels.hpp):
  // against a reference vector predicted before the drift instead of the mean of the drifted
  // displacements. The bound above holds for any common vector m, and a prediction needs no
  // barrier between summing the displacements and testing them. The reference is the centre of
  // the displacements' bounding box, where the largest distance is smallest: a sheared flow's
  // displacements are skewed (the plug far from the slow wall layers, most particles in the
  // plug), and the mean, near the plug, leaves the slow layers up to twice as far as the centre
  // (in the thin chute's wave, measured: 3.6-4.6 m/s from the mean, 2.3-2.9 m/s from it). The
  // prediction is the last step's centre plus the last step's change of the mean; it misses the
  // centre by its change of pace times dt per step.
  void predicted_reference(double m[3]) const;
  // After a drift: the mean from the per-block displacement sums (added in block order), and the
  // centre of the displacements' bounding box lo, hi.
  void advance_reference(const double* block_sums, int blocks, const double lo[3],
                         const double hi[3]);
  bool skin_exceeded(double max_dev2) const { return 4.0 * max_dev2 >= skin * skin; }
  // The skin of the next build (m), between 0 and the constructor's: the cells shrink with it
  // (d_max + skin wide), and the box check made for the larger skin still holds.
  void set_skin(double s);
  double largest_skin() const { return skin_limit; }
  // Contiguous block of [0, n) for thread t of nt: rows stay in order when blocks are joined.
  static std::size_t block_begin(std::size_t n, int t, int nt) {
    return n * static_cast<std::size_t>(t) / static_cast<std::size_t>(nt);
  }

  std::size_t size() const { return partner.size(); }
  std::size_t particles() const { return row_start.empty() ? 0 : row_start.size() - 1; }
  std::uint64_t builds() const { return n_builds; }

  // History for checkpoints: every pair with a non-zero spring (a non-touching pair's spring is
  // zero by construction, so this is the whole history). import_history needs a built list.
  void export_history(std::vector<ContactHistoryEntry>& out) const;
  void import_history(const std::vector<ContactHistoryEntry>& in);  // throws InputError

  // Minimum-image separation in the periodic directions, for positions wrapped into [0, L)
  // (so |d| < L): two compares instead of a rounding call in the hot loop. Selects of constants
  // and unconditional adds, no branch: after a shift by L the second test cannot fire, so this
  // is d - L, d + L or d exactly.
  struct MinimumImage {
    double lx, ly, half_lx, half_ly;
    static double wrap(double d, double l, double half) {
      d -= d > half ? l : 0.0;
      d += d < -half ? l : 0.0;
      return d;
    }
    double dx(double d) const { return wrap(d, lx, half_lx); }
    double dy(double d) const { return wrap(d, ly, half_ly); }
  };
  // By value, for loops that keep the box in registers.
  MinimumImage minimum_image() const { return {lx, ly, half_lx, half_ly}; }
  double wrap_dx(double dx) const { return minimum_image().dx(dx); }
  double wrap_dy(double dy) const { return minimum_image().dy(dy); }

  // CSR (public: the force loop streams over these).
  std::vector<std::size_t> row_start;    // N + 1
  std::vector<std::int32_t> partner;     // slot j, id[j] > id[i]
  std::vector<std::int32_t> owner;       // slot i of the row holding each pair
  std::vector<std::int32_t> pid;         // id[j]
  std::vector<std::int32_t> slot_of;     // slot of each original index at the last build
  std::vector<double> contact_distance;  // r_i + r_j: the touch test's, without two gathers
  std::vector<double> xi_x, xi_y, xi_z;  // spring per pair
  // 1 while the pair overlaps (set by each force evaluation; after a build or an import: 1 where
  // the spring is non-zero). A pair at 0 holds exact zeros in xi, f and c (cleared when its
  // contact ends): the contact law runs only on touching pairs, and the gather sums every
  // listed pair without a test.
  std::vector<std::uint8_t> touch;
  // A pair's terms of the last evaluation, in one cache line: the gather reads a particle's
  // pairs as second member out of order (rev_pair), and with a separate array per component each
  // such pair cost six cache lines.
  struct alignas(64) PairTerms {
    double f[3];  // force on i
    double c[3];  // n x F_t
  };
  std::vector<PairTerms> terms;
  // The most pairs a list holds: a pair's index and the offset of its terms in doubles (8 q) fit
  // 32 bits (about 1e8 particles; the terms alone would take 34 GB).
  static constexpr std::size_t max_pairs = std::numeric_limits<std::uint32_t>::max() / 8;
  // Reverse index: pairs in which particle j is the second member, sorted by first member's id.
  std::vector<std::size_t> rev_start;  // N + 1
  std::vector<std::int32_t> rev_pair;
  // Touching pairs of each particle (slot), as either member: the gather pass skips the pair
  // scans of a particle without contacts, most particles of a dilute flow. Changes only when a
  // pair starts or stops touching (atomically: the partner may be another thread's).
  std::vector<std::int32_t> contacts_of;
  // Displacement since the last build (unwrapped), advanced by the integrator's drift.
  std::vector<double> disp_x, disp_y, disp_z;

  double skin = 0.0;

 private:
  double mean_disp[3] = {0.0, 0.0, 0.0};  // mean displacement since the build, last step
  double mean_step[3] = {0.0, 0.0, 0.0};  // its change over the last step
  double centre[3] = {0.0, 0.0, 0.0};     // centre of the displacements' bounding box, last step
  void displacement_sum(std::size_t b, std::size_t e, double sum[3]) const;
  void mean_displacement(const double* block_sums, int blocks, double mean[3]) const;
  double max_deviation2(std::size_t b, std::size_t e, const double mean[3]) const;
  double lx = 0.0, ly = 0.0, lz = 0.0, half_lx = 0.0, half_ly = 0.0;
  double d_max = 0.0, skin_limit = 0.0;
  std::uint64_t n_builds = 0;
  void touch_from_springs();  // touch = 1 where a spring is stored; contacts_of
  CellGrid grid;              // cells d_max + skin wide, filled by each build
  // The candidates of one cell's stencil, side by side (a thread's, in build()): positions,
  // radii, ids (as doubles, exact below 2^53, so that the test's lanes are all one width) and
  // slots, and the test's result per candidate (neighbor_list.cpp, within_cutoff_kernel).
  struct CandidateBuffer {
    std::vector<double> x, y, z, r, id;
    std::vector<std::int32_t> slot;
    std::vector<std::uint8_t> keep;
    void reserve(std::size_t n);  // room for n candidates
  };
  // The stencil of `cell` (itself and its neighbours, periodic in x and y) as runs of
  // grid.items: cells adjacent in x are adjacent there. Returns the number of runs (at most 27;
  // 9 where the stencil's x cells do not wrap).
  int stencil_runs(int cell, std::size_t run_b[27], std::size_t run_e[27]) const;
  // build()'s row search for the particles in slots [b, e): their rows, joined, into rows, and
  // each row's length into count[i + 1].
  void search_rows(const Particles& p, const std::vector<std::int32_t>& id, std::size_t b,
                   std::size_t e, std::vector<std::int32_t>& rows, CandidateBuffer& cb,
                   std::size_t* count) const;
  // build()'s working arrays, kept between builds (with the list's previous arrays, swapped in)
  // so that a build allocates nothing once the sizes have settled.
  struct BuildScratch {
    std::vector<std::vector<std::int32_t>> rows;  // per chunk
    std::vector<CandidateBuffer> candidates;      // per thread
    std::vector<std::size_t> start;
    std::vector<std::int32_t> partner, pid, owner, slot_of;
    std::vector<double> xi_x, xi_y, xi_z, contact_distance;
  } scratch;
};

}  // namespace chutewave
