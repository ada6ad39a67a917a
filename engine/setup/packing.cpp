// Random packing (docs/design.md §2): draw diameters, place by random sequential addition at a
// loose size, then grow the radii to full size while FIRE removes the overlaps. All on one thread
// in a fixed order, so a seed gives the same packing bit for bit.
#include "setup/packing.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "common/errors.hpp"
#include "config/load.hpp"
#include "neighbor/cell_grid.hpp"
#include "walls/walls.hpp"

namespace chutewave {

namespace {

// Random sequential addition is fast up to this solid fraction of the space between the walls.
constexpr double rsa_phi = 0.2;
// Overlap allowed while the radii grow (fraction of the nominal d): growing against 1 % overlaps
// is a fast compression.
constexpr double grow_tolerance = 1.0e-2;
// At full size the overlaps are relaxed to 1e-4 d, whose elastic energy, 0.4 kn delta^{5/2},
// is below what the release velocities carry (1e-11 J against 5e-10 J at 0.01 m/s). Close to
// jamming that relaxation is slow: after full_size_patience iterations at full size the
// packing is accepted once they are within 1e-3 d (design bound); it is jammed if they are not
// after full_size_iterations, or if they shrink by less than 10 % over a window.
constexpr double final_tolerance = 1.0e-4;
constexpr double accept_tolerance = 1.0e-3;
constexpr std::uint64_t full_size_patience = 10000;
constexpr std::uint64_t full_size_iterations = 50000;
constexpr double full_size_decay = 0.9;
// Below full size the packing is jammed when, over a window of FIRE iterations, the radius
// scale grows by less than stall_growth or by less than a quarter of what is left to grow
// (a packing creeping against 1 % overlaps is jammed, not slow).
constexpr std::uint64_t window = 5000;
constexpr double stall_growth = 2.0e-5;

std::string num(double v, int digits = 6) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

inline double min_image(double d, double len) {
  if (d > 0.5 * len) return d - len;
  if (d < -0.5 * len) return d + len;
  return d;
}

inline double wrap(double x, double len) {
  x -= len * std::floor(x / len);
  return x >= len ? x - len : x;  // floor() can leave x == len after rounding
}

// Every cell grid here has at least three cells across x and y (min_xy = 3), so the 27
// neighbours of a cell are distinct and the minimum image is the only image within one cell.

// Fixed spheres the particles must not overlap: the wall spheres of bumpy walls.
struct Obstacles {
  std::vector<double> x, y, z, r;
  double r_max = 0.0;
};

// The spheres of bumpy wall `side`: the layer the engine's walls use (walls/bumpy_wall.hpp), in
// the order of their ids. A flat wall adds none.
void add_wall_spheres(Obstacles& o, const Config& c, int side) {
  const WallParams w = wall_params(c, side);
  if (w.geometry != WallGeometry::bumpy) return;
  const BumpyLattice lat = make_bumpy_lattice(c.box, w.bumpy);
  const double z_w = side == 0 ? 0.0 : c.box.lz;
  o.r_max = std::max(o.r_max, lat.radius);
  for (int id = 0; id < lat.spheres(); ++id) {
    const auto s = lat.sphere(id);
    o.x.push_back(s[0]);
    o.y.push_back(s[1]);
    o.z.push_back(z_w);
    o.r.push_back(s[2]);
  }
}

// Soft-sphere relaxation with growing radii: energy (1/2) sum delta^2 over overlapping pairs
// (particle-particle and particle-wall sphere), all masses one (only the minimum matters, not
// the dynamics). Wall planes are hard constraints (projection).
class Relaxer {
 public:
  Relaxer(std::vector<double>& x, std::vector<double>& y, std::vector<double>& z,
          const std::vector<double>& r, const Obstacles& obstacles, double lx, double ly,
          double z_lo, double z_hi, double d)
      : x_(x),
        y_(y),
        z_(z),
        r_(r),
        ob_(obstacles),
        lx_(lx),
        ly_(ly),
        zlo_(z_lo),
        zhi_(z_hi),
        d_(d) {
    n_ = r.size();
    r_max_ = *std::max_element(r.begin(), r.end());
    r_min_ = *std::min_element(r.begin(), r.end());
    for (auto* v : {&vx_, &vy_, &vz_, &fx_, &fy_, &fz_}) v->assign(n_, 0.0);
  }

  struct Result {
    bool reached = false;
    double scale_ok = 0.0;  // largest radius scale certainly reachable without overlap
    double scale = 0.0;     // radius scale at the end
    double overlap = 0.0;   // largest overlap left at the end, m
    std::uint64_t iterations = 0;
  };

  Result run(double scale) {
    s_ = scale;
    Result res;
    res.scale_ok = 0.0;
    build();
    forces();
    // FIRE 2.0 constants (Guenole et al., Comput. Mater. Sci. 175, 109584, 2020), time in
    // units of sqrt(m/k) with m = k = 1.
    const double dt_max = 0.3, dt_min = 0.002, f_inc = 1.1, f_dec = 0.5, a0 = 0.1, f_a = 0.99;
    const int n_delay = 5;
    double dt = 0.05, alpha = a0;
    int n_pos = 0;
    double s_window = s_, worst_window = 0.0;
    std::uint64_t full_since = 0;
    for (std::uint64_t it = 0;; ++it) {
      const double worst = std::max(max_pair_, max_obstacle_);
      // Shrinking every radius by max(pair overlap / 2, wall sphere overlap) would remove every
      // overlap: a scale certainly reachable, the honest "phi reached" when the packing jams.
      res.scale_ok = std::max(res.scale_ok, s_ - std::max(0.5 * max_pair_, max_obstacle_) / r_min_);
      const bool patience_over = s_ >= 1.0 && it - full_since >= full_size_patience;
      if (s_ >= 1.0 &&
          (worst <= final_tolerance * d_ || (patience_over && worst <= accept_tolerance * d_))) {
        res.reached = true;
        res.scale_ok = 1.0;
        res.iterations = it;
        return res;
      }
      if (worst <= grow_tolerance * d_) {
        if (s_ < 1.0) {
          // Touching pairs overlap by at most ds (r_i + r_j) after the step: keep that within
          // the growth tolerance, less what is already there.
          const double ds = (grow_tolerance * d_ - worst) / (2.0 * r_max_);
          s_ = std::min(1.0, s_ + ds);
          if (s_ >= 1.0) full_since = it;
        }
      }
      const bool boundary = it > 0 && it % window == 0;
      const bool stalled =
          boundary && s_ < 1.0 && s_ - s_window < std::max(stall_growth, 0.25 * (1.0 - s_));
      const bool stuck = boundary && s_ >= 1.0 && it - full_since >= window &&
                         worst > full_size_decay * worst_window;
      if (stalled || stuck || (s_ >= 1.0 && it - full_since > full_size_iterations)) {
        res.iterations = it;
        res.scale = s_;
        res.overlap = worst;
        return res;
      }
      if (it % window == 0) {
        s_window = s_;
        worst_window = worst;
      }
      if (trace_ && it % 2000 == 0) {
        std::fprintf(stderr, "packing: iteration %llu scale %.6f max overlap %.3g d\n",
                     static_cast<unsigned long long>(it), s_, worst / d_);
      }
      // FIRE step with semi-implicit Euler.
      double p = 0.0, vv = 0.0, ff = 0.0;
      for (std::size_t i = 0; i < n_; ++i) {
        p += fx_[i] * vx_[i] + fy_[i] * vy_[i] + fz_[i] * vz_[i];
      }
      if (p > 0.0) {
        if (++n_pos > n_delay) {
          dt = std::min(dt * f_inc, dt_max);
          alpha *= f_a;
        }
      } else {
        n_pos = 0;
        dt = std::max(dt * f_dec, dt_min);
        alpha = a0;
        for (std::size_t i = 0; i < n_; ++i) {
          // Step back half a step, as FIRE 2.0 does, before stopping.
          x_[i] -= 0.5 * dt * vx_[i];
          y_[i] -= 0.5 * dt * vy_[i];
          z_[i] -= 0.5 * dt * vz_[i];
          vx_[i] = vy_[i] = vz_[i] = 0.0;
        }
      }
      for (std::size_t i = 0; i < n_; ++i) {
        vx_[i] += dt * fx_[i];
        vy_[i] += dt * fy_[i];
        vz_[i] += dt * fz_[i];
        vv += vx_[i] * vx_[i] + vy_[i] * vy_[i] + vz_[i] * vz_[i];
        ff += fx_[i] * fx_[i] + fy_[i] * fy_[i] + fz_[i] * fz_[i];
      }
      const double mix = ff > 0.0 ? alpha * std::sqrt(vv / ff) : 0.0;
      double disp2 = 0.0;
      for (std::size_t i = 0; i < n_; ++i) {
        vx_[i] = (1.0 - alpha) * vx_[i] + mix * fx_[i];
        vy_[i] = (1.0 - alpha) * vy_[i] + mix * fy_[i];
        vz_[i] = (1.0 - alpha) * vz_[i] + mix * fz_[i];
        x_[i] += dt * vx_[i];
        y_[i] += dt * vy_[i];
        z_[i] += dt * vz_[i];
        // Hard walls: project the centre back between them and stop its motion into the wall.
        const double lo = zlo_ + s_ * r_[i], hi = zhi_ - s_ * r_[i];
        if (z_[i] < lo) {
          z_[i] = lo;
          vz_[i] = std::max(vz_[i], 0.0);
        } else if (z_[i] > hi) {
          z_[i] = hi;
          vz_[i] = std::min(vz_[i], 0.0);
        }
        const double ddx = x_[i] - x0_[i], ddy = y_[i] - y0_[i], ddz = z_[i] - z0_[i];
        disp2 = std::max(disp2, ddx * ddx + ddy * ddy + ddz * ddz);
      }
      // Verlet list valid while no unlisted pair can have come into contact:
      // two displacements plus the growth of two radii stay within the skin.
      if (2.0 * std::sqrt(disp2) + 2.0 * r_max_ * (s_ - s_build_) >= skin_) build();
      forces();
    }
  }

  double scale() const { return s_; }

 private:
  void build() {
    for (std::size_t i = 0; i < n_; ++i) {
      x_[i] = wrap(x_[i], lx_);
      y_[i] = wrap(y_[i], ly_);
    }
    x0_ = x_;
    y0_ = y_;
    z0_ = z_;
    s_build_ = s_;
    // Skin: a fifth of d, less where the box is so small that three cells must still fit.
    const double reach = s_ * r_max_ + std::max(s_ * r_max_, ob_.r_max);
    skin_ = std::min({0.2 * d_, lx_ / 3.0 - reach, ly_ / 3.0 - reach});
    skin_ = std::max(skin_, 1e-3 * d_);
    CellGrid g(lx_, ly_, zlo_, zhi_, reach + skin_, 3);
    // Particles first, then the wall spheres (indices n_ and up).
    std::vector<double> ax(x_), ay(y_), az(z_);
    ax.insert(ax.end(), ob_.x.begin(), ob_.x.end());
    ay.insert(ay.end(), ob_.y.begin(), ob_.y.end());
    az.insert(az.end(), ob_.z.begin(), ob_.z.end());
    g.fill(ax.data(), ay.data(), az.data(), ax.size());
    first_.assign(n_ + 1, 0);
    first_ob_.assign(n_ + 1, 0);
    list_.clear();
    list_ob_.clear();
    for (std::size_t i = 0; i < n_; ++i) {
      first_[i] = list_.size();
      first_ob_[i] = list_ob_.size();
      g.around(g.cx(x_[i]), g.cy(y_[i]), g.cz(z_[i]), [&](int jj) {
        const auto j = static_cast<std::size_t>(jj);
        if (j <= i) return;
        const double dx = min_image(ax[j] - x_[i], lx_), dy = min_image(ay[j] - y_[i], ly_);
        const double dz = az[j] - z_[i];
        const double cut = s_ * r_[i] + (j < n_ ? s_ * r_[j] : ob_.r[j - n_]) + skin_;
        if (dx * dx + dy * dy + dz * dz >= cut * cut) return;
        if (j < n_) {
          list_.push_back(static_cast<int>(j));
        } else {
          list_ob_.push_back(static_cast<int>(j - n_));
        }
      });
      // Neighbours in ascending order: the force sum does not depend on the cell layout.
      std::sort(list_.begin() + static_cast<std::ptrdiff_t>(first_[i]), list_.end());
      std::sort(list_ob_.begin() + static_cast<std::ptrdiff_t>(first_ob_[i]), list_ob_.end());
    }
    first_[n_] = list_.size();
    first_ob_[n_] = list_ob_.size();
  }

  void forces() {
    std::fill(fx_.begin(), fx_.end(), 0.0);
    std::fill(fy_.begin(), fy_.end(), 0.0);
    std::fill(fz_.begin(), fz_.end(), 0.0);
    max_pair_ = 0.0;
    max_obstacle_ = 0.0;
    for (std::size_t i = 0; i < n_; ++i) {
      const double ri = s_ * r_[i];
      for (std::size_t k = first_ob_[i]; k < first_ob_[i + 1]; ++k) {
        const auto j = static_cast<std::size_t>(list_ob_[k]);
        const double dx = min_image(ob_.x[j] - x_[i], lx_), dy = min_image(ob_.y[j] - y_[i], ly_);
        const double dz = ob_.z[j] - z_[i];
        const double sum = ri + ob_.r[j];
        const double d2 = dx * dx + dy * dy + dz * dz;
        if (d2 >= sum * sum) continue;
        const double dist = std::sqrt(d2);
        const double delta = sum - dist;
        max_obstacle_ = std::max(max_obstacle_, delta);
        const double f = dist > 0.0 ? delta / dist : 0.0;
        fx_[i] -= f * dx;
        fy_[i] -= f * dy;
        fz_[i] -= f * dz;
      }
      for (std::size_t k = first_[i]; k < first_[i + 1]; ++k) {
        const auto j = static_cast<std::size_t>(list_[k]);
        const double dx = min_image(x_[j] - x_[i], lx_), dy = min_image(y_[j] - y_[i], ly_);
        const double dz = z_[j] - z_[i];
        const double sum = ri + s_ * r_[j];
        const double d2 = dx * dx + dy * dy + dz * dz;
        if (d2 >= sum * sum) continue;
        const double dist = std::sqrt(d2);
        const double delta = sum - dist;
        max_pair_ = std::max(max_pair_, delta);
        // Force delta along the line of centres, pushing i away from j.
        const double f = dist > 0.0 ? delta / dist : 0.0;
        fx_[i] -= f * dx;
        fy_[i] -= f * dy;
        fz_[i] -= f * dz;
        fx_[j] += f * dx;
        fy_[j] += f * dy;
        fz_[j] += f * dz;
      }
    }
    // Projected gradient: a particle held at a wall feels no force into it.
    for (std::size_t i = 0; i < n_; ++i) {
      const double ri = s_ * r_[i];
      if (z_[i] <= zlo_ + ri && fz_[i] < 0.0) fz_[i] = 0.0;
      if (z_[i] >= zhi_ - ri && fz_[i] > 0.0) fz_[i] = 0.0;
    }
  }

  std::vector<double>& x_;
  std::vector<double>& y_;
  std::vector<double>& z_;
  const std::vector<double>& r_;
  const Obstacles& ob_;
  double lx_, ly_, zlo_, zhi_, d_;
  std::size_t n_ = 0;
  // CHUTEWAVE_PACKING_TRACE=1 prints the progress of the relaxation (for tuning).
  bool trace_ = std::getenv("CHUTEWAVE_PACKING_TRACE") != nullptr;
  double r_max_ = 0.0, r_min_ = 0.0, s_ = 1.0, s_build_ = 1.0, skin_ = 0.0;
  double max_pair_ = 0.0, max_obstacle_ = 0.0;
  std::vector<double> vx_, vy_, vz_, fx_, fy_, fz_, x0_, y0_, z0_;
  std::vector<std::size_t> first_;
  std::vector<int> list_;
  std::vector<std::size_t> first_ob_;  // wall spheres near each particle
  std::vector<int> list_ob_;
};

// Random sequential addition at radii scale*r: each particle tries random spots until one is
// free of overlaps; a particle that finds none within the attempts is put at its last spot
// (the relaxation removes that overlap).
void place_rsa(std::vector<double>& x, std::vector<double>& y, std::vector<double>& z,
               const std::vector<double>& r, double scale, double lx, double ly, double z_lo,
               double z_hi, std::mt19937_64& rng) {
  const std::size_t n = r.size();
  const double r_max = *std::max_element(r.begin(), r.end());
  CellGrid g(lx, ly, z_lo, z_hi, std::min({2.0 * scale * r_max, lx / 3.0, ly / 3.0}), 3);
  // Incremental cell lists: a vector per cell, filled as particles are placed.
  std::vector<std::vector<int>> cell(static_cast<std::size_t>(g.cells()));
  const int reach_x = static_cast<int>(std::ceil(2.0 * scale * r_max / g.wx));
  const int reach_y = static_cast<int>(std::ceil(2.0 * scale * r_max / g.wy));
  const int reach_z = static_cast<int>(std::ceil(2.0 * scale * r_max / g.wz));
  for (std::size_t i = 0; i < n; ++i) {
    const double ri = scale * r[i];
    for (int attempt = 0; attempt < 1000; ++attempt) {
      x[i] = lx * uniform01(rng);
      y[i] = ly * uniform01(rng);
      z[i] = z_lo + ri + (z_hi - z_lo - 2.0 * ri) * uniform01(rng);
      bool free = true;
      const int ix = g.cx(x[i]), iy = g.cy(y[i]), iz = g.cz(z[i]);
      for (int dz = -reach_z; dz <= reach_z && free; ++dz) {
        const int kz = iz + dz;
        if (kz < 0 || kz >= g.nz) continue;
        for (int dy = -reach_y; dy <= reach_y && free; ++dy) {
          const int ky = ((iy + dy) % g.ny + g.ny) % g.ny;
          for (int dx = -reach_x; dx <= reach_x && free; ++dx) {
            const int kx = ((ix + dx) % g.nx + g.nx) % g.nx;
            for (int j : cell[static_cast<std::size_t>(g.index(kx, ky, kz))]) {
              const auto jj = static_cast<std::size_t>(j);
              const double ddx = min_image(x[jj] - x[i], lx), ddy = min_image(y[jj] - y[i], ly);
              const double ddz = z[jj] - z[i];
              const double sum = ri + scale * r[jj];
              if (ddx * ddx + ddy * ddy + ddz * ddz < sum * sum) {
                free = false;
                break;
              }
            }
          }
        }
      }
      if (free) break;
    }
    cell[static_cast<std::size_t>(g.index(g.cx(x[i]), g.cy(y[i]), g.cz(z[i])))].push_back(
        static_cast<int>(i));
  }
}

}  // namespace

Packing make_packing(const Config& c) {
  validate(c);
  if (!c.particles.phi) {
    throw InputError("particles.phi is missing; a random packing needs a target solid fraction",
                     "particles.phi");
  }
  const double phi = *c.particles.phi;
  const double d = c.particles.diameter, p = c.particles.polydispersity;
  const double lx = c.box.lx, ly = c.box.ly, lz = c.box.lz;
  const double volume = lx * ly * lz;
  std::mt19937_64 rng(c.seed);

  // 1. Diameters until the total volume reaches phi V.
  std::vector<double> r;
  double solid = 0.0;
  while (solid < phi * volume) {
    const double di = d * (1.0 + p * (2.0 * uniform01(rng) - 1.0));
    r.push_back(0.5 * di);
    solid += std::numbers::pi / 6.0 * di * di * di;
  }
  const std::size_t n = r.size();
  Packing out;
  out.phi_actual = solid / volume;

  // 2. Positions between the walls (see packing.hpp for what that means).
  const double z_lo = wall_clearance(wall_params(c, 0));
  const double z_hi = lz - wall_clearance(wall_params(c, 1));
  const double phi_between = solid / (lx * ly * (z_hi - z_lo));
  const double scale0 = phi_between <= rsa_phi ? 1.0 : std::cbrt(rsa_phi / phi_between);
  std::vector<double> x(n), y(n), z(n);
  place_rsa(x, y, z, r, scale0, lx, ly, z_lo, z_hi, rng);
  // Number the particles cell by cell (neighbours close in memory: the relaxation's pair loop
  // runs several times faster); the order is a function of the positions, so still of the seed.
  {
    CellGrid g(lx, ly, 0.0, lz, 2.0 * d, 3);
    g.fill(x.data(), y.data(), z.data(), n);
    std::vector<double> xs(n), ys(n), zs(n), rs(n);
    for (std::size_t k = 0; k < n; ++k) {
      const auto i = static_cast<std::size_t>(g.items[k]);
      xs[k] = x[i];
      ys[k] = y[i];
      zs[k] = z[i];
      rs[k] = r[i];
    }
    x.swap(xs);
    y.swap(ys);
    z.swap(zs);
    r.swap(rs);
  }
  // The relaxation lets particles settle into the hollows of a bumpy wall: hard planes at
  // z = 0 and lz, the wall spheres as fixed obstacles.
  Obstacles wall_spheres;
  add_wall_spheres(wall_spheres, c, 0);
  add_wall_spheres(wall_spheres, c, 1);
  Relaxer relax(x, y, z, r, wall_spheres, lx, ly, 0.0, lz, d);
  const Relaxer::Result res = relax.run(scale0);
  if (!res.reached) {
    // Where it jammed (with the overlaps left there), and what is certainly free of overlap.
    const double jammed = std::pow(res.scale, 3) * out.phi_actual;
    const double safe = std::pow(std::max(res.scale_ok, 0.0), 3) * out.phi_actual;
    std::string bumpy_note;
    double fill_all = 0.0;
    int bumpy = 0;
    for (int side = 0; side < 2; ++side) {
      const WallParams w = wall_params(c, side);
      if (w.geometry != WallGeometry::bumpy) continue;
      // The halves of a bumpy wall's spheres inside the box, (2/3) pi R^3 per lattice cell
      // ax ay, take the place of particles: a random packing meshes with them as with more
      // particles, so the particles' share of the box drops by that volume.
      const BumpyLattice lat = make_bumpy_lattice(c.box, w.bumpy);
      double fill = 0.0;
      for (int id = 0; id < lat.spheres(); ++id)
        fill += 2.0 / 3.0 * std::numbers::pi * std::pow(lat.sphere(id)[2], 3) / (lx * ly);
      bumpy_note += std::string("; the half spheres of the ") + (side == 0 ? "lo" : "hi") +
                    " wall fill " + num(1e3 * fill, 3) + " mm of the " + num(1e3 * lz, 4) +
                    " mm between the walls";
      fill_all += fill;
      ++bumpy;
    }
    if (bumpy > 0) bumpy_note += ", " + num(100.0 * fill_all / lz, 2) + " % of the box in all";
    throw InputError(
        "particles.phi = " + num(phi) + " cannot be reached: the random packing of " +
            std::to_string(n) + " particles jammed at phi = " + num(jammed, 4) +
            " with overlaps up to " + num(100.0 * res.overlap / d, 2) +
            " % of d left (walls lo = " + wall_label(c, 0) + ", hi = " + wall_label(c, 1) +
            ", box " + num(lx) + " x " + num(ly) + " x " + num(lz) + " m" + bumpy_note +
            "); valid: a lower particles.phi (without any overlap this packing held phi = " +
            num(safe, 3) + ")",
        "particles.phi");
  }
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = wrap(x[i], lx);
    y[i] = wrap(y[i], ly);
  }

  // 3. State: release velocities without net momentum, no spin.
  Particles& pt = out.particles;
  pt.resize(n);
  const double rho = c.particles.density, v = c.particles.release_speed;
  double mass_sum = 0.0, px = 0.0, py = 0.0, pz = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    pt.x[i] = x[i];
    pt.y[i] = y[i];
    pt.z[i] = z[i];
    pt.radius[i] = r[i];
    pt.mass[i] = rho * 4.0 / 3.0 * std::numbers::pi * r[i] * r[i] * r[i];
    pt.inertia[i] = 0.4 * pt.mass[i] * r[i] * r[i];
    pt.vx[i] = v * (2.0 * uniform01(rng) - 1.0);
    pt.vy[i] = v * (2.0 * uniform01(rng) - 1.0);
    pt.vz[i] = v * (2.0 * uniform01(rng) - 1.0);
    mass_sum += pt.mass[i];
    px += pt.mass[i] * pt.vx[i];
    py += pt.mass[i] * pt.vy[i];
    pz += pt.mass[i] * pt.vz[i];
  }
  for (std::size_t i = 0; i < n; ++i) {
    pt.vx[i] -= px / mass_sum;
    pt.vy[i] -= py / mass_sum;
    pt.vz[i] -= pz / mass_sum;
  }
  return out;
}

OverlapReport measure_overlaps(const Particles& pt, const Config& c) {
  OverlapReport rep;
  const std::size_t n = pt.size();
  if (n == 0) return rep;
  const double lx = c.box.lx, ly = c.box.ly, lz = c.box.lz;
  Obstacles ob;
  add_wall_spheres(ob, c, 0);
  add_wall_spheres(ob, c, 1);
  // Particles first, wall spheres after (index n and up), all wrapped into the box.
  std::vector<double> x(n + ob.x.size()), y(n + ob.x.size()), z(pt.z);
  std::vector<double> r(pt.radius);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = wrap(pt.x[i], lx);
    y[i] = wrap(pt.y[i], ly);
  }
  for (std::size_t k = 0; k < ob.x.size(); ++k) {
    x[n + k] = wrap(ob.x[k], lx);
    y[n + k] = wrap(ob.y[k], ly);
    z.push_back(ob.z[k]);
    r.push_back(ob.r[k]);
  }
  const double r_max = *std::max_element(r.begin(), r.end());
  CellGrid g(lx, ly, 0.0, lz, std::min({2.0 * r_max, lx / 3.0, ly / 3.0}), 3);
  // A cell narrower than 2 r_max (tiny boxes, or file particles larger than expected) would
  // miss pairs; those cases fall back to all pairs.
  const bool grid_ok =
      g.wx >= 2.0 * r_max && g.wy >= 2.0 * r_max && (g.nz == 1 || g.wz >= 2.0 * r_max);
  g.fill(x.data(), y.data(), z.data(), x.size());
  const auto pair = [&](std::size_t i, std::size_t j) {
    const double dx = min_image(x[j] - x[i], lx), dy = min_image(y[j] - y[i], ly);
    const double dz = z[j] - z[i];
    const double sum = r[i] + r[j];
    const double d2 = dx * dx + dy * dy + dz * dz;
    if (d2 >= sum * sum) return;
    if (j < n) {
      rep.max_pair = std::max(rep.max_pair, sum - std::sqrt(d2));
      ++rep.pairs_in_contact;
    } else {
      rep.max_wall = std::max(rep.max_wall, sum - std::sqrt(d2));
    }
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (grid_ok) {
      g.around(g.cx(x[i]), g.cy(y[i]), g.cz(z[i]), [&](int j) {
        if (static_cast<std::size_t>(j) > i) pair(i, static_cast<std::size_t>(j));
      });
    } else {
      for (std::size_t j = i + 1; j < x.size(); ++j) pair(i, j);
    }
    rep.max_wall = std::max({rep.max_wall, r[i] - z[i], z[i] - (lz - r[i])});
  }
  return rep;
}

}  // namespace chutewave
