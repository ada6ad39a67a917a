#pragma once
// The two walls z = 0 (lo) and z = lz (hi), docs/design.md §2 / table 2 of the paper, each flat or
// bumpy, smooth or rough (walls/flat_wall.hpp, walls/bumpy_wall.hpp). No neighbour list: a
// particle finds its wall contacts analytically from its own position. Each wall produces
// (delta, n, v) and calls the same law (contact/contact_law.hpp), with the wall's friction
// as mu.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "contact/vec3.hpp"
#include "particles/particles.hpp"
#include "walls/bumpy_wall.hpp"

namespace chutewave {

// What one particle's wall contacts contributed in one evaluation.
struct WallEffect {
  Vec3 force;   // on the particle
  Vec3 torque;  // on the particle
  Vec3 load;    // on the wall (minus the force, kept separately for clarity)
  int contacts = 0;
  double max_delta = 0.0;
};

struct WallSide {
  WallKind kind = WallKind::flat_rough;  // as given (a name, or custom)
  WallGeometry geometry = WallGeometry::flat;
  bool rough = true;  // friction > 0: tangential springs
  bool is_lo = true;
  double z = 0.0;  // wall plane
  BumpyLattice lattice;
  ContactParams law;  // the particles' law with mu = the wall's friction
};

// Springs of one particle with the spheres of a rough bumpy wall: a particle touches at most a
// few at once (3 in a hex hollow, 4 in a square one); a free slot has id -1.
inline constexpr int bump_slots = 6;

class WallSet {
 public:
  WallSet() = default;
  WallSet(const Config& cfg, std::size_t n_particles);

  // Contacts of particle i with wall side s (0 = lo, 1 = hi) at the current state; advances the
  // springs of (i, s), stored at index hist (the particle's original index: the springs do not
  // move when the integrator reorders the particles). Call once per particle, side and step.
  WallEffect apply(int s, std::size_t i, std::size_t hist, const Particles& p, double dt) const;
  WallEffect apply(int s, std::size_t i, const Particles& p, double dt) const {
    return apply(s, i, i, p, dt);
  }
  // Cheap reject: can particle i (radius r, centre z) touch side s at all?
  bool may_touch(int s, double z, double r) const {
    return s == 0 ? z - r < reach[0] : (side[1].z - z) - r < reach[1];
  }
  // Out of reach: the springs of (hist, s) are forgotten.
  void forget(int s, std::size_t hist) const;
  // Elastic energy stored in particle i's contacts with side s (tests check balances).
  double elastic_energy(int s, std::size_t i, std::size_t hist, const Particles& p) const;

  // Checkpoint history: j = wall_lo / wall_hi for the plane's spring, bump_partner(s, id) for a
  // wall sphere's.
  void export_history(std::vector<ContactHistoryEntry>& out) const;
  void import_history(const std::vector<ContactHistoryEntry>& in);  // throws InputError
  static std::int64_t bump_partner(int s, int id) { return -3 - 2 * std::int64_t{id} - s; }

  std::array<WallSide, 2> side;
  std::array<double, 2> reach{};  // how far past the plane a wall reaches (0 flat, d_w/2 bumpy)
  ContactParams law;              // the particles' own
  // Springs per particle and side (mutable: apply() is const for the particle loop, each
  // particle writes only its own entries): the plane's, and a rough bumpy wall's spheres'.
  mutable std::vector<double> xi[2][3];
  mutable std::vector<std::int32_t> bump_id[2][bump_slots];
  mutable std::vector<double> bump_xi[2][bump_slots][3];
};

// A wall's parameters and derived numbers, as a JSON object (run.h5 wall_lo_params /
// wall_hi_params) and in words (chute validate).
std::string wall_params_json(const Config& cfg, int side);
std::string describe_walls(const Config& cfg);

}  // namespace chutewave
