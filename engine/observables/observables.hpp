#pragma once
// Observables of docs/design.md §3: one /series row per sample, cross-stream profiles averaged over
// windows, snapshots. Pure functions of the particle state (no neighbour lists, no walls): the
// run loop passes in what only it knows (wall loads, contact count, largest overlap).
//
// Averaging convention (chosen here, written down once): every average over particles is
// mass-weighted. The mean velocity is then the velocity of the centre of mass, and the kinetic
// energy splits exactly as ke = M|U|^2/2 + (3/2) M T, which the tests use as a balance.
// A set with no particles (an empty wall slab or profile bin) reports 0 for its mean velocity
// and temperature: there is no fluctuation energy there, and 0 keeps metrics JSON-clean.
#include <array>
#include <cstdint>
#include <vector>

#include "config/config.hpp"
#include "observables/record.hpp"
#include "particles/particles.hpp"

namespace chutewave {

// Force of the particles on each wall, N (summed by the walls code during the step).
struct WallLoads {
  std::array<double, 3> lo{}, hi{};
};

// Granular temperature T = (<u'u'> + <v'v'> + <w'w'>)/3, mass-weighted, fluctuations about the
// mass-weighted mean of the particles whose centre z lies in [z_min, z_max].
double granular_temperature(const Particles& p, double z_min, double z_max);

// One /series row (docs/design.md §3). temperature_lo/hi: particles whose centre is within
// out.wall_layer of z = 0 and of z = box.lz. max_overlap_fraction is stored as given; d_nominal
// names the d it is a fraction of (the agreed call states it; no value here depends on it).
SeriesRow measure_series(double t, const Particles& p, const Box& box, const OutputSpec& out,
                         double d_nominal, const WallLoads& loads, std::int64_t contacts,
                         double max_overlap_fraction);

// Volume of the part of a sphere (centre zc, radius r) between the planes z = a and z = b, a <= b:
// integral of pi (r^2 - (z - zc)^2) dz over the overlap of [a, b] with [zc - r, zc + r].
double sphere_slab_volume(double zc, double r, double a, double b);

// Cross-stream profiles in z bins, accumulated over the samples of one window.
// phi: exact sphere-slab intersection volume per bin / bin volume (not centre counting, so a
// bin narrower than d still reads the true solid fraction); vy: mass-weighted mean of the
// particles whose centre lies in the bin; temperature: mass-weighted fluctuations about that
// bin's mean at each sample, pooled over the window (fluctuations about the window mean would
// count the acceleration of the flow during the window as temperature).
// The accumulated sums are public so that a checkpoint stores and restores them exactly.
class ProfileAccumulator {
 public:
  ProfileAccumulator() = default;
  ProfileAccumulator(const Box& b, int n_bins);
  ProfileAccumulator(const Box& b, const OutputSpec& out)
      : ProfileAccumulator(b, out.profile_bins) {}

  void add(const Particles& p);
  // Window averages of the samples added since the last call; resets the sums.
  ProfileWindow take_window(double t);
  std::vector<double> z_edges() const;  // bins + 1 edges from 0 to lz

  // State (public for checkpoints). Per bin: sum over samples of phi, of the mass, of m*vy,
  // and of m*|u - U_bin|^2 (U_bin the bin's mean at that sample).
  Box box;
  int bins = 0;
  std::int64_t samples = 0;
  std::vector<double> phi_sum, mass_sum, momentum_y_sum, fluctuation_sum;
};

// Copy of the state for /snapshots/<index>/ (row-major N x 3).
Snapshot take_snapshot(double t, const Particles& p);

}  // namespace chutewave
