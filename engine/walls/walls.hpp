#pragma once
// The two walls z = 0 (lo) and z = lz (hi), design §2 / table 2 of the paper. No neighbour list:
// a particle finds its wall contacts analytically from its own position.
//  flat-rough:   the plane; full contact law (normal + tangential spring + Coulomb), wall at rest,
//                lever arm r_i, one spring per (particle, wall).
//  bumpy-smooth: fixed hexagonal close-packed spheres (diameter d_w, spacing a) centred in the
//                wall plane, the spacing stretched by the least amount that makes the lattice
//                commensurate with the periodic box; normal force only (kappa_n, gamma_n).
// Each wall produces (delta, n, v) and calls the same law (contact/contact_law.hpp).
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "config/config.hpp"
#include "contact/vec3.hpp"
#include "particles/particles.hpp"

namespace chutewave {

// Triangular lattice of wall spheres: rows along x (spacing ax), row k at y = k ay, odd rows
// shifted by ax/2. nx = floor(lx / a) and ny = the largest even number <= ly / (a sqrt(3)/2), so
// ax >= a and ay >= a sqrt(3)/2 are the least stretch keeping the hexagonal pattern periodic
// (ny even: the row shift repeats).
struct BumpyLattice {
  int nx = 0, ny = 0;
  double ax = 0.0, ay = 0.0;  // m
  double radius = 0.0;        // d_w / 2
};
BumpyLattice make_bumpy_lattice(const Box& box, const BumpySpec& spec);  // throws InputError

// What one particle's wall contacts contributed in one evaluation.
struct WallEffect {
  Vec3 force;   // on the particle
  Vec3 torque;  // on the particle
  Vec3 load;    // on the wall (minus the force, kept separately for clarity)
  int contacts = 0;
  double max_delta = 0.0;
};

struct WallSide {
  WallKind kind = WallKind::flat_rough;
  bool is_lo = true;
  double z = 0.0;  // wall plane
  BumpyLattice lattice;
};

class WallSet {
 public:
  WallSet() = default;
  WallSet(const Config& cfg, std::size_t n_particles);

  // Contacts of particle i with wall side s (0 = lo, 1 = hi) at the current state; advances the
  // flat-rough spring of (i, s), stored at index hist (the particle's original index: the
  // springs do not move when the integrator reorders the particles). Call once per particle,
  // side and step.
  WallEffect apply(int s, std::size_t i, std::size_t hist, const Particles& p, double dt) const;
  WallEffect apply(int s, std::size_t i, const Particles& p, double dt) const {
    return apply(s, i, i, p, dt);
  }
  // Cheap reject: can particle i (radius r, centre z) touch side s at all?
  bool may_touch(int s, double z, double r) const {
    return s == 0 ? z - r < reach[0] : (side[1].z - z) - r < reach[1];
  }

  void export_history(std::vector<ContactHistoryEntry>& out) const;
  void import_history(const std::vector<ContactHistoryEntry>& in);  // throws InputError

  std::array<WallSide, 2> side;
  std::array<double, 2> reach{};  // how far past the plane a wall reaches (0 flat, d_w/2 bumpy)
  ContactParams law;
  // Flat-rough springs, per particle and side (mutable: apply() is const for the particle loop,
  // each particle writes only its own entries).
  mutable std::vector<double> xi[2][3];
};

// Contacts of a sphere (centre c, velocity v, radius r) with the bumpy lattice in plane z_w, the
// normal force of each added to e. Exposed for tests (they check each force lies along its n).
struct BumpyContact {
  Vec3 n;  // unit normal from the particle to the wall sphere
  double delta = 0.0;
  Vec3 force;  // on the particle
};
void bumpy_contacts(const BumpyLattice& lat, double z_w, Vec3 c, Vec3 v, double r,
                    const ContactParams& law, std::vector<BumpyContact>& out);

}  // namespace chutewave
