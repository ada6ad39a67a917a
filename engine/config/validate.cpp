// validate(): one place where every value's valid range is written down (derive.cpp computes
// the contact law's constants it checks time.dt against, schedule.cpp the step counts).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "common/errors.hpp"
#include "common/number_text.hpp"
#include "config/load.hpp"
#include "config/schedule.hpp"

namespace chutewave {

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

[[noreturn]] void out_of_range(const std::string& key, double value, const std::string& valid) {
  throw InputError(key + " = " + shortest_text(value) + " is out of range; valid: " + valid, key);
}

void positive(const std::string& key, double v, const char* unit) {
  if (!(v > 0.0)) out_of_range(key, v, key + " > 0 " + unit);
}

void non_negative(const std::string& key, double v, const char* unit) {
  if (!(v >= 0.0)) out_of_range(key, v, key + " >= 0 " + unit);
}

// One number against its rule in the wall grammar (config/wall_grammar.hpp).
void check_rule(const std::string& rule_key, const std::string& key, double v) {
  const WallKeyRule& rule = wall_key(rule_key);
  if (!in_range(rule, v)) out_of_range(key, v, range_text(rule, key));
}

}  // namespace

// A custom wall's values (a named wall's are the contact and bumpy blocks', checked there).
// Whether its lattice fits the periodic box is the lattice's own check (walls/bumpy_wall.hpp),
// made when the walls are built.
void validate_wall(const Config& c, int side, const std::string& key) {
  const WallSpec& w = side == 0 ? c.walls.lo : c.walls.hi;
  if (w.kind != WallKind::custom) return;
  check_rule("friction", key + ".friction", w.friction);
  if (w.geometry != WallGeometry::bumpy) return;
  const WallParams p = wall_params(c, side);
  check_rule("diameter", key + ".diameter", p.bumpy.diameter);
  if (p.bumpy.lattice == WallLattice::random) {
    check_rule("polydispersity", key + ".polydispersity", p.bumpy.polydispersity);
    check_rule("target_coverage", key + ".target_coverage", p.bumpy.target_coverage);
    const double d_big = p.bumpy.diameter * (1.0 + p.bumpy.polydispersity);
    for (const auto& [bk, len] : {std::pair{"box.lx", c.box.lx}, std::pair{"box.ly", c.box.ly}}) {
      if (!(d_big <= 0.4 * len)) {
        out_of_range(key + ".diameter", p.bumpy.diameter,
                     key + ".diameter (1 + polydispersity) <= 0.4 " + std::string(bk) + " = " +
                         shortest_text(0.4 * len) +
                         " m (the largest wall spheres, 2.5 across the box)");
      }
    }
    return;
  }
  check_rule("spacing", key + ".spacing", p.bumpy.spacing);
  if (!(p.bumpy.spacing >= p.bumpy.diameter)) {
    out_of_range(key + ".spacing", p.bumpy.spacing,
                 key + ".spacing >= " + key + ".diameter = " + shortest_text(p.bumpy.diameter) +
                     " m (wall spheres do not overlap)");
  }
  for (const auto& [bk, len] : {std::pair{"box.lx", c.box.lx}, std::pair{"box.ly", c.box.ly}}) {
    if (!(p.bumpy.spacing <= 0.5 * len)) {
      out_of_range(key + ".spacing", p.bumpy.spacing,
                   key + ".spacing <= " + std::string(bk) + "/2 = " + shortest_text(0.5 * len) +
                       " m (two wall spheres across the periodic box)");
    }
  }
}

void validate(const Config& c) {
  const auto& b = c.box;
  const auto& p = c.particles;
  positive("particles.diameter", p.diameter, "m");
  check_rule("particles.polydispersity", "particles.polydispersity", p.polydispersity);
  positive("particles.density", p.density, "kg/m^3");
  non_negative("particles.release_speed", p.release_speed, "m/s");
  const double d_max = p.diameter * (1.0 + p.polydispersity);

  check_rule("bumpy.diameter", "bumpy.diameter", c.bumpy.diameter);
  check_rule("bumpy.spacing", "bumpy.spacing", c.bumpy.spacing);

  // The periodic directions hold at least four of the largest particles, so cell lists with
  // the minimum-image convention (three cells of one interaction range) fit.
  for (const auto& [key, len] : {std::pair{"box.lx", b.lx}, std::pair{"box.ly", b.ly}}) {
    if (!(len >= 4.0 * d_max)) {
      out_of_range(key, len,
                   std::string(key) + " >= 4 d(1+p) = " + shortest_text(4.0 * d_max) +
                       " m (four of the largest particles across the periodic box)");
    }
  }
  for (int s = 0; s < 2; ++s) validate_wall(c, s, s == 0 ? "walls.lo" : "walls.hi");
  const double clear = wall_clearance(wall_params(c, 0)) + wall_clearance(wall_params(c, 1));
  if (!(b.lz > d_max + clear)) {
    out_of_range("box.lz", b.lz,
                 "box.lz > " + shortest_text(d_max + clear) +
                     " m (the largest particle, d(1+p), plus d_w/2 per bumpy wall)");
  }
  for (const auto& [key, len] : {std::pair{"box.lx", b.lx}, std::pair{"box.ly", b.ly}}) {
    if (!(c.bumpy.spacing <= 0.5 * len)) {
      out_of_range(
          "bumpy.spacing", c.bumpy.spacing,
          "0 < bumpy.spacing <= " + std::string(key) + "/2 = " + shortest_text(0.5 * len) + " m");
    }
  }

  if (p.phi && p.initial_file) {
    throw InputError(
        "particles.phi and particles.initial.file are both given; valid: exactly one of them "
        "(a target solid fraction, or the particles themselves)",
        "particles.initial");
  }
  if (!p.phi && !p.initial_file) {
    throw InputError(
        "particles.phi is missing; valid: a target solid fraction 0 < particles.phi < 0.74048, "
        "or particles.initial: {file: particles.csv | run.h5}",
        "particles.phi");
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
      throw InputError("particles.phi = " + shortest_text(phi) + " in box " + shortest_text(b.lx) +
                           " x " + shortest_text(b.ly) + " x " + shortest_text(b.lz) +
                           " m means about " + shortest_text(std::round(n)) +
                           " particles; valid: at most 5e6 (check box and particles.diameter)",
                       "particles.phi");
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
                           "x,y,z,vx,vy,vz,wx,wy,wz,radius) or an .h5 run or checkpoint",
                       "particles.initial.file");
    }
    // What needs the source's state (phi at most the source's, the tiled box equal to box)
    // is checked when it is read (initial_state()).
    for (int k = 0; k < 2; ++k) {
      const int n = p.initial_replicate[static_cast<std::size_t>(k)];
      if (!(n >= 1 && n <= 1000)) {
        throw InputError("particles.initial.replicate[" + std::to_string(k) +
                             "] = " + std::to_string(n) +
                             " is out of range; valid: two integers [nx, ny], each 1 to 1000",
                         "particles.initial.replicate");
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
        "only with particles.initial.file",
        "particles.initial");
  }

  const auto& k = c.contact;
  positive("contact.kappa_n", k.kappa_n, "N/m^1.5");
  non_negative("contact.kappa_t", k.kappa_t, "N/m^1.5");
  non_negative("contact.gamma_n", k.gamma_n, "N s/m^1.25");
  non_negative("contact.gamma_t", k.gamma_t, "N s/m^1.25");
  check_rule("contact.mu", "contact.mu", k.mu);

  positive("time.dt", c.time.dt, "s");
  positive("time.t_end", c.time.t_end, "s");
  if (const auto& st = c.time.settle) {
    positive("time.settle.window", st->window, "s");
    if (!(st->precision > 0.0 && st->precision <= 1.0)) {
      out_of_range("time.settle.precision", st->precision,
                   "0 < time.settle.precision <= 1 (a fraction of the value)");
    }
    if (!(st->max >= c.time.t_end)) {
      out_of_range("time.settle.max", st->max,
                   "time.settle.max >= time.t_end = " + shortest_text(c.time.t_end) + " s");
    }
  }
  if (c.analysis && !c.time.settle) {
    throw InputError(
        "analysis: the thresholds of a run config are read only by time.settle, which this "
        "config lacks; valid: add time.settle, or leave analysis to chute-analyze --config",
        "analysis");
  }
  // docs/design.md §2: dt at most a tenth of the Hertz contact time at 1 m/s.
  const Derived dv = derive(c);
  const double dt_max = dv.t_contact_1ms / 10.0;
  if (c.time.dt > dt_max) {
    // The limit is shown rounded down to 4 digits, so the value printed is itself valid.
    const double scale = std::pow(10.0, std::floor(std::log10(dt_max)) - 3.0);
    const double shown = std::floor(dt_max / scale) * scale;
    char tc[32], lim[32];
    std::snprintf(tc, sizeof tc, "%.4g", dv.t_contact_1ms);
    std::snprintf(lim, sizeof lim, "%.4g", shown);
    throw InputError(
        "time.dt = " + shortest_text(c.time.dt) + " s is above t_c(1 m/s)/10 (t_c = " + tc +
            " s, head-on contact of two nominal spheres); valid: 0 < time.dt <= " + lim + " s",
        "time.dt");
  }

  const auto& o = c.output;
  positive("output.sample_every", o.sample_every, "s");
  positive("output.profile_every", o.profile_every, "s");
  positive("output.profile_window_every", o.profile_window_every, "s");
  positive("output.checkpoint_every", o.checkpoint_every, "s");
  if (!(o.wall_layer > 0.0 && o.wall_layer <= 0.5 * b.lz)) {
    out_of_range("output.wall_layer", o.wall_layer,
                 "0 < output.wall_layer <= box.lz/2 = " + shortest_text(0.5 * b.lz) + " m");
  }
  if (!(o.profile_bins >= 1 && o.profile_bins <= 100000)) {
    throw InputError("output.profile_bins = " + std::to_string(o.profile_bins) +
                         " is out of range; valid: 1 <= output.profile_bins <= 100000",
                     "output.profile_bins");
  }
  schedule(c);  // intervals in whole steps, snapshot times inside the run
}

}  // namespace chutewave
