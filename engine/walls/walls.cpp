#include "walls/walls.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/errors.hpp"
#include "contact/contact_law.hpp"

namespace chutewave {

BumpyLattice make_bumpy_lattice(const Box& box, const BumpySpec& spec) {
  BumpyLattice lat;
  lat.radius = 0.5 * spec.diameter;
  const double row = spec.spacing * std::sqrt(3.0) / 2.0;
  lat.nx = static_cast<int>(std::floor(box.lx / spec.spacing * (1.0 + 1e-12)));
  lat.ny = 2 * static_cast<int>(std::floor(box.ly / (2.0 * row) * (1.0 + 1e-12)));
  if (lat.nx < 2 || lat.ny < 2 || spec.spacing <= 0.0) {
    std::ostringstream m;
    m << "bumpy.spacing = " << spec.spacing << ": a hexagonal wall lattice needs at least 2 spheres"
      << " per row and 2 rows in the box (" << box.lx << " x " << box.ly
      << " m), so spacing must be in (0, " << std::min(box.lx / 2.0, box.ly / std::sqrt(3.0))
      << "]";
    throw InputError(m.str());
  }
  lat.ax = box.lx / lat.nx;
  lat.ay = box.ly / lat.ny;
  return lat;
}

namespace {

// Calls visit(n, delta) for every wall sphere of the lattice in plane z_w that overlaps the
// sphere (centre c, radius r). Unwrapped row and column indices make the separation direct (no
// minimum image); only the row parity (the ax/2 shift) comes from the index, and ny is even.
template <class Visit>
void for_each_bump(const BumpyLattice& lat, double z_w, Vec3 c, double r, Visit&& visit) {
  const double reach = r + lat.radius;
  const double dz = z_w - c.z;
  if (std::abs(dz) >= reach) return;
  const long k0 = static_cast<long>(std::ceil((c.y - reach) / lat.ay));
  const long k1 = static_cast<long>(std::floor((c.y + reach) / lat.ay));
  for (long k = k0; k <= k1; ++k) {
    const double dy = static_cast<double>(k) * lat.ay - c.y;
    const double off = (k & 1L) ? 0.5 : 0.0;
    const long m0 = static_cast<long>(std::ceil((c.x - reach) / lat.ax - off));
    const long m1 = static_cast<long>(std::floor((c.x + reach) / lat.ax - off));
    for (long m = m0; m <= m1; ++m) {
      const double dx = (static_cast<double>(m) + off) * lat.ax - c.x;
      const double dist2 = dx * dx + dy * dy + dz * dz;
      if (dist2 >= reach * reach) continue;
      const double dist = std::sqrt(dist2);
      visit(Vec3{dx / dist, dy / dist, dz / dist}, reach - dist);
    }
  }
}

}  // namespace

void bumpy_contacts(const BumpyLattice& lat, double z_w, Vec3 c, Vec3 v, double r,
                    const ContactParams& law, std::vector<BumpyContact>& out) {
  for_each_bump(lat, z_w, c, r, [&](Vec3 n, double delta) {
    // Smooth: normal force only, from the particle's own velocity (wall at rest; the spin term
    // (r w x n).n vanishes).
    const double fn = normal_force(delta, dot(v, n), law);
    out.push_back({n, delta, -(fn * n)});
  });
}

WallSet::WallSet(const Config& cfg, std::size_t n) : law(cfg.contact) {
  side[0].kind = cfg.walls.lo;
  side[0].is_lo = true;
  side[0].z = 0.0;
  side[1].kind = cfg.walls.hi;
  side[1].is_lo = false;
  side[1].z = cfg.box.lz;
  for (int s = 0; s < 2; ++s) {
    if (side[s].kind == WallKind::bumpy_smooth) {
      side[s].lattice = make_bumpy_lattice(cfg.box, cfg.bumpy);
      reach[s] = side[s].lattice.radius;
    }
    for (auto& a : xi[s]) a.assign(n, 0.0);
  }
}

WallEffect WallSet::apply(int s, std::size_t i, std::size_t hist, const Particles& p,
                          double dt) const {
  WallEffect e;
  const WallSide& w = side[static_cast<std::size_t>(s)];
  const double r = p.radius[i];
  if (w.kind == WallKind::flat_rough) {
    const double delta = w.is_lo ? r - p.z[i] : r - (w.z - p.z[i]);
    auto& x0 = xi[s][0][hist];
    auto& x1 = xi[s][1][hist];
    auto& x2 = xi[s][2][hist];
    if (delta <= 0.0) {
      x0 = x1 = x2 = 0.0;  // contact lost: the spring is forgotten
      return e;
    }
    const Vec3 n{0.0, 0.0, w.is_lo ? -1.0 : 1.0};
    const Vec3 om{p.wx[i], p.wy[i], p.wz[i]};
    const Vec3 v = Vec3{p.vx[i], p.vy[i], p.vz[i]} + r * cross(om, n);
    Vec3 sp{x0, x1, x2};
    const ContactForce c = contact_force(delta, n, v, sp, dt, law, true);
    x0 = sp.x;
    x1 = sp.y;
    x2 = sp.z;
    e.force = c.force;
    e.torque = r * c.n_x_ft;
    e.load = -c.force;
    e.contacts = 1;
    e.max_delta = delta;
    return e;
  }
  // bumpy-smooth: normal force only, no torque.
  const Vec3 v{p.vx[i], p.vy[i], p.vz[i]};
  for_each_bump(w.lattice, w.z, Vec3{p.x[i], p.y[i], p.z[i]}, r, [&](Vec3 n, double delta) {
    const double fn = normal_force(delta, dot(v, n), law);
    e.force = e.force - fn * n;
    ++e.contacts;
    e.max_delta = std::max(e.max_delta, delta);
  });
  e.load = -e.force;
  return e;
}

void WallSet::export_history(std::vector<ContactHistoryEntry>& out) const {
  for (int s = 0; s < 2; ++s) {
    if (side[s].kind != WallKind::flat_rough) continue;
    for (std::size_t i = 0; i < xi[s][0].size(); ++i) {
      if (xi[s][0][i] == 0.0 && xi[s][1][i] == 0.0 && xi[s][2][i] == 0.0) continue;
      ContactHistoryEntry e;
      e.i = static_cast<std::int64_t>(i);
      e.j = s == 0 ? ContactHistoryEntry::wall_lo : ContactHistoryEntry::wall_hi;
      for (int k = 0; k < 3; ++k) e.xi[k] = xi[s][k][i];
      out.push_back(e);
    }
  }
}

void WallSet::import_history(const std::vector<ContactHistoryEntry>& in) {
  for (int s = 0; s < 2; ++s)
    for (auto& a : xi[s]) std::fill(a.begin(), a.end(), 0.0);
  for (const auto& e : in) {
    if (e.j >= 0) continue;
    const int s = e.j == ContactHistoryEntry::wall_lo   ? 0
                  : e.j == ContactHistoryEntry::wall_hi ? 1
                                                        : -1;
    if (s < 0 || e.i < 0 || static_cast<std::size_t>(e.i) >= xi[0][0].size() ||
        side[static_cast<std::size_t>(s)].kind != WallKind::flat_rough) {
      std::ostringstream m;
      m << "contact history entry (" << e.i << ", " << e.j
        << ") names no flat-rough wall contact of a particle";
      throw InputError(m.str());
    }
    for (int k = 0; k < 3; ++k) xi[s][k][static_cast<std::size_t>(e.i)] = e.xi[k];
  }
}

}  // namespace chutewave
