#pragma once
// The vectorised loops of a step (integrator/simulation.cpp drives them): the first half kick
// with the drift, the overlap test of the listed pairs, the contact law on the touching ones,
// and gravity with the second half kick for the particles that touch nothing. Each is compiled for
// x86-64-v4 (AVX-512), AVX2 and the baseline, one clone chosen when the program loads
// (target_clones): the build needs no -march, and the binary runs anywhere. Every lane computes
// what the scalar code computes, in the same order and without contraction
// (-ffp-contract=off), so the clone taken changes no bit of a result.
#include <cstddef>
#include <cstdint>

#include "config/config.hpp"
#include "neighbor/neighbor_list.hpp"
#include "particles/particles.hpp"

namespace chutewave {

// Between the walls, inside the periodic cell and finite (NaN fails every comparison, w - w is
// NaN for an infinite w): a particle that fails moved through a wall or blew up.
inline bool sound(double x, double y, double z, double w, double lx, double ly, double lz) {
  return (z >= 0.0) & (z <= lz) & (x >= 0.0) & (x < lx) & (y >= 0.0) & (y < ly) & (w - w == 0.0);
}

// The arrays the contact law reads and writes per pair (q: pair index, i = owner[q], j =
// partner[q]).
struct PairArrays {
  const double *x, *y, *z, *r, *vx, *vy, *vz, *wx, *wy, *wz;
  const std::int32_t *owner, *partner;
  const double* contact_distance;  // r_i + r_j per pair
  double *xi_x, *xi_y, *xi_z;
  NeighborList::PairTerms* terms;
  NeighborList::MinimumImage image;
};

// First half of a step for the particles in [b, e), in one pass over their arrays (the loop is
// bound by memory traffic, not arithmetic): half kick v += h F/m, w += h tau/I with the stored
// inverses (divisions were its costliest instructions; 1/m is the same number however often it
// is computed), then the drift by dt v, wrapped into [0, L) in x and y, the displacements since
// the last neighbour build accumulated and summed into sum[3], their bounding box widened into
// lo[3], hi[3] (which hold the box so far on entry), and the largest squared distance of a
// displacement from ref[3] (the rebuild criterion, NeighborList::predicted_reference) into
// *max_dev2. False when a particle is not sound().
bool kick_drift(Particles& p, NeighborList& nl, const double* __restrict inv_m,
                const double* __restrict inv_i, double h, double dt, const Box& box, std::size_t b,
                std::size_t e, const double ref[3], double sum[3], double lo[3], double hi[3],
                double* max_dev2);

// The second half kick of the particles in [b, e) with their stored forces: v += h F/m,
// w += h tau/I, in the bits of the gather's.
void half_kick(Particles& p, const double* __restrict inv_m, const double* __restrict inv_i,
               double h, std::size_t b, std::size_t e);

// Contact law of the touching pairs hot[0..nh), one pair per SIMD lane: the pair's force on its
// first member and n x F_t into the pair's slots, its spring updated. Returns the largest
// overlap.
double touching_pair_forces(const PairArrays& a, const std::int32_t* __restrict hot, std::size_t nh,
                            double dt, const ContactParams& law);

// Overlap test of the listed pairs [qb, qe), one pair per SIMD lane: on[q - qb] = 1 where the
// pair touches. The same geometry as the contact law's, so the two agree on every pair.
void touch_test(const PairArrays& a, std::size_t qb, std::size_t qe, std::uint8_t* __restrict on);

// The walls' reach (WallSet::reach and the upper plane), for within_wall_reach.
struct WallReach {
  double lo, hi, z_hi;
};
// flag[i - b] = 1 for the particles in [b, e) that may touch a wall now (WallSet::may_touch,
// either side) or touched one last time (near_lo, near_hi), one particle per SIMD lane.
void within_wall_reach(const WallReach& w, const double* __restrict z, const double* __restrict r,
                       const std::uint8_t* __restrict near_lo,
                       const std::uint8_t* __restrict near_hi, std::size_t b, std::size_t e,
                       std::uint8_t* __restrict flag);

// flag[i - b] = 1 for the particles in [b, e) with a contact or a wall within reach
// (free_particle_forces' test negated), one particle per SIMD lane.
void touching_something(const std::int32_t* __restrict contacts_of,
                        const std::uint8_t* __restrict near_lo,
                        const std::uint8_t* __restrict near_hi, std::size_t b, std::size_t e,
                        std::uint8_t* __restrict flag);

// Pass 2 of the force evaluation for the particles in [b, e) that touch nothing (no contact
// counted, no wall within reach): F = m g, tau = 0 and (kick) the second half kick, one
// particle per SIMD lane, in the bits of the scalar gather. The other particles are left alone
// (the scalar gather does them, before or after). Most particles of a dilute flow touch nothing
// at a given step.
void free_particle_forces(Particles& p, const std::int32_t* __restrict contacts_of,
                          const std::uint8_t* __restrict near_lo,
                          const std::uint8_t* __restrict near_hi, const double* __restrict inv_m,
                          const double* __restrict inv_i, const double g[3], double h, bool kick,
                          std::size_t b, std::size_t e);

}  // namespace chutewave
