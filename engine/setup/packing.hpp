#pragma once
// Initial state of a run (docs/design.md §2): a random non-overlapping packing at a target solid
// fraction, or particles read from a file.
//
// "Between the walls" means: a particle of radius r has its centre at r <= z <= lz - r (it
// touches a wall plane at most) and overlaps no sphere of a bumpy-smooth wall, whose spheres
// sit on the lattice of walls/walls.hpp with centres in the wall plane; particles next to a
// bumpy wall fill the hollows between its spheres. x and y are periodic: 0 <= x < lx,
// 0 <= y < ly. phi is always (particle volume) / (lx ly lz), wall spheres not counted.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "particles/particles.hpp"
#include "setup/initial_state.hpp"

namespace chutewave {

struct Packing {
  Particles particles;
  double phi_actual = 0.0;  // total particle volume / (lx ly lz)
  // A state from a file (initial_state.hpp): its springs (from a checkpoint) and its origin.
  std::vector<ContactHistoryEntry> history;
  std::optional<InitialOrigin> origin;
};

// Uniform double in [0, 1) from the top 53 bits: the same numbers with any standard library.
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// Random packing at config.particles.phi, deterministic from config.seed (std::mt19937_64):
//  1. diameters uniform in [d(1-p), d(1+p)] are drawn until the total volume reaches
//     phi lx ly lz (the last one crosses it, so phi_actual - phi < one particle's share);
//  2. positions by random sequential addition (centres at least r + d_w/2 from a bumpy wall's
//     plane, clear of its spheres wherever they sit) at the final size when the solid fraction
//     of that space is at most 0.2; above that at radii scaled down to 0.2, then
//     the radii grow back while overlaps are relaxed by FIRE minimisation of the harmonic
//     overlap energy (Bitzek et al., PRL 97, 170201, 2006), the usual soft-sphere route to
//     dense random packings (O'Hern et al., PRE 68, 011306, 2003);
//  3. overlaps between particles or with a wall sphere relaxed to 1e-4 d, or at most 1e-3 d
//     where the packing is so close to jamming that relaxing further would take long;
//  4. velocities: each component uniform in [-release_speed, release_speed], minus the
//     mass-weighted mean (no net momentum); spins zero. Masses rho pi d^3/6, inertia 2/5 m r^2.
// Throws InputError naming particles.phi, the solid fraction reached when the packing jams
// before the target and, with bumpy walls, the room their spheres take.
// Reach (largest target accepted, overlaps <= 1e-3 d; seed 1, one core, CPU time):
//   50 mm box: FR-FR 0.62 (about 6 s), FR-BS 0.62 (about 40 s), BS-BS 0.61 (about 41 s);
//   20 mm box: FR-FR 0.619, FR-BS 0.595, BS-BS 0.570 (seeds 1-3), each in a few seconds.
// Why BS-BS stops short of 0.62: the halves of a bumpy wall's spheres inside the box,
// (2/3) pi R^3 per lattice cell ax ay, about 0.3 d (0.59 mm in the 50 mm box), mesh with the
// random packing like more particles, so they take their full volume from the particles'
// share; the 20 mm reaches fit phi ~ phi_b - (sum of wall costs) / lz with phi_b ~ 0.63
// (random close packing with <= 1e-3 d overlaps), a flat wall costing ~0.05 d and a bumpy
// wall 0.30 d. Reaching 0.62 between two bumpy walls 25 d apart would need phi_b ~ 0.643, at
// or above random close packing for this polydispersity. Slower growth (tolerance 3e-3 d),
// swap moves of neighbours' radii and random kicks during the growth were tried and did not
// raise the 20 mm BS-BS reach (0.570); only an ordered (crystalline) layer at the bumpy walls
// would, and that is not a random packing.
Packing make_packing(const Config& config);

// CSV with the header x,y,z,vx,vy,vz,wx,wy,wz,radius (SI units), one particle a row; blank
// lines and lines starting with '#' are skipped. Throws InputError naming the file, line and
// column of the first bad value.
Particles read_particles_csv(const std::string& path, double density);

// The run's initial state: particles.phi -> make_packing; particles.initial.file ending in .csv
// -> read_particles_csv; .h5/.hdf5 -> the last snapshot of a run or the state of a checkpoint,
// then replicate, phi and perturb (initial_state.hpp), with the origin recorded.
// Particles from a file keep their positions (x and y are wrapped into the periodic box; a
// particle outside the walls is left there for the run's guards to report). Throws InputError
// naming particles.initial.* for a file that cannot be read, a box that is not the tiled
// box, or a target it cannot reach.
Packing initial_state(const Config& config);

// Largest overlap between any two particles (periodic in x, y), and of any particle with a wall
// plane or a bumpy wall's sphere, in m; uses a cell grid, so it is linear in N.
struct OverlapReport {
  double max_pair = 0.0;
  double max_wall = 0.0;
  std::size_t pairs_in_contact = 0;
};
OverlapReport measure_overlaps(const Particles& particles, const Config& config);

}  // namespace chutewave
