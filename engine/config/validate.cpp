// validate(): one place where every value's valid range is written down (derive.cpp computes
// the contact law's constants it checks time.dt against, schedule.cpp the step counts).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "common/errors.hpp"
#include "config/load.hpp"
#include "config/schedule.hpp"

namespace chutewave {

const char* to_string(WallKind kind) {
  return kind == WallKind::flat_rough     ? "flat-rough"
         : kind == WallKind::bumpy_smooth ? "bumpy-smooth"
                                          : "custom";
}
const char* to_string(WallGeometry g) { return g == WallGeometry::flat ? "flat" : "bumpy"; }
const char* to_string(WallLattice l) {
  return l == WallLattice::hex ? "hex" : l == WallLattice::square ? "square" : "random";
}
const char* to_string(LatticeRows r) { return r == LatticeRows::x ? "x" : "y"; }
const char* to_string(LatticeFit f) {
  return f == LatticeFit::stretch ? "stretch" : f == LatticeFit::compress ? "compress" : "nearest";
}

namespace {
// splitmix64 (Steele et al. 2014) of the seed and side: a stream of its own for each wall,
// unrelated to the particles' (std::mt19937_64 seeded with the run's seed itself).
unsigned long long layer_seed(unsigned long long seed, int side) {
  unsigned long long z = seed + 0x9e3779b97f4a7c15ULL * (2ULL + static_cast<unsigned>(side));
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
}  // namespace

WallParams wall_params(const Config& c, int side) {
  const WallSpec& w = side == 0 ? c.walls.lo : c.walls.hi;
  WallParams out;
  switch (w.kind) {
    case WallKind::flat_rough:  // table 2: the particles' own law, mu included
      out.geometry = WallGeometry::flat;
      out.friction = c.contact.mu;
      break;
    case WallKind::bumpy_smooth:  // table 2: normal force only
      out.geometry = WallGeometry::bumpy;
      out.friction = 0.0;
      out.bumpy = c.bumpy;
      out.bumpy.lattice = WallLattice::hex;
      break;
    case WallKind::custom:
      out.geometry = w.geometry;
      out.friction = w.friction;
      out.bumpy.diameter = w.diameter.value_or(c.bumpy.diameter);
      out.bumpy.spacing = w.spacing.value_or(c.bumpy.spacing);
      out.bumpy.lattice = w.lattice;
      out.bumpy.rows = w.rows;
      out.bumpy.fit = w.fit;
      out.bumpy.polydispersity = w.polydispersity.value_or(c.particles.polydispersity);
      out.bumpy.target_coverage = w.target_coverage;
      out.bumpy.seed = layer_seed(w.seed.value_or(c.seed), side);
      break;
  }
  return out;
}

std::string wall_label(const Config& c, int side) {
  const WallSpec& w = side == 0 ? c.walls.lo : c.walls.hi;
  if (w.kind != WallKind::custom) return to_string(w.kind);
  const WallParams p = wall_params(c, side);
  char buf[160];
  if (p.geometry == WallGeometry::flat) {
    std::snprintf(buf, sizeof buf, "flat mu=%g", p.friction);
  } else if (p.bumpy.lattice == WallLattice::random) {
    std::snprintf(buf, sizeof buf, "bumpy random d_w=%g p=%g target_coverage=%g mu=%g%s",
                  p.bumpy.diameter, p.bumpy.polydispersity, p.bumpy.target_coverage, p.friction,
                  w.seed ? (" seed=" + std::to_string(*w.seed)).c_str() : "");
  } else {
    // rows and fit only where they differ from the defaults, so older labels stay as they were
    std::snprintf(buf, sizeof buf, "bumpy %s d_w=%g a=%g mu=%g%s%s", to_string(p.bumpy.lattice),
                  p.bumpy.diameter, p.bumpy.spacing, p.friction,
                  p.bumpy.rows == LatticeRows::y ? " rows=y" : "",
                  p.bumpy.fit != LatticeFit::stretch
                      ? (std::string(" fit=") + to_string(p.bumpy.fit)).c_str()
                      : "");
  }
  return buf;
}

double wall_clearance(const WallParams& w) {
  if (w.geometry != WallGeometry::bumpy) return 0.0;
  // A random layer's largest spheres reach furthest.
  return w.bumpy.lattice == WallLattice::random
             ? 0.5 * w.bumpy.diameter * (1.0 + w.bumpy.polydispersity)
             : 0.5 * w.bumpy.diameter;
}

namespace {

// Densest packing of equal spheres, pi / (3 sqrt 2) (Kepler; Hales 2005): no solid fraction
// above it can be asked for. Whether a random packing reaches a lower target is found by
// the packing itself, which names the value it reached.
constexpr double phi_max = 0.74048;
// A run of more particles than this is a typo in box or phi, not a study (paper: 18541).
constexpr double max_particles = 5.0e6;
// Densest target_coverage asked of a random wall layer.
constexpr double max_random_coverage = 0.85;

std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

[[noreturn]] void out_of_range(const std::string& key, double value, const std::string& valid) {
  throw InputError(key + " = " + num(value) + " is out of range; valid: " + valid);
}

void positive(const std::string& key, double v, const char* unit) {
  if (!(v > 0.0)) out_of_range(key, v, key + " > 0 " + unit);
}

void non_negative(const std::string& key, double v, const char* unit) {
  if (!(v >= 0.0)) out_of_range(key, v, key + " >= 0 " + unit);
}

// A custom wall's values (a named wall's are the contact and bumpy blocks', checked there).
// Whether its lattice fits the periodic box is the lattice's own check (walls/bumpy_wall.hpp),
// made when the walls are built.
void validate_wall(const Config& c, int side) {
  const WallSpec& w = side == 0 ? c.walls.lo : c.walls.hi;
  if (w.kind != WallKind::custom) return;
  const std::string key = side == 0 ? "walls.lo" : "walls.hi";
  non_negative(key + ".friction", w.friction, "(0 = smooth: normal force only)");
  if (w.geometry != WallGeometry::bumpy) return;
  const WallParams p = wall_params(c, side);
  positive(key + ".diameter", p.bumpy.diameter, "m");
  if (p.bumpy.lattice == WallLattice::random) {
    if (!(p.bumpy.polydispersity >= 0.0 && p.bumpy.polydispersity < 1.0)) {
      out_of_range(key + ".polydispersity", p.bumpy.polydispersity,
                   "0 <= " + key + ".polydispersity < 1 (diameters in [d_w(1-p), d_w(1+p)])");
    }
    // Above 2D random close packing (about 0.84) only an ordered layer fits.
    if (!(p.bumpy.target_coverage > 0.0 && p.bumpy.target_coverage <= max_random_coverage)) {
      out_of_range(key + ".target_coverage", p.bumpy.target_coverage,
                   "0 < " + key + ".target_coverage <= " + num(max_random_coverage) +
                       " (a disordered monolayer jams near 0.84)");
    }
    const double d_big = p.bumpy.diameter * (1.0 + p.bumpy.polydispersity);
    for (const auto& [bk, len] : {std::pair{"box.lx", c.box.lx}, std::pair{"box.ly", c.box.ly}}) {
      if (!(d_big <= 0.4 * len)) {
        out_of_range(key + ".diameter", p.bumpy.diameter,
                     key + ".diameter (1 + polydispersity) <= 0.4 " + std::string(bk) + " = " +
                         num(0.4 * len) + " m (the largest wall spheres, 2.5 across the box)");
      }
    }
    return;
  }
  positive(key + ".spacing", p.bumpy.spacing, "m");
  if (!(p.bumpy.spacing >= p.bumpy.diameter)) {
    out_of_range(key + ".spacing", p.bumpy.spacing,
                 key + ".spacing >= " + key + ".diameter = " + num(p.bumpy.diameter) +
                     " m (wall spheres do not overlap)");
  }
  for (const auto& [bk, len] : {std::pair{"box.lx", c.box.lx}, std::pair{"box.ly", c.box.ly}}) {
    if (!(p.bumpy.spacing <= 0.5 * len)) {
      out_of_range(key + ".spacing", p.bumpy.spacing,
                   key + ".spacing <= " + std::string(bk) + "/2 = " + num(0.5 * len) +
                       " m (two wall spheres across the periodic box)");
    }
  }
}

}  // namespace

void validate(const Config& c) {
  const auto& b = c.box;
  const auto& p = c.particles;
  positive("particles.diameter", p.diameter, "m");
  if (!(p.polydispersity >= 0.0 && p.polydispersity < 1.0)) {
    out_of_range("particles.polydispersity", p.polydispersity,
                 "0 <= particles.polydispersity < 1 (diameters in [d(1-p), d(1+p)])");
  }
  positive("particles.density", p.density, "kg/m^3");
  non_negative("particles.release_speed", p.release_speed, "m/s");
  const double d_max = p.diameter * (1.0 + p.polydispersity);

  positive("bumpy.diameter", c.bumpy.diameter, "m");
  positive("bumpy.spacing", c.bumpy.spacing, "m");

  // The periodic directions hold at least four of the largest particles, so cell lists with
  // the minimum-image convention (three cells of one interaction range) fit.
  for (const auto& [key, len] : {std::pair{"box.lx", b.lx}, std::pair{"box.ly", b.ly}}) {
    if (!(len >= 4.0 * d_max)) {
      out_of_range(key, len,
                   std::string(key) + " >= 4 d(1+p) = " + num(4.0 * d_max) +
                       " m (four of the largest particles across the periodic box)");
    }
  }
  for (int s = 0; s < 2; ++s) validate_wall(c, s);
  const double clear = wall_clearance(wall_params(c, 0)) + wall_clearance(wall_params(c, 1));
  if (!(b.lz > d_max + clear)) {
    out_of_range("box.lz", b.lz,
                 "box.lz > " + num(d_max + clear) +
                     " m (the largest particle, d(1+p), plus d_w/2 per bumpy wall)");
  }
  for (const auto& [key, len] : {std::pair{"box.lx", b.lx}, std::pair{"box.ly", b.ly}}) {
    if (!(c.bumpy.spacing <= 0.5 * len)) {
      out_of_range("bumpy.spacing", c.bumpy.spacing,
                   "0 < bumpy.spacing <= " + std::string(key) + "/2 = " + num(0.5 * len) + " m");
    }
  }

  if (p.phi && p.initial_file) {
    throw InputError(
        "particles.phi and particles.initial.file are both given; valid: exactly one of them "
        "(a target solid fraction, or the particles themselves)");
  }
  if (!p.phi && !p.initial_file) {
    throw InputError(
        "particles.phi is missing; valid: a target solid fraction 0 < particles.phi < 0.74048, "
        "or particles.initial: {file: particles.csv | run.h5}");
  }
  if (p.phi) {
    const double phi = *p.phi;
    if (!(phi > 0.0 && phi < phi_max)) {
      out_of_range("particles.phi", phi,
                   "0 < particles.phi < 0.74048 (densest sphere packing, pi/(3 sqrt 2))");
    }
    // <d^3> = d^3 (1 + p^2) for diameters uniform in [d(1-p), d(1+p)].
    const double v_mean = std::numbers::pi / 6.0 * std::pow(p.diameter, 3) *
                          (1.0 + p.polydispersity * p.polydispersity);
    const double n = phi * b.lx * b.ly * b.lz / v_mean;
    if (n > max_particles) {
      throw InputError("particles.phi = " + num(phi) + " in box " + num(b.lx) + " x " + num(b.ly) +
                       " x " + num(b.lz) + " m means about " + num(std::round(n)) +
                       " particles; valid: at most 5e6 (check box and particles.diameter)");
    }
  }
  if (p.initial_file) {
    const std::string& f = *p.initial_file;
    const auto ends = [&](const char* ext) {
      const std::string e(ext);
      return f.size() > e.size() && f.compare(f.size() - e.size(), e.size(), e) == 0;
    };
    if (!(ends(".csv") || ends(".h5") || ends(".hdf5"))) {
      throw InputError("particles.initial.file = '" + f +
                       "' is of no known kind; valid: a .csv particles file (header "
                       "x,y,z,vx,vy,vz,wx,wy,wz,radius) or an .h5 run or checkpoint");
    }
    // What needs the source's state (phi at most the source's, the tiled box equal to box)
    // is checked when it is read (initial_state()).
    for (int k = 0; k < 2; ++k) {
      const int n = p.initial_replicate[static_cast<std::size_t>(k)];
      if (!(n >= 1 && n <= 1000)) {
        throw InputError("particles.initial.replicate[" + std::to_string(k) +
                         "] = " + std::to_string(n) +
                         " is out of range; valid: two integers [nx, ny], each 1 to 1000");
      }
    }
    if (p.initial_phi && !(*p.initial_phi > 0.0)) {
      out_of_range("particles.initial.phi", *p.initial_phi,
                   "0 < particles.initial.phi <= the source's solid fraction");
    }
    non_negative("particles.initial.perturb", p.initial_perturb, "m/s");
  } else if (p.initial_phi || p.initial_perturb != 0.0 ||
             p.initial_replicate != std::array<int, 2>{1, 1}) {
    // Only reachable by building the struct directly: the parser requires initial.file.
    throw InputError(
        "particles.initial.phi, replicate and perturb transform a state from a file; valid: "
        "only with particles.initial.file");
  }

  const auto& k = c.contact;
  positive("contact.kappa_n", k.kappa_n, "N/m^1.5");
  non_negative("contact.kappa_t", k.kappa_t, "N/m^1.5");
  non_negative("contact.gamma_n", k.gamma_n, "N s/m^1.25");
  non_negative("contact.gamma_t", k.gamma_t, "N s/m^1.25");
  non_negative("contact.mu", k.mu, "");

  positive("time.dt", c.time.dt, "s");
  positive("time.t_end", c.time.t_end, "s");
  // Design §2: dt at most a tenth of the Hertz contact time at 1 m/s.
  const Derived dv = derive(c);
  const double dt_max = dv.t_contact_1ms / 10.0;
  if (c.time.dt > dt_max) {
    // The limit is shown rounded down to 4 digits, so the value printed is itself valid.
    const double scale = std::pow(10.0, std::floor(std::log10(dt_max)) - 3.0);
    const double shown = std::floor(dt_max / scale) * scale;
    char tc[32], lim[32];
    std::snprintf(tc, sizeof tc, "%.4g", dv.t_contact_1ms);
    std::snprintf(lim, sizeof lim, "%.4g", shown);
    throw InputError("time.dt = " + num(c.time.dt) + " s is above t_c(1 m/s)/10 (t_c = " + tc +
                     " s, head-on contact of two nominal spheres); valid: 0 < time.dt <= " + lim +
                     " s");
  }

  const auto& o = c.output;
  positive("output.sample_every", o.sample_every, "s");
  positive("output.profile_every", o.profile_every, "s");
  positive("output.profile_window_every", o.profile_window_every, "s");
  positive("output.checkpoint_every", o.checkpoint_every, "s");
  if (!(o.wall_layer > 0.0 && o.wall_layer <= 0.5 * b.lz)) {
    out_of_range("output.wall_layer", o.wall_layer,
                 "0 < output.wall_layer <= box.lz/2 = " + num(0.5 * b.lz) + " m");
  }
  if (!(o.profile_bins >= 1 && o.profile_bins <= 100000)) {
    throw InputError("output.profile_bins = " + std::to_string(o.profile_bins) +
                     " is out of range; valid: 1 <= output.profile_bins <= 100000");
  }
  schedule(c);  // intervals in whole steps, snapshot times inside the run
}

}  // namespace chutewave
