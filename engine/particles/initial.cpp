// Particles from files: the CSV of design §2 (collisions set up by hand), or the last state of
// an HDF5 run or checkpoint; and initial_state(), which picks the source the config names.
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "common/errors.hpp"
#include "output/output.hpp"
#include "particles/packing.hpp"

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
                     " is out of range; valid: particles.density > 0 kg/m^3");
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

Packing initial_state(const Config& c) {
  if (c.particles.phi) return make_packing(c);
  if (!c.particles.initial_file) {
    throw InputError(
        "particles.phi is missing; valid: a target solid fraction or particles.initial.file");
  }
  const std::string& f = *c.particles.initial_file;
  const auto ends = [&](std::string_view ext) {
    return f.size() > ext.size() && std::string_view(f).substr(f.size() - ext.size()) == ext;
  };
  Packing out;
  if (ends(".csv")) {
    out.particles = read_particles_csv(f, c.particles.density);
  } else if (ends(".h5") || ends(".hdf5")) {
    out.particles = read_last_snapshot(f, c.particles.density);
    if (out.particles.size() == 0) throw InputError(f + ": holds no particles");
  } else {
    throw InputError(
        "particles.initial.file = '" + f +
        "' is of no known kind; valid: a .csv particles file or an .h5 run or checkpoint");
  }
  Particles& p = out.particles;
  double solid = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    // Periodic in x and y: any x is the same place as x mod lx.
    p.x[i] -= c.box.lx * std::floor(p.x[i] / c.box.lx);
    if (p.x[i] >= c.box.lx) p.x[i] -= c.box.lx;
    p.y[i] -= c.box.ly * std::floor(p.y[i] / c.box.ly);
    if (p.y[i] >= c.box.ly) p.y[i] -= c.box.ly;
    solid += 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[i], 3);
  }
  out.phi_actual = solid / (c.box.lx * c.box.ly * c.box.lz);
  return out;
}

}  // namespace chutewave
