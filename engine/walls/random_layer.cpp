#include "walls/random_layer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <sstream>
#include <utility>

#include "common/errors.hpp"

namespace chutewave {

namespace {

// Top 53 bits: the same numbers with any standard library (as setup/packing.hpp).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Radii start at this fraction of full size (area fraction 0.36 of the target) and grow by
// grow_step (fast_grow_step far from jamming) whenever FIRE has brought the overlaps below
// relax_tolerance of d_w: a slow compression, which packs more densely than one quench from random
// positions. It goes on to overshoot times full size; shrinking the relaxed layer back to full size
// then opens a gap of at least (overshoot - 1) d_w (1 - p) - relax_tolerance d_w > 0 at every
// contact, so the accepted layer has no overlap at all and its neighbours nearly touch.
constexpr double start_scale = 0.6;
constexpr double grow_step = 1.005;
constexpr double fast_grow_step = 1.02;  // while a stage relaxes within fast_stage iterations
constexpr int fast_stage = 60;
constexpr double overshoot = 1.001;
constexpr double relax_tolerance = 1.0e-3;
constexpr int stage_iterations = 20000;  // FIRE iterations per growth stage at most
constexpr int attempts = 8;              // fresh random positions after a jam

double wrap(double v, double len) {
  v = std::fmod(v, len);
  if (v < 0.0) v += len;
  return v >= len ? 0.0 : v;
}

// Soft-disk relaxation of N disks in a periodic box: energy (1/2) sum delta^2 over
// overlapping pairs, unit masses, minimised by FIRE (Bitzek et al., PRL 97, 170201, 2006).
class Relaxer {
 public:
  Relaxer(double lx, double ly, std::vector<double>& x, std::vector<double>& y,
          const std::vector<double>& r)
      : lx_(lx), ly_(ly), x_(x), y_(y), r0_(r), n_(x.size()) {
    r_max_ = *std::max_element(r.begin(), r.end());
    vx_.assign(n_, 0.0);
    vy_.assign(n_, 0.0);
    fx_.assign(n_, 0.0);
    fy_.assign(n_, 0.0);
  }

  // Relaxes at radius scale s until the largest overlap is below tol (m) or `max_it`
  // iterations; returns the largest overlap left and counts the iterations in `used`.
  double relax(double s, double tol, int max_it, int& used) {
    double dt = 0.1, alpha = 0.1;
    int positive = 0;
    std::fill(vx_.begin(), vx_.end(), 0.0);
    std::fill(vy_.begin(), vy_.end(), 0.0);
    double worst = forces(s);
    for (used = 0; used < max_it && worst >= tol; ++used) {
      double p = 0.0, vv = 0.0, ff = 0.0;
      for (std::size_t i = 0; i < n_; ++i) {
        p += fx_[i] * vx_[i] + fy_[i] * vy_[i];
        vv += vx_[i] * vx_[i] + vy_[i] * vy_[i];
        ff += fx_[i] * fx_[i] + fy_[i] * fy_[i];
      }
      if (p > 0.0) {
        const double mix = ff > 0.0 ? alpha * std::sqrt(vv / ff) : 0.0;
        for (std::size_t i = 0; i < n_; ++i) {
          vx_[i] = (1.0 - alpha) * vx_[i] + mix * fx_[i];
          vy_[i] = (1.0 - alpha) * vy_[i] + mix * fy_[i];
        }
        if (++positive > 5) {
          dt = std::min(1.1 * dt, 1.0);
          alpha *= 0.99;
        }
      } else {
        std::fill(vx_.begin(), vx_.end(), 0.0);
        std::fill(vy_.begin(), vy_.end(), 0.0);
        dt *= 0.5;
        alpha = 0.1;
        positive = 0;
      }
      for (std::size_t i = 0; i < n_; ++i) {
        vx_[i] += dt * fx_[i];
        vy_[i] += dt * fy_[i];
        x_[i] = wrap(x_[i] + dt * vx_[i], lx_);
        y_[i] = wrap(y_[i] + dt * vy_[i], ly_);
      }
      worst = forces(s);
    }
    return worst;
  }

 private:
  // Forces -dE/dx of the soft overlaps at radius scale s; returns the largest overlap.
  double forces(double s) {
    if (s != list_scale_ || moved_too_far()) build_pairs(s);
    std::fill(fx_.begin(), fx_.end(), 0.0);
    std::fill(fy_.begin(), fy_.end(), 0.0);
    double worst = 0.0;
    for (const auto& [i, u] : pairs_) {
      double dx = x_[u] - x_[i], dy = y_[u] - y_[i];
      dx -= lx_ * std::round(dx / lx_);
      dy -= ly_ * std::round(dy / ly_);
      const double rr = s * (r0_[i] + r0_[u]);
      const double d2 = dx * dx + dy * dy;
      if (d2 >= rr * rr) continue;
      const double dist = std::sqrt(d2);
      const double delta = rr - dist;
      worst = std::max(worst, delta);
      // Coincident centres (measure zero): push along x.
      const double nx = dist > 0.0 ? dx / dist : 1.0, ny = dist > 0.0 ? dy / dist : 0.0;
      fx_[i] -= delta * nx;
      fy_[i] -= delta * ny;
      fx_[u] += delta * nx;
      fy_[u] += delta * ny;
    }
    return worst;
  }

  // Has any disk moved more than half the skin since the pair list was built?
  bool moved_too_far() const {
    const double lim = 0.25 * skin_ * skin_;
    for (std::size_t i = 0; i < n_; ++i) {
      double dx = x_[i] - x_built_[i], dy = y_[i] - y_built_[i];
      dx -= lx_ * std::round(dx / lx_);
      dy -= ly_ * std::round(dy / ly_);
      if (dx * dx + dy * dy > lim) return true;
    }
    return false;
  }

  // Verlet list: every pair closer than s (r_i + r_j) + skin (minimum image; the box is at
  // least four diameters across), found through cells, each pair once.
  void build_pairs(double s) {
    list_scale_ = s;
    skin_ = 0.2 * s * r_max_;
    x_built_ = x_;
    y_built_ = y_;
    const double reach = 2.0 * s * r_max_ + skin_;
    CellGrid g(lx_, ly_, 0.0, 0.0, reach);
    g.fill(x_.data(), y_.data(), nullptr, n_);
    pairs_.clear();
    for (std::size_t i = 0; i < n_; ++i) {
      // The 3 x 3 neighbourhood, each distinct cell once (a box 1 or 2 cells wide repeats them),
      // and a cell's disks from the highest index down.
      const int cell = g.cell_of[i], cx = cell % g.nx, cy = cell / g.nx;
      int sx[3], sy[3];
      const int mx = CellGrid::stencil(cx, g.nx, true, sx),
                my = CellGrid::stencil(cy, g.ny, true, sy);
      for (int a = 0; a < my; ++a) {
        for (int b = 0; b < mx; ++b) {
          const auto c = static_cast<std::size_t>(g.index(sx[b], sy[a], 0));
          for (std::size_t k = g.start[c + 1]; k > g.start[c]; --k) {
            const auto u = static_cast<std::size_t>(g.items[k - 1]);
            if (u <= i) continue;
            double dx = x_[u] - x_[i], dy = y_[u] - y_[i];
            dx -= lx_ * std::round(dx / lx_);
            dy -= ly_ * std::round(dy / ly_);
            const double rr = s * (r0_[i] + r0_[u]) + skin_;
            if (dx * dx + dy * dy < rr * rr) pairs_.emplace_back(i, u);
          }
        }
      }
    }
  }

  double lx_, ly_;
  std::vector<double>&x_, &y_;
  const std::vector<double>& r0_;
  std::size_t n_;
  double r_max_ = 0.0;
  std::vector<double> vx_, vy_, fx_, fy_;
  std::vector<std::pair<std::size_t, std::size_t>> pairs_;
  std::vector<double> x_built_, y_built_;
  double list_scale_ = -1.0, skin_ = 0.0;
};

}  // namespace

RandomLayer make_random_layer(double lx, double ly, double d_w, double p, double coverage,
                              std::uint64_t seed, const std::string& key) {
  std::mt19937_64 rng(seed);
  const double target = coverage * lx * ly;
  std::vector<double> r;
  double area = 0.0;
  while (area < target) {
    const double ri = 0.5 * d_w * (1.0 + p * (2.0 * uniform01(rng) - 1.0));
    r.push_back(ri);
    area += std::numbers::pi * ri * ri;
  }
  // The layer's coverage is the nearest to the target that whole spheres give (in a small box
  // one sphere is a per cent of the plane; the last one drawn need not be kept).
  const double last = std::numbers::pi * r.back() * r.back();
  if (r.size() > 2 && area - target > target - (area - last)) r.pop_back();
  const std::size_t n = r.size();
  const double tol = relax_tolerance * d_w;
  std::vector<double> x(n), y(n);
  double jam_scale = 0.0;
  bool packed = false;
  for (int attempt = 0; attempt < attempts && !packed; ++attempt) {
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = lx * uniform01(rng);
      y[i] = ly * uniform01(rng);
    }
    Relaxer relax(lx, ly, x, y, r);
    double s = start_scale;
    int used = 0;
    while (true) {
      // At the last size, tight enough that shrinking opens every contact (see overshoot).
      const double t =
          s < overshoot ? tol : std::min(tol, 0.5 * (overshoot - 1.0) * d_w * (1.0 - p));
      if (relax.relax(s, t, stage_iterations, used) >= t) break;  // jammed at this size
      if (s >= overshoot) {
        packed = true;
        break;
      }
      s = std::min(overshoot, s * (used < fast_stage ? fast_grow_step : grow_step));
    }
    jam_scale = s;
  }
  if (!packed) {
    std::ostringstream m;
    m << key << " = " << coverage << ": a random layer of " << n << " wall spheres jams at about "
      << std::round(1000.0 * coverage * jam_scale * jam_scale) / 1000.0
      << " of the plane in each of " << attempts
      << " attempts; valid: a lower target_coverage, e.g. 0.80";
    throw InputError(m.str(), key);
  }

  // Sort the spheres by lookup cell (fixed order: cell, then index), so that a sphere's id is
  // its place in these arrays.
  RandomLayer L;
  L.lx = lx;
  L.ly = ly;
  L.r_max = *std::max_element(r.begin(), r.end());
  CellGrid g(lx, ly, 0.0, 0.0, 2.0 * L.r_max);
  g.fill(x.data(), y.data(), nullptr, n);
  for (const std::int32_t i : g.items) {
    const auto u = static_cast<std::size_t>(i);
    L.x.push_back(x[u]);
    L.y.push_back(y[u]);
    L.r.push_back(r[u]);
  }
  // Binned again in their new order: the same cells, the items now 0..n-1.
  L.grid = g.geometry();
  L.grid.fill(L.x.data(), L.y.data(), nullptr, n);
  L.min_gap = smallest_gap(L);
  if (!(L.min_gap > 0.0)) {
    // No step and no particle: the layer is built before the run.
    GuardFailure f;
    f.kind = "overlap";
    throw NumericalError("random wall layer (" + key + "): two wall spheres overlap by " +
                             std::to_string(-L.min_gap) + " m after relaxation",
                         f);
  }
  return L;
}

double smallest_gap(const RandomLayer& L) {
  double gap = std::max(L.lx, L.ly);
  for (int i = 0; i < L.spheres(); ++i) {
    const auto u = static_cast<std::size_t>(i);
    for_each_layer_sphere(L, L.x[u], L.y[u], 2.0 * L.r_max, [&](int j, double dx, double dy) {
      if (j == i && dx == 0.0 && dy == 0.0) return;
      gap = std::min(gap, std::hypot(dx, dy) - L.r[u] - L.r[static_cast<std::size_t>(j)]);
    });
  }
  return gap;
}

std::vector<double> nearest_neighbour_distances(const RandomLayer& L) {
  std::vector<double> out;
  for (int i = 0; i < L.spheres(); ++i) {
    const auto u = static_cast<std::size_t>(i);
    double best = std::hypot(L.lx, L.ly);
    // Search a widening neighbourhood until a neighbour is found within it.
    for (double reach = 2.5 * L.r_max;; reach *= 2.0) {
      for_each_layer_sphere(L, L.x[u], L.y[u], reach, [&](int j, double dx, double dy) {
        if (j == i && dx == 0.0 && dy == 0.0) return;
        best = std::min(best, std::hypot(dx, dy));
      });
      if (best < reach || reach > std::max(L.lx, L.ly)) break;
    }
    out.push_back(best);
  }
  return out;
}

}  // namespace chutewave
