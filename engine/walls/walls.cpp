#include "walls/walls.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/errors.hpp"
#include "contact/contact_law.hpp"
#include "walls/flat_wall.hpp"

namespace chutewave {

namespace {

BumpyLattice lattice_of(const Config& cfg, int s, const WallParams& w) {
  // The key that set the spacing: the wall's own, or the `bumpy:` block's for a named wall.
  const WallSpec& spec = s == 0 ? cfg.walls.lo : cfg.walls.hi;
  const std::string key = spec.kind != WallKind::custom ? "bumpy.spacing"
                          : s == 0                      ? "walls.lo.spacing"
                                                        : "walls.hi.spacing";
  return make_bumpy_lattice(cfg.box, w.bumpy, key);
}

}  // namespace

WallSet::WallSet(const Config& cfg, std::size_t n) : law(cfg.contact) {
  for (int s = 0; s < 2; ++s) {
    WallSide& w = side[static_cast<std::size_t>(s)];
    const WallParams wp = wall_params(cfg, s);
    w.kind = (s == 0 ? cfg.walls.lo : cfg.walls.hi).kind;
    w.geometry = wp.geometry;
    w.rough = wp.friction > 0.0;
    w.is_lo = s == 0;
    w.z = s == 0 ? 0.0 : cfg.box.lz;
    w.law = cfg.contact;
    w.law.mu = wp.friction;
    if (w.geometry == WallGeometry::bumpy) {
      w.lattice = lattice_of(cfg, s, wp);
      reach[static_cast<std::size_t>(s)] = w.lattice.radius;
    }
    for (auto& a : xi[s]) a.assign(n, 0.0);
    if (w.geometry == WallGeometry::bumpy && w.rough) {
      for (int k = 0; k < bump_slots; ++k) {
        bump_id[s][k].assign(n, -1);
        for (auto& a : bump_xi[s][k]) a.assign(n, 0.0);
      }
    }
  }
}

WallEffect WallSet::apply(int s, std::size_t i, std::size_t hist, const Particles& p,
                          double dt) const {
  WallEffect e;
  const WallSide& w = side[static_cast<std::size_t>(s)];
  const double r = p.radius[i];
  const Vec3 n_plane{0.0, 0.0, w.is_lo ? -1.0 : 1.0};
  const Vec3 v{p.vx[i], p.vy[i], p.vz[i]};
  const Vec3 om{p.wx[i], p.wy[i], p.wz[i]};
  // The plane: the wall itself, or the backing plate of a bumpy wall (reached only through a
  // hollow wider than the particle).
  const double delta = w.is_lo ? r - p.z[i] : r - (w.z - p.z[i]);
  auto& x0 = xi[s][0][hist];
  auto& x1 = xi[s][1][hist];
  auto& x2 = xi[s][2][hist];
  if (delta <= 0.0) {
    x0 = x1 = x2 = 0.0;  // contact lost: the spring is forgotten
  } else {
    Vec3 sp{x0, x1, x2};
    const PlaneContact c = plane_contact(delta, n_plane, v, om, r, sp, dt, w.law, w.rough);
    x0 = sp.x;
    x1 = sp.y;
    x2 = sp.z;
    e.force = c.force;
    e.torque = c.torque;
    e.contacts = 1;
    e.max_delta = delta;
  }
  if (w.geometry == WallGeometry::bumpy) {
    const Vec3 c{p.x[i], p.y[i], p.z[i]};
    if (!w.rough) {
      // Smooth: normal force only, no torque.
      for_each_bump(w.lattice, w.z, c, r, [&](Vec3 n, double d, int) {
        const double fn = normal_force(d, dot(v, n), w.law);
        e.force = e.force - fn * n;
        ++e.contacts;
        e.max_delta = std::max(e.max_delta, d);
      });
    } else {
      // Rough: the full law at each sphere, its spring found by the sphere's id.
      unsigned used = 0;
      for_each_bump(w.lattice, w.z, c, r, [&](Vec3 n, double d, int id) {
        int slot = -1, free_slot = -1;
        for (int k = 0; k < bump_slots; ++k) {
          if (bump_id[s][k][hist] == id) slot = k;
          if (free_slot < 0 && bump_id[s][k][hist] < 0 && !(used >> k & 1u)) free_slot = k;
        }
        if (slot < 0 && free_slot >= 0) {
          slot = free_slot;
          bump_id[s][slot][hist] = id;
        }
        // Every slot taken (more spheres touched at once than a hollow holds): this contact's
        // spring starts afresh each step instead of throwing inside the threads' region.
        Vec3 fresh{};
        double* bx[3] = {&fresh.x, &fresh.y, &fresh.z};
        if (slot >= 0) {
          used |= 1u << slot;
          for (int c3 = 0; c3 < 3; ++c3) bx[c3] = &bump_xi[s][slot][c3][hist];
        }
        Vec3 sp{*bx[0], *bx[1], *bx[2]};
        const ContactForce cf = contact_force(d, n, v + r * cross(om, n), sp, dt, w.law, true);
        *bx[0] = sp.x;
        *bx[1] = sp.y;
        *bx[2] = sp.z;
        e.force = e.force + cf.force;
        e.torque = e.torque + r * cf.n_x_ft;
        ++e.contacts;
        e.max_delta = std::max(e.max_delta, d);
      });
      for (int k = 0; k < bump_slots; ++k) {
        if (used >> k & 1u || bump_id[s][k][hist] < 0) continue;
        bump_id[s][k][hist] = -1;  // contact lost
        for (auto& a : bump_xi[s][k]) a[hist] = 0.0;
      }
    }
  }
  e.load = -e.force;
  return e;
}

void WallSet::forget(int s, std::size_t hist) const {
  xi[s][0][hist] = xi[s][1][hist] = xi[s][2][hist] = 0.0;
  if (bump_id[s][0].empty()) return;
  for (int k = 0; k < bump_slots; ++k) {
    bump_id[s][k][hist] = -1;
    for (auto& a : bump_xi[s][k]) a[hist] = 0.0;
  }
}

double WallSet::elastic_energy(int s, std::size_t i, std::size_t hist, const Particles& p) const {
  const WallSide& w = side[static_cast<std::size_t>(s)];
  const double r = p.radius[i];
  const double delta = w.is_lo ? r - p.z[i] : r - (w.z - p.z[i]);
  double e = 0.0;
  if (delta > 0.0) {
    e += normal_elastic_energy(delta, w.law);
    if (w.rough)
      e += tangential_elastic_energy(Vec3{xi[s][0][hist], xi[s][1][hist], xi[s][2][hist]}, delta,
                                     w.law);
  }
  if (w.geometry != WallGeometry::bumpy) return e;
  for_each_bump(w.lattice, w.z, Vec3{p.x[i], p.y[i], p.z[i]}, r, [&](Vec3, double d, int id) {
    e += normal_elastic_energy(d, w.law);
    if (!w.rough) return;
    for (int k = 0; k < bump_slots; ++k) {
      if (bump_id[s][k][hist] != id) continue;
      const auto* bx = bump_xi[s][k];
      e += tangential_elastic_energy(Vec3{bx[0][hist], bx[1][hist], bx[2][hist]}, d, w.law);
    }
  });
  return e;
}

void WallSet::export_history(std::vector<ContactHistoryEntry>& out) const {
  for (int s = 0; s < 2; ++s) {
    if (!side[s].rough) continue;
    for (std::size_t i = 0; i < xi[s][0].size(); ++i) {
      if (xi[s][0][i] == 0.0 && xi[s][1][i] == 0.0 && xi[s][2][i] == 0.0) continue;
      ContactHistoryEntry e;
      e.i = static_cast<std::int64_t>(i);
      e.j = s == 0 ? ContactHistoryEntry::wall_lo : ContactHistoryEntry::wall_hi;
      for (int k = 0; k < 3; ++k) e.xi[k] = xi[s][k][i];
      out.push_back(e);
    }
    if (bump_id[s][0].empty()) continue;
    for (std::size_t i = 0; i < xi[s][0].size(); ++i) {
      for (int k = 0; k < bump_slots; ++k) {
        if (bump_id[s][k][i] < 0) continue;
        ContactHistoryEntry e;
        e.i = static_cast<std::int64_t>(i);
        e.j = bump_partner(s, bump_id[s][k][i]);
        for (int c = 0; c < 3; ++c) e.xi[c] = bump_xi[s][k][c][i];
        out.push_back(e);
      }
    }
  }
}

void WallSet::import_history(const std::vector<ContactHistoryEntry>& in) {
  for (int s = 0; s < 2; ++s) {
    for (auto& a : xi[s]) std::fill(a.begin(), a.end(), 0.0);
    for (int k = 0; k < bump_slots; ++k) {
      std::fill(bump_id[s][k].begin(), bump_id[s][k].end(), -1);
      for (auto& a : bump_xi[s][k]) std::fill(a.begin(), a.end(), 0.0);
    }
  }
  const std::size_t n = xi[0][0].size();
  for (const auto& e : in) {
    if (e.j >= 0) continue;
    const bool plane = e.j == ContactHistoryEntry::wall_lo || e.j == ContactHistoryEntry::wall_hi;
    const int s =
        plane ? (e.j == ContactHistoryEntry::wall_lo ? 0 : 1) : static_cast<int>((-3 - e.j) % 2);
    const std::int64_t id = plane ? -1 : (-3 - e.j) / 2;
    const WallSide& w = side[static_cast<std::size_t>(s)];
    const bool fits = e.i >= 0 && static_cast<std::size_t>(e.i) < n && w.rough &&
                      (plane || (w.geometry == WallGeometry::bumpy && id < w.lattice.spheres()));
    std::size_t slot = bump_slots;
    if (fits && !plane) {
      const auto i = static_cast<std::size_t>(e.i);
      for (std::size_t k = 0; k < bump_slots && slot == bump_slots; ++k)
        if (bump_id[s][k][i] < 0) slot = k;
    }
    if (!fits || (!plane && slot == bump_slots)) {
      std::ostringstream m;
      m << "contact history entry (" << e.i << ", " << e.j
        << ") names no rough wall contact of a particle";
      throw InputError(m.str());
    }
    const auto i = static_cast<std::size_t>(e.i);
    if (plane) {
      for (int k = 0; k < 3; ++k) xi[s][k][i] = e.xi[k];
    } else {
      bump_id[s][slot][i] = static_cast<std::int32_t>(id);
      for (int k = 0; k < 3; ++k) bump_xi[s][slot][k][i] = e.xi[k];
    }
  }
}

namespace {

struct WallNumbers {
  WallParams p;
  BumpyLattice lat;
  HollowGeometry hollow;
};

WallNumbers wall_numbers(const Config& cfg, int s) {
  WallNumbers w;
  w.p = wall_params(cfg, s);
  if (w.p.geometry == WallGeometry::bumpy) {
    w.lat = lattice_of(cfg, s, w.p);
    w.hollow = hollow_geometry(w.lat, cfg.box, 0.5 * cfg.particles.diameter);
  }
  return w;
}

std::string g17(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

std::string wall_params_json(const Config& cfg, int s) {
  const WallNumbers w = wall_numbers(cfg, s);
  std::string j = std::string("{\"label\": \"") + wall_label(cfg, s) + "\", \"geometry\": \"" +
                  to_string(w.p.geometry) + "\", \"friction\": " + g17(w.p.friction);
  if (w.p.geometry == WallGeometry::bumpy && w.lat.layer) {
    const WallSpec& spec = s == 0 ? cfg.walls.lo : cfg.walls.hi;
    j += ", \"diameter\": " + g17(w.p.bumpy.diameter) +
         ", \"lattice\": \"random\", \"polydispersity\": " + g17(w.p.bumpy.polydispersity) +
         ", \"target_coverage\": " + g17(w.p.bumpy.target_coverage) +
         ", \"seed\": " + std::to_string(spec.seed.value_or(cfg.seed)) +
         ", \"spheres\": " + std::to_string(w.lat.spheres()) +
         ", \"coverage\": " + g17(w.hollow.coverage) + ", \"nn_mean\": " + g17(w.hollow.nn_mean) +
         ", \"nn_min\": " + g17(w.hollow.nn_min) + ", \"nn_max\": " + g17(w.hollow.nn_max) +
         ", \"hollow_depth\": " + g17(w.hollow.depth_mean) +
         ", \"hollow_depth_min\": " + g17(w.hollow.depth_min) +
         ", \"hollow_depth_max\": " + g17(w.hollow.depth_max) +
         ", \"hollows\": " + std::to_string(w.hollow.hollows) +
         ", \"plane_share\": " + g17(w.hollow.plane_share) +
         ", \"reaches_plane\": " + (w.hollow.reaches_plane ? "true" : "false");
  } else if (w.p.geometry == WallGeometry::bumpy) {
    j += ", \"diameter\": " + g17(w.p.bumpy.diameter) + ", \"spacing\": " + g17(w.p.bumpy.spacing) +
         ", \"lattice\": \"" + to_string(w.p.bumpy.lattice) +
         "\", \"nx\": " + std::to_string(w.lat.nx) + ", \"ny\": " + std::to_string(w.lat.ny) +
         ", \"ax\": " + g17(w.lat.ax) + ", \"ay\": " + g17(w.lat.ay) +
         ", \"coverage\": " + g17(w.hollow.coverage) +
         ", \"hollow_depth\": " + g17(w.hollow.depth) +
         ", \"reaches_plane\": " + (w.hollow.reaches_plane ? "true" : "false");
    // rows and fit where they differ from the defaults: older runs' records stay as they were
    if (w.lat.rows_y) j += ", \"rows\": \"y\"";
    if (w.p.bumpy.fit != LatticeFit::stretch)
      j += std::string(", \"fit\": \"") + to_string(w.p.bumpy.fit) +
           "\", \"nn\": " + g17(w.hollow.nn_min);
  }
  return j + "}";
}

std::string describe_walls(const Config& cfg) {
  std::ostringstream o;
  const double d = cfg.particles.diameter;
  for (int s = 0; s < 2; ++s) {
    const WallNumbers w = wall_numbers(cfg, s);
    char buf[1024];
    if (w.p.geometry == WallGeometry::flat) {
      std::snprintf(buf, sizeof buf, "wall %s:            %s: flat, friction %g%s\n",
                    s == 0 ? "lo" : "hi", wall_label(cfg, s).c_str(), w.p.friction,
                    w.p.friction > 0.0 ? " (normal and tangential law)" : " (normal force only)");
    } else if (w.lat.layer) {
      const double dw = w.p.bumpy.diameter;
      char plane[96] = "";
      if (w.hollow.reaches_plane) {
        std::snprintf(plane, sizeof plane,
                      "; it reaches the backing plane over %.2g %% of the wall",
                      100.0 * w.hollow.plane_share);
      }
      std::snprintf(
          buf, sizeof buf,
          "wall %s:            %s: bumpy, friction %g%s\n"
          "  layer used:       random, %d spheres, d_w uniform in [%g, %g] m (%.3g d, "
          "polydispersity %g), seed %llu\n"
          "  coverage:         %.1f %% of the wall plane under the spheres' equators (%.3g "
          "asked)\n"
          "  neighbours:       nearest centre %.3g d_w on average (%.4g m), from %.3g to %.3g "
          "d_w; no two spheres closer than touching (smallest gap %.2g d_w)\n"
          "  hollows:          %d; a particle of diameter d sinks %.3g d on average (from %.3g "
          "to %.3g d) below one on top of a sphere of the mean size%s\n",
          s == 0 ? "lo" : "hi", wall_label(cfg, s).c_str(), w.p.friction,
          w.p.friction > 0.0 ? " (normal and tangential law at each sphere)"
                             : " (normal force only)",
          w.lat.spheres(), dw * (1.0 - w.p.bumpy.polydispersity),
          dw * (1.0 + w.p.bumpy.polydispersity), dw / d, w.p.bumpy.polydispersity,
          (s == 0 ? cfg.walls.lo : cfg.walls.hi).seed.value_or(cfg.seed), 100.0 * w.hollow.coverage,
          w.p.bumpy.target_coverage, w.hollow.nn_mean / dw, w.hollow.nn_mean, w.hollow.nn_min / dw,
          w.hollow.nn_max / dw, w.lat.layer->min_gap / dw, w.hollow.hollows,
          w.hollow.depth_mean / d, w.hollow.depth_min / d, w.hollow.depth_max / d, plane);
    } else {
      const bool hex = w.lat.kind == WallLattice::hex;
      const double dw = w.p.bumpy.diameter;
      const char* fit = w.p.bumpy.fit == LatticeFit::stretch    ? "stretched to fit"
                        : w.p.bumpy.fit == LatticeFit::compress ? "compressed to fit"
                                                                : "the nearest fit to";
      char overlap[96] = "";
      if (w.hollow.nn_min < dw) {
        std::snprintf(overlap, sizeof overlap,
                      "; neighbours %.3g d_w apart, overlapping by %.3g d_w", w.hollow.nn_min / dw,
                      1.0 - w.hollow.nn_min / dw);
      }
      std::snprintf(
          buf, sizeof buf,
          "wall %s:            %s: bumpy, friction %g%s\n"
          "  lattice used:     %s, %d x %d spheres of d_w = %g m (%.3g d); in-row spacing %g m, "
          "rows %g m apart%s (a = %g m asked, %s the periodic box%s)\n"
          "  coverage:         %.1f %% of the wall plane under the spheres' equators\n"
          "  hollows:          a particle of diameter d sinks %.3g d (%.3g m) between the spheres"
          "%s\n",
          s == 0 ? "lo" : "hi", wall_label(cfg, s).c_str(), w.p.friction,
          w.p.friction > 0.0 ? " (normal and tangential law at each sphere)"
                             : " (normal force only)",
          hex ? "hexagonal" : "square", w.lat.nx, w.lat.ny, w.p.bumpy.diameter,
          w.p.bumpy.diameter / d, w.lat.ax, w.lat.ay,
          !hex           ? ""
          : w.lat.rows_y ? ", rows along y (the flow)"
                         : "",
          w.p.bumpy.spacing, fit, overlap, 100.0 * w.hollow.coverage, w.hollow.depth / d,
          w.hollow.depth, w.hollow.reaches_plane ? ", down to the backing plane" : "");
    }
    o << buf;
  }
  return o.str();
}

}  // namespace chutewave
