// Config -> text: the resolved YAML recorded in every run.h5, and `chute validate`'s summary.
#include <charconv>
#include <cstdio>
#include <sstream>
#include <string>

#include "config/load.hpp"
#include "config/schedule.hpp"

namespace chutewave {

namespace {

// Shortest decimal that reads back to the same double (std::to_chars round-trip guarantee),
// with a '.' in the mantissa and a signed exponent: YAML 1.1 readers (PyYAML) take "1e-06"
// or "1.57e6" for strings, "1.0e-06" and "1.57e+06" for floats.
std::string yaml_double(double v) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  const auto e = s.find('e');
  const std::string mant = s.substr(0, e);
  std::string exp = e == std::string::npos ? "" : s.substr(e);
  if (mant.find('.') == std::string::npos) {
    return mant + ".0" + exp;
  }
  return s;
}

// Double-quoted YAML scalar: any file name survives the round trip.
std::string yaml_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string flow_list(const double* v, std::size_t n) {
  std::string out = "[";
  for (std::size_t i = 0; i < n; ++i) out += (i ? ", " : "") + yaml_double(v[i]);
  return out + "]";
}

// A named wall as its name; a custom one with every key, its defaults filled.
std::string wall_yaml(const Config& c, int side) {
  const WallSpec& w = side == 0 ? c.walls.lo : c.walls.hi;
  if (w.kind != WallKind::custom) return std::string(" ") + to_string(w.kind) + "\n";
  const WallParams p = wall_params(c, side);
  std::string out = std::string("\n    geometry: ") + to_string(p.geometry) +
                    "\n    friction: " + yaml_double(p.friction) + "\n";
  if (p.geometry == WallGeometry::bumpy && p.bumpy.lattice == WallLattice::random) {
    // The seed is written only when the wall has its own (otherwise it follows the run's).
    out += "    diameter: " + yaml_double(p.bumpy.diameter) +
           "\n    lattice: random\n    polydispersity: " + yaml_double(p.bumpy.polydispersity) +
           "\n    target_coverage: " + yaml_double(p.bumpy.target_coverage) + "\n";
    if (w.seed) out += "    seed: " + std::to_string(*w.seed) + "\n";
  } else if (p.geometry == WallGeometry::bumpy) {
    out += "    diameter: " + yaml_double(p.bumpy.diameter) +
           "\n    spacing: " + yaml_double(p.bumpy.spacing) +
           "\n    lattice: " + to_string(p.bumpy.lattice) + "\n";
    // rows and fit where they differ from the defaults, so older resolved configs keep their
    // text (and hash)
    if (p.bumpy.rows != LatticeRows::x) out += "    rows: y\n";
    if (p.bumpy.fit != LatticeFit::stretch)
      out += std::string("    fit: ") + to_string(p.bumpy.fit) + "\n";
  }
  return out;
}

bool same_wall(const Config& a, const Config& b, int side) {
  const WallParams pa = wall_params(a, side), pb = wall_params(b, side);
  return (side == 0 ? a.walls.lo.kind : a.walls.hi.kind) ==
             (side == 0 ? b.walls.lo.kind : b.walls.hi.kind) &&
         pa.geometry == pb.geometry && pa.friction == pb.friction &&
         pa.bumpy.diameter == pb.bumpy.diameter && pa.bumpy.spacing == pb.bumpy.spacing &&
         pa.bumpy.lattice == pb.bumpy.lattice && pa.bumpy.rows == pb.bumpy.rows &&
         pa.bumpy.fit == pb.bumpy.fit && pa.bumpy.polydispersity == pb.bumpy.polydispersity &&
         pa.bumpy.target_coverage == pb.bumpy.target_coverage && pa.bumpy.seed == pb.bumpy.seed &&
         (side == 0 ? a.walls.lo.seed : a.walls.hi.seed).has_value() ==
             (side == 0 ? b.walls.lo.seed : b.walls.hi.seed).has_value();
}

}  // namespace

std::string resolved_yaml(const Config& c) {
  std::ostringstream y;
  const auto& p = c.particles;
  y << "seed: " << c.seed << "\n";
  y << "box:\n  lx: " << yaml_double(c.box.lx) << "\n  ly: " << yaml_double(c.box.ly)
    << "\n  lz: " << yaml_double(c.box.lz) << "\n";
  y << "walls:\n";
  for (int s = 0; s < 2; ++s) y << (s == 0 ? "  lo:" : "  hi:") << wall_yaml(c, s);
  y << "particles:\n  diameter: " << yaml_double(p.diameter)
    << "\n  polydispersity: " << yaml_double(p.polydispersity)
    << "\n  density: " << yaml_double(p.density) << "\n";
  if (p.phi) y << "  phi: " << yaml_double(*p.phi) << "\n";
  if (p.initial_file) {
    y << "  initial:\n    file: " << yaml_string(*p.initial_file) << "\n    replicate: ["
      << p.initial_replicate[0] << ", " << p.initial_replicate[1] << "]\n";
    if (p.initial_phi) y << "    phi: " << yaml_double(*p.initial_phi) << "\n";
    y << "    perturb: " << yaml_double(p.initial_perturb) << "\n";
  }
  y << "  release_speed: " << yaml_double(p.release_speed) << "\n";
  const auto& k = c.contact;
  y << "contact:\n  kappa_n: " << yaml_double(k.kappa_n)
    << "\n  kappa_t: " << yaml_double(k.kappa_t) << "\n  gamma_n: " << yaml_double(k.gamma_n)
    << "\n  gamma_t: " << yaml_double(k.gamma_t) << "\n  mu: " << yaml_double(k.mu) << "\n";
  y << "bumpy:\n  diameter: " << yaml_double(c.bumpy.diameter)
    << "\n  spacing: " << yaml_double(c.bumpy.spacing) << "\n";
  y << "gravity: " << flow_list(c.gravity.data(), 3) << "\n";
  y << "time:\n  dt: " << yaml_double(c.time.dt) << "\n  t_end: " << yaml_double(c.time.t_end)
    << "\n";
  // settle and analysis only where set, so that a config without them resolves as before
  if (const auto& st = c.time.settle) {
    y << "  settle:\n    window: " << yaml_double(st->window)
      << "\n    max: " << yaml_double(st->max) << "\n    precision: " << yaml_double(st->precision)
      << "\n";
  }
  const auto& o = c.output;
  y << "output:\n  sample_every: " << yaml_double(o.sample_every)
    << "\n  wall_layer: " << yaml_double(o.wall_layer) << "\n  profile_bins: " << o.profile_bins
    << "\n  profile_every: " << yaml_double(o.profile_every);
  // only where set, so that a config without it resolves to the same text as before the key
  if (o.profile_window) {
    y << "\n  profile_window: " << flow_list(o.profile_window->data(), 2)
      << "\n  profile_window_every: " << yaml_double(o.profile_window_every);
  }
  y << "\n  snapshots: " << flow_list(o.snapshots.data(), o.snapshots.size())
    << "\n  checkpoint_every: " << yaml_double(o.checkpoint_every) << "\n";
  if (const auto& a = c.analysis) {
    y << "analysis:\n  skip: " << yaml_double(a->skip)
      << "\n  window: " << analysis::to_string(a->window) << "\n  pad_factor: " << a->pad_factor
      << "\n  min_n_eff: " << yaml_double(a->min_n_eff) << "\n  block: " << yaml_double(a->block)
      << "\n  min_blocks: " << a->min_blocks << "\n  accel_slope: " << yaml_double(a->accel_slope)
      << "\n  jammed_speed: " << yaml_double(a->jammed_speed)
      << "\n  min_prominence: " << yaml_double(a->min_prominence)
      << "\n  oscillation_amplitude: " << yaml_double(a->oscillation_amplitude)
      << "\n  decay_ratio: " << yaml_double(a->decay_ratio) << "\n";
  }
  return y.str();
}

std::string describe(const Config& c, const Derived& dv, std::size_t n, double phi_actual) {
  char buf[2048];
  const Schedule s = schedule(c);
  std::string initial = c.particles.phi
                            ? "random packing, target phi = " + yaml_double(*c.particles.phi) +
                                  ", seed " + std::to_string(c.seed)
                            : "from " + *c.particles.initial_file;
  std::snprintf(
      buf, sizeof buf,
      "box:                %g x %g x %g m, walls lo = %s, hi = %s\n"
      "particles:          N = %zu, phi reached = %.6f (%s)\n"
      "particle mass:      %.6g kg (nominal d = %g m, density %g kg/m^3)\n"
      "contact time t_c:   %.1f us at 1 m/s, %.1f us at 10 m/s\n"
      "restitution:        %.4f (normal, head-on, any impact speed)\n"
      "steps per contact:  %.1f at 1 m/s, %.1f at 10 m/s (dt = %g s, limit t_c(1 m/s)/10 = %g s)\n"
      "schedule:           %llu steps to t_end = %g s; /series every %llu steps, /profiles every "
      "%llu steps, %zu snapshots\n",
      c.box.lx, c.box.ly, c.box.lz, wall_label(c, 0).c_str(), wall_label(c, 1).c_str(), n,
      phi_actual, initial.c_str(), dv.particle_mass, c.particles.diameter, c.particles.density,
      dv.t_contact_1ms * 1e6, dv.t_contact_10ms * 1e6, dv.restitution, dv.steps_per_contact_1ms,
      dv.steps_per_contact_10ms, c.time.dt, dv.t_contact_1ms / 10.0,
      static_cast<unsigned long long>(s.n_steps), c.time.t_end,
      static_cast<unsigned long long>(s.sample_every_steps),
      static_cast<unsigned long long>(s.profile_every_steps), s.snapshot_steps.size());
  return buf;
}

bool same_settings(const Config& a, const Config& b) {
  // Field by field, so that a key added to config.hpp but forgotten here fails the round trip
  // test's resolved_yaml comparison as well.
  const auto& pa = a.particles;
  const auto& pb = b.particles;
  return a.seed == b.seed && a.box.lx == b.box.lx && a.box.ly == b.box.ly && a.box.lz == b.box.lz &&
         same_wall(a, b, 0) && same_wall(a, b, 1) && pa.diameter == pb.diameter &&
         pa.polydispersity == pb.polydispersity && pa.density == pb.density && pa.phi == pb.phi &&
         pa.initial_file == pb.initial_file && pa.release_speed == pb.release_speed &&
         pa.initial_replicate == pb.initial_replicate && pa.initial_phi == pb.initial_phi &&
         pa.initial_perturb == pb.initial_perturb && a.contact.kappa_n == b.contact.kappa_n &&
         a.contact.kappa_t == b.contact.kappa_t && a.contact.gamma_n == b.contact.gamma_n &&
         a.contact.gamma_t == b.contact.gamma_t && a.contact.mu == b.contact.mu &&
         a.bumpy.diameter == b.bumpy.diameter && a.bumpy.spacing == b.bumpy.spacing &&
         a.gravity == b.gravity && a.time.dt == b.time.dt && a.time.t_end == b.time.t_end &&
         a.time.settle == b.time.settle && a.analysis == b.analysis &&
         a.output.sample_every == b.output.sample_every &&
         a.output.wall_layer == b.output.wall_layer &&
         a.output.profile_bins == b.output.profile_bins &&
         a.output.profile_every == b.output.profile_every &&
         a.output.profile_window == b.output.profile_window &&
         a.output.profile_window_every == b.output.profile_window_every &&
         a.output.snapshots == b.output.snapshots &&
         a.output.checkpoint_every == b.output.checkpoint_every;
}

}  // namespace chutewave
