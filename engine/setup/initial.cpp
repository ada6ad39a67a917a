// Particles from files: the CSV of docs/design.md §2 (collisions set up by hand), or the last state
// of an HDF5 run or checkpoint; and initial_state(), which picks the source the config names.
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "common/errors.hpp"
#include "common/sha256.hpp"
#include "config/load.hpp"
#include "output/output.hpp"
#include "setup/initial_state.hpp"
#include "setup/packing.hpp"
#include "walls/walls.hpp"

namespace chutewave {

namespace {

constexpr const char* csv_columns[10] = {"x",  "y",  "z",  "vx", "vy",
                                         "vz", "wx", "wy", "wz", "radius"};
constexpr const char* csv_header = "x,y,z,vx,vy,vz,wx,wy,wz,radius";

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

std::string shown(std::string_view s) {
  std::string out;
  for (char c : s.substr(0, 40)) {
    const auto u = static_cast<unsigned char>(c);
    out += (u >= 0x20 && u < 0x7f) ? c : '?';
  }
  return s.size() > 40 ? out + "..." : out;
}

void fill_mass(Particles& p, double density) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i];
    p.mass[i] = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    p.inertia[i] = 0.4 * p.mass[i] * r * r;
  }
}

}  // namespace

Particles read_particles_csv(const std::string& path, double density) {
  if (!(density > 0.0 && std::isfinite(density))) {
    throw InputError(path + ": particles.density = " + std::to_string(density) +
                         " is out of range; valid: particles.density > 0 kg/m^3",
                     "particles.density");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(path + ": cannot open the particles file (" + std::strerror(errno) +
                     "); particles.initial.file must name a readable CSV");
  }
  Particles p;
  std::vector<double>* dst[10] = {&p.x,  &p.y,  &p.z,  &p.vx, &p.vy,
                                  &p.vz, &p.wx, &p.wy, &p.wz, &p.radius};
  std::string line;
  std::size_t line_no = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string_view body = trim(line);
    if (body.empty() || body.front() == '#') continue;
    const std::string at = path + ":" + std::to_string(line_no);
    if (!header_seen) {
      std::string names;
      std::string_view rest = body;
      while (true) {
        const auto comma = rest.find(',');
        if (!names.empty()) names += ',';
        names += trim(rest.substr(0, comma));
        if (comma == std::string_view::npos) break;
        rest.remove_prefix(comma + 1);
      }
      if (names != csv_header) {
        throw InputError(at + ": the header is '" + shown(body) + "'; valid: " + csv_header);
      }
      header_seen = true;
      continue;
    }
    std::size_t col = 0, pos = 0;
    while (true) {
      const auto comma = line.find(',', pos);
      const std::string_view raw(line.data() + pos,
                                 (comma == std::string::npos ? line.size() : comma) - pos);
      const std::string where = at + ":" + std::to_string(pos + 1) + ": column ";
      if (col >= 10) {
        throw InputError(where + std::to_string(col + 1) +
                         ": more than 10 values; valid: " + csv_header);
      }
      std::string_view field = trim(raw);
      if (!field.empty() && field.front() == '+') field.remove_prefix(1);
      double v = 0.0;
      const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
      if (field.empty() || ec != std::errc() || end != field.data() + field.size() ||
          !std::isfinite(v)) {
        throw InputError(where + csv_columns[col] + ": expected a finite number, got '" +
                         shown(raw) + "'");
      }
      if (col == 9 && !(v > 0.0)) {
        throw InputError(where + "radius: " + shown(raw) + " is out of range; valid: radius > 0 m");
      }
      dst[col]->push_back(v);
      ++col;
      if (comma == std::string::npos) break;
      pos = comma + 1;
    }
    if (col != 10) {
      throw InputError(at + ": " + std::to_string(col) + " values; valid: 10 (" + csv_header + ")");
    }
  }
  if (in.bad()) throw InputError(path + ": read error");
  if (!header_seen)
    throw InputError(path + ": empty; valid: a header " + std::string(csv_header) +
                     " and one row per particle");
  if (p.x.empty())
    throw InputError(path + ": no particles after the header; valid: one row per particle");
  const std::size_t n = p.x.size();
  for (auto* v : {&p.fx, &p.fy, &p.fz, &p.tx, &p.ty, &p.tz, &p.mass, &p.inertia}) v->assign(n, 0.0);
  fill_mass(p, density);
  return p;
}

namespace {

std::string g17(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string box_text(const Box& b) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.9g x %.9g x %.9g m", b.lx, b.ly, b.lz);
  return buf;
}

bool close_to(double a, double b) { return std::abs(a - b) <= 1e-9 * std::abs(b); }

// Where the source came from, for the chain of initial_state records: the source's own record
// when it was itself started from a file, a random packing's target and seed otherwise.
nlohmann::json source_origin(const RunInfo& info) {
  if (!info.initial_state.empty()) {
    nlohmann::json j = nlohmann::json::parse(info.initial_state, nullptr, false);
    if (!j.is_discarded()) return j;
  }
  try {
    const Config src = parse_config(info.config_yaml, "source config");
    if (src.particles.phi)
      return {{"kind", "packing"}, {"phi_target", *src.particles.phi}, {"seed", src.seed}};
    if (src.particles.initial_file)  // started from a file before these records existed
      return {{"kind", "file"}, {"file", *src.particles.initial_file}};
  } catch (const InputError&) {
    // A config this engine no longer reads: the chain ends here, unknown.
  }
  return nullptr;
}

// Springs with wall s survive into the run only where that wall can hold them (header).
bool keeps_wall_spring(const ContactHistoryEntry& e, const Config& c, const RunInfo& src,
                       bool replicated) {
  if (e.j >= 0) return true;
  const bool plane = e.j == ContactHistoryEntry::wall_lo || e.j == ContactHistoryEntry::wall_hi;
  const int s =
      plane ? (e.j == ContactHistoryEntry::wall_lo ? 0 : 1) : static_cast<int>((-3 - e.j) % 2);
  const WallParams w = wall_params(c, s);
  if (plane) return w.geometry == WallGeometry::flat && w.friction > 0.0;
  const std::string& was = s == 0 ? src.wall_lo_params : src.wall_hi_params;
  return !replicated && !was.empty() && was == wall_params_json(c, s);
}

// Positions into [0, lx) x [0, ly): the periodic directions. The second test catches a
// floor() that rounds a position just below 0 up to exactly L.
void wrap_periodic(Particles& p, double lx, double ly) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.x[i] -= lx * std::floor(p.x[i] / lx);
    if (p.x[i] >= lx) p.x[i] -= lx;
    p.y[i] -= ly * std::floor(p.y[i] / ly);
    if (p.y[i] >= ly) p.y[i] -= ly;
  }
}

}  // namespace

Packing initial_state(const Config& c) {
  if (c.particles.phi) return make_packing(c);
  if (!c.particles.initial_file) {
    throw InputError(
        "particles.phi is missing; valid: a target solid fraction or particles.initial.file",
        "particles.phi");
  }
  const std::string& f = *c.particles.initial_file;
  const auto ends = [&](std::string_view ext) {
    return f.size() > ext.size() && std::string_view(f).substr(f.size() - ext.size()) == ext;
  };
  const int nx = c.particles.initial_replicate[0], ny = c.particles.initial_replicate[1];
  StateWithSprings st;
  InitialOrigin o;
  o.file = f;
  RunInfo src;
  if (ends(".csv")) {
    st.particles = read_particles_csv(f, c.particles.density);
    o.kind = "csv";
    // A CSV holds no box: the source is taken to be one tile of the run's box.
    o.box = {c.box.lx / nx, c.box.ly / ny, c.box.lz};
  } else if (ends(".h5") || ends(".hdf5")) {
    StoredState stored;
    try {
      stored = read_stored_state(f, c.particles.density);
    } catch (const InputError& e) {
      throw InputError(std::string("particles.initial.file: ") + e.what());
    }
    st.particles = std::move(stored.particles);
    st.history = std::move(stored.history);
    src = std::move(stored.info);
    o.kind = stored.checkpoint ? "checkpoint" : "run";
    o.t = stored.t;
    o.box = {src.box[0], src.box[1], src.box[2]};
    const Box tiled{nx * o.box.lx, ny * o.box.ly, o.box.lz};
    if (!(close_to(c.box.lx, tiled.lx) && close_to(c.box.ly, tiled.ly) &&
          close_to(c.box.lz, tiled.lz))) {
      throw InputError("box = " + box_text(c.box) + " is not the tiled box of " + f + ": its box " +
                           box_text(o.box) + " times particles.initial.replicate [" +
                           std::to_string(nx) + ", " + std::to_string(ny) +
                           "] = " + box_text(tiled) +
                           "; valid: box equal to the tiled box (to a relative 1e-9)",
                       "box");
    }
  } else {
    throw InputError(
        "particles.initial.file = '" + f +
            "' is of no known kind; valid: a .csv particles file or an .h5 run or checkpoint",
        "particles.initial.file");
  }
  o.sha256 = sha256_file(f);
  Particles& p = st.particles;
  // Periodic in x and y: any x is the same place as x mod lx (of the source's box, so that the
  // copies of a replicated state do not overlap).
  wrap_periodic(p, o.box.lx, o.box.ly);
  o.springs_source = st.history.size();
  o.steps.push_back({"source", p.size(), solid_fraction(p, o.box)});

  nlohmann::json ops = nlohmann::json::array();
  if (nx != 1 || ny != 1) {
    const double n_all = static_cast<double>(p.size()) * nx * ny;
    if (n_all > 5.0e6) {
      throw InputError("particles.initial.replicate = [" + std::to_string(nx) + ", " +
                           std::to_string(ny) + "] makes " + g17(n_all) + " particles from " +
                           std::to_string(p.size()) + "; valid: at most 5e6 in all",
                       "particles.initial.replicate");
    }
    replicate(st, o.box, nx, ny);
    o.steps.push_back({"replicate " + std::to_string(nx) + " x " + std::to_string(ny),
                       st.particles.size(), solid_fraction(st.particles, c.box)});
    ops.push_back({{"op", "replicate"},
                   {"nx", nx},
                   {"ny", ny},
                   {"n", st.particles.size()},
                   {"phi", o.steps.back().phi}});
  }
  if (c.particles.initial_phi) {
    const double target = *c.particles.initial_phi;
    thin(st, c.box, target, c.seed);
    char what[64];
    std::snprintf(what, sizeof what, "thin to %g", target);
    o.steps.push_back({what, st.particles.size(), solid_fraction(st.particles, c.box)});
    ops.push_back({{"op", "thin"},
                   {"phi_target", target},
                   {"seed", c.seed},
                   {"n", st.particles.size()},
                   {"phi", o.steps.back().phi}});
  }
  if (c.particles.initial_perturb > 0.0) {
    perturb(st.particles, c.particles.initial_perturb, c.seed);
    char what[64];
    std::snprintf(what, sizeof what, "perturb %g m/s", c.particles.initial_perturb);
    o.steps.push_back({what, st.particles.size(), solid_fraction(st.particles, c.box)});
    ops.push_back({{"op", "perturb"},
                   {"scale", c.particles.initial_perturb},
                   {"distribution",
                    "uniform in [-scale, scale] per component, mass-weighted mean "
                    "removed; spins unchanged"},
                   {"seed", c.seed},
                   {"n", st.particles.size()},
                   {"phi", o.steps.back().phi}});
  }

  const bool replicated = nx != 1 || ny != 1;
  std::erase_if(st.history, [&](const ContactHistoryEntry& e) {
    return !keeps_wall_spring(e, c, src, replicated);
  });
  o.springs_kept = st.history.size();

  Packing out;
  out.particles = std::move(st.particles);
  out.history = std::move(st.history);
  Particles& q = out.particles;
  // The tiled box may differ from the run's by rounding: positions live in [0, L) of the run.
  wrap_periodic(q, c.box.lx, c.box.ly);
  out.phi_actual = solid_fraction(q, c.box);

  nlohmann::json j;
  j["file"] = f;
  j["kind"] = o.kind;
  j["sha256"] = o.sha256;
  j["t"] = o.t ? nlohmann::json(*o.t) : nlohmann::json(nullptr);
  j["n"] = o.steps.front().n;
  j["phi"] = o.steps.front().phi;
  j["box"] = {o.box.lx, o.box.ly, o.box.lz};
  if (o.kind == "csv") {
    j["seed"] = nullptr;
    j["config_sha256"] = nullptr;
    j["source"] = nullptr;
  } else {
    j["seed"] = src.seed;
    j["config_sha256"] = sha256_hex(src.config_yaml);
    j["source"] = source_origin(src);
  }
  j["operations"] = ops;
  j["order"] = "replicate, thin, perturb";
  j["springs"] = {{"source", o.springs_source}, {"kept", o.springs_kept}};
  o.json = j.dump();
  out.origin = std::move(o);
  return out;
}

}  // namespace chutewave
