// The operations of particles.initial on a state read from a file (initial_state.hpp):
// replicate, thin, perturb. Pure functions of particles, springs and a seed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <utility>

#include "common/errors.hpp"
#include "setup/initial_state.hpp"
#include "setup/packing.hpp"

namespace chutewave {

namespace {

double volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

// A generator of its own per operation, so that thinning and perturbing draw independent
// numbers from the one run seed (std::seed_seq's mixing is specified by the standard, so the
// numbers are the same with every library).
std::mt19937_64 stream(std::uint64_t seed, std::uint32_t tag) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed & 0xffffffffu),
                    static_cast<std::uint32_t>(seed >> 32), tag};
  return std::mt19937_64(seq);
}
constexpr std::uint32_t thin_tag = 0x7468696e;     // "thin"
constexpr std::uint32_t perturb_tag = 0x70657274;  // "pert"

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// Copies the particles at `keep` (increasing indices) into a new state, springs remapped.
void keep_only(StateWithSprings& s, const std::vector<std::size_t>& keep) {
  Particles& p = s.particles;
  const std::size_t n = p.size();
  std::vector<std::int64_t> new_index(n, -1);
  for (std::size_t k = 0; k < keep.size(); ++k) new_index[keep[k]] = static_cast<std::int64_t>(k);
  for (std::vector<double>* v :
       {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy, &p.fz, &p.tx,
        &p.ty, &p.tz, &p.radius, &p.mass, &p.inertia}) {
    std::vector<double> out(keep.size());
    for (std::size_t k = 0; k < keep.size(); ++k) out[k] = (*v)[keep[k]];
    v->swap(out);
  }
  std::vector<ContactHistoryEntry> kept;
  for (ContactHistoryEntry e : s.history) {
    const std::int64_t i = new_index[static_cast<std::size_t>(e.i)];
    if (i < 0) continue;
    if (e.j >= 0) {
      const std::int64_t j = new_index[static_cast<std::size_t>(e.j)];
      if (j < 0) continue;
      e.j = j;  // kept particles keep their order, so i < j still holds
    }
    e.i = i;
    kept.push_back(e);
  }
  s.history.swap(kept);
}

}  // namespace

double solid_fraction(const Particles& p, const Box& box) {
  double solid = 0.0;
  for (double r : p.radius) solid += volume(r);
  return solid / (box.lx * box.ly * box.lz);
}

void replicate(StateWithSprings& s, const Box& src, int nx, int ny) {
  Particles& p = s.particles;
  const std::size_t n = p.size();
  const auto copies = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  Particles out;
  out.resize(n * copies);
  for (int b = 0; b < ny; ++b)
    for (int a = 0; a < nx; ++a) {
      const std::size_t base = (static_cast<std::size_t>(a) + static_cast<std::size_t>(nx * b)) * n;
      const double sx = a * src.lx, sy = b * src.ly;
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t k = base + i;
        out.x[k] = p.x[i] + sx;  // copy (0, 0) keeps the source's bits
        out.y[k] = p.y[i] + sy;
        out.z[k] = p.z[i];
        out.vx[k] = p.vx[i], out.vy[k] = p.vy[i], out.vz[k] = p.vz[i];
        out.wx[k] = p.wx[i], out.wy[k] = p.wy[i], out.wz[k] = p.wz[i];
        out.fx[k] = p.fx[i], out.fy[k] = p.fy[i], out.fz[k] = p.fz[i];
        out.tx[k] = p.tx[i], out.ty[k] = p.ty[i], out.tz[k] = p.tz[i];
        out.radius[k] = p.radius[i], out.mass[k] = p.mass[i], out.inertia[k] = p.inertia[i];
      }
    }
  std::vector<ContactHistoryEntry> h;
  for (int b = 0; b < ny; ++b)
    for (int a = 0; a < nx; ++a) {
      const auto copy_of = [&](int ca, int cb) {
        return static_cast<std::int64_t>(((ca % nx + nx) % nx) + nx * ((cb % ny + ny) % ny)) *
               static_cast<std::int64_t>(n);
      };
      for (const ContactHistoryEntry& e : s.history) {
        if (e.j <= -3) continue;  // a bumpy wall's sphere: its lattice is not tiled (header)
        ContactHistoryEntry m = e;
        m.i = copy_of(a, b) + e.i;
        if (e.j >= 0) {
          const auto i = static_cast<std::size_t>(e.i), j = static_cast<std::size_t>(e.j);
          // The image of j that touches i sits kx periods away in the source box.
          const int kx = static_cast<int>(-std::round((p.x[j] - p.x[i]) / src.lx));
          const int ky = static_cast<int>(-std::round((p.y[j] - p.y[i]) / src.ly));
          m.j = copy_of(a + kx, b + ky) + e.j;
          if (m.j < m.i) {
            std::swap(m.i, m.j);
            for (double& c : m.xi) c = -c;
          }
        }
        h.push_back(m);
      }
    }
  // Sorted as a checkpoint stores them (by i, then j), so equal inputs give equal lists.
  std::sort(h.begin(), h.end(), [](const ContactHistoryEntry& u, const ContactHistoryEntry& v) {
    return u.i != v.i ? u.i < v.i : u.j < v.j;
  });
  s.particles = std::move(out);
  s.history = std::move(h);
}

std::vector<std::size_t> thinning_order(std::size_t n, std::uint64_t seed) {
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::mt19937_64 rng = stream(seed, thin_tag);
  // Fisher-Yates from the top, with uniform01 (the same numbers with every library).
  for (std::size_t k = n; k > 1; --k) {
    auto j = static_cast<std::size_t>(uniform01(rng) * static_cast<double>(k));
    if (j >= k) j = k - 1;
    std::swap(order[k - 1], order[j]);
  }
  return order;
}

std::size_t thin(StateWithSprings& s, const Box& box, double target, std::uint64_t seed) {
  const Particles& p = s.particles;
  const std::size_t n = p.size();
  const double v_box = box.lx * box.ly * box.lz;
  const double phi0 = solid_fraction(p, box);
  if (!(target <= phi0)) {
    throw InputError("particles.initial.phi = " + num(target) +
                         " is above the solid fraction of the state it thins, " + num(phi0) +
                         "; valid: 0 < particles.initial.phi <= " + num(phi0) +
                         " (thinning only removes particles)",
                     "particles.initial.phi");
  }
  const std::vector<std::size_t> order = thinning_order(n, seed);
  // phi after removing the first m of the order decreases with m: stop at the first m whose
  // next removal would not bring phi nearer the target (a tie goes to the lower phi).
  double remaining = phi0 * v_box;
  std::size_t m = 0;
  while (m < n) {
    const double now = remaining / v_box;
    const double next = (remaining - volume(p.radius[order[m]])) / v_box;
    if (std::abs(next - target) > std::abs(now - target)) break;
    remaining -= volume(p.radius[order[m]]);
    ++m;
  }
  if (m == n) {
    throw InputError("particles.initial.phi = " + num(target) +
                         " would remove every particle; valid: a target of at least about one "
                         "particle's share, " +
                         num(volume(p.radius[order[n - 1]]) / v_box),
                     "particles.initial.phi");
  }
  std::vector<char> removed(n, 0);
  for (std::size_t k = 0; k < m; ++k) removed[order[k]] = 1;
  std::vector<std::size_t> keep;
  keep.reserve(n - m);
  for (std::size_t i = 0; i < n; ++i)
    if (!removed[i]) keep.push_back(i);
  keep_only(s, keep);
  return m;
}

void perturb(Particles& p, double scale, std::uint64_t seed) {
  const std::size_t n = p.size();
  if (n == 0 || scale == 0.0) return;
  std::mt19937_64 rng = stream(seed, perturb_tag);
  std::vector<double> dv(3 * n);
  double mom[3] = {0.0, 0.0, 0.0}, mass = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      dv[3 * i + c] = scale * (2.0 * uniform01(rng) - 1.0);
      mom[c] += p.mass[i] * dv[3 * i + c];
    }
    mass += p.mass[i];
  }
  for (std::size_t i = 0; i < n; ++i) {
    p.vx[i] += dv[3 * i] - mom[0] / mass;
    p.vy[i] += dv[3 * i + 1] - mom[1] / mass;
    p.vz[i] += dv[3 * i + 2] - mom[2] / mass;
  }
}

std::string describe_initial(const InitialOrigin& o) {
  std::string out = "initial state:      " + o.file + " (" +
                    (o.kind == "run"          ? "run file, last snapshot"
                     : o.kind == "checkpoint" ? "checkpoint"
                                              : "particles CSV") +
                    ")\n  sha256:           " + o.sha256 + "\n";
  char buf[256];
  for (std::size_t k = 0; k < o.steps.size(); ++k) {
    const InitialStep& s = o.steps[k];
    if (k == 0) {
      std::snprintf(buf, sizeof buf,
                    "  source:           t = %s, N = %zu, phi = %.6f, box %g x %g x %g m%s\n",
                    o.t ? (num(*o.t) + " s").c_str() : "unknown (a CSV holds no time)", s.n, s.phi,
                    o.box.lx, o.box.ly, o.box.lz,
                    o.kind == "csv" ? " (the run's box / replicate)" : "");
    } else {
      std::snprintf(buf, sizeof buf, "  %zu. %-20s N = %zu, phi = %.6f\n", k,
                    (s.what + ":").c_str(), s.n, s.phi);
    }
    out += buf;
  }
  if (o.kind == "checkpoint") {
    std::snprintf(buf, sizeof buf, "  springs:          %zu of the checkpoint's %zu kept\n",
                  o.springs_kept, o.springs_source);
  } else {
    std::snprintf(buf, sizeof buf, "  springs:          none in a %s; they start at zero\n",
                  o.kind == "run" ? "run file's snapshot" : "CSV");
  }
  return out + buf;
}

}  // namespace chutewave
