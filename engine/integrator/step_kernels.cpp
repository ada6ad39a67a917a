#include "integrator/step_kernels.hpp"

#include <algorithm>
#include <cmath>

#include "contact/contact_law.hpp"

namespace chutewave {

namespace {
// Restrict pointers into the particle arrays: they never alias, and once the compiler knows it
// the loops vectorise.
using Out = double* __restrict;
using In = const double* __restrict;
}  // namespace

// Each: one clone per instruction set (header).
#define CHUTEWAVE_CLONES __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))

CHUTEWAVE_CLONES bool kick_drift(Particles& p, NeighborList& nl, const double* __restrict inv_m,
                                 const double* __restrict inv_i, double h, double dt,
                                 const Box& box, std::size_t b, std::size_t e, const double ref[3],
                                 double sum[3], double lo[3], double hi[3], double* max_dev2) {
  const double lx = box.lx, ly = box.ly, lz = box.lz;
  Out x = p.x.data(), y = p.y.data(), z = p.z.data();
  Out vx = p.vx.data(), vy = p.vy.data(), vz = p.vz.data();
  Out wx = p.wx.data(), wy = p.wy.data(), wz = p.wz.data();
  In fx = p.fx.data(), fy = p.fy.data(), fz = p.fz.data();
  In tx = p.tx.data(), ty = p.ty.data(), tz = p.tz.data();
  Out sx = nl.disp_x.data(), sy = nl.disp_y.data(), sz = nl.disp_z.data();
  double bad = 0.0;  // a count in a double: mixed int/double lanes would not vectorise
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, dev = 0.0;
  double l0 = lo[0], l1 = lo[1], l2 = lo[2], h0 = hi[0], h1 = hi[1], h2 = hi[2];
  const double r0 = ref[0], r1 = ref[1], r2 = ref[2];
#pragma omp simd reduction(+ : bad, s0, s1, s2) reduction(max : dev, h0, h1, h2) \
    reduction(min : l0, l1, l2)
  for (std::size_t i = b; i < e; ++i) {
    const double im = inv_m[i], ii = inv_i[i];
    const double vxn = vx[i] + h * fx[i] * im, vyn = vy[i] + h * fy[i] * im,
                 vzn = vz[i] + h * fz[i] * im;
    const double wxn = wx[i] + h * tx[i] * ii, wyn = wy[i] + h * ty[i] * ii,
                 wzn = wz[i] + h * tz[i] * ii;
    vx[i] = vxn, vy[i] = vyn, vz[i] = vzn;
    wx[i] = wxn, wy[i] = wyn, wz[i] = wzn;
    const double ddx = dt * vxn, ddy = dt * vyn, ddz = dt * vzn;
    double xn = x[i] + ddx, yn = y[i] + ddy;
    // Selects of constants and unconditional adds (x + 0 = x): no branch, so the loop
    // vectorises.
    xn += xn < 0.0 ? lx : 0.0;
    xn -= xn >= lx ? lx : 0.0;
    yn += yn < 0.0 ? ly : 0.0;
    yn -= yn >= ly ? ly : 0.0;
    const double zn = z[i] + ddz;
    x[i] = xn;
    y[i] = yn;
    z[i] = zn;
    const double dsx = sx[i] + ddx, dsy = sy[i] + ddy, dsz = sz[i] + ddz;
    sx[i] = dsx, sy[i] = dsy, sz[i] = dsz;
    s0 += dsx, s1 += dsy, s2 += dsz;
    l0 = std::min(l0, dsx), l1 = std::min(l1, dsy), l2 = std::min(l2, dsz);
    h0 = std::max(h0, dsx), h1 = std::max(h1, dsy), h2 = std::max(h2, dsz);
    const double ex = dsx - r0, ey = dsy - r1, ez = dsz - r2;
    dev = std::max(dev, ex * ex + ey * ey + ez * ez);
    bad += sound(xn, yn, zn, wxn + wyn + wzn, lx, ly, lz) ? 0.0 : 1.0;
  }
  sum[0] = s0, sum[1] = s1, sum[2] = s2;
  lo[0] = l0, lo[1] = l1, lo[2] = l2;
  hi[0] = h0, hi[1] = h1, hi[2] = h2;
  *max_dev2 = dev;
  return bad == 0.0;
}

CHUTEWAVE_CLONES void half_kick(Particles& p, const double* __restrict inv_m,
                                const double* __restrict inv_i, double h, std::size_t b,
                                std::size_t e) {
  In fx = p.fx.data(), fy = p.fy.data(), fz = p.fz.data();
  In tx = p.tx.data(), ty = p.ty.data(), tz = p.tz.data();
  Out vx = p.vx.data(), vy = p.vy.data(), vz = p.vz.data();
  Out wx = p.wx.data(), wy = p.wy.data(), wz = p.wz.data();
#pragma omp simd
  for (std::size_t i = b; i < e; ++i) {
    const double im = inv_m[i], ii = inv_i[i];
    vx[i] += h * fx[i] * im;
    vy[i] += h * fy[i] * im;
    vz[i] += h * fz[i] * im;
    wx[i] += h * tx[i] * ii;
    wy[i] += h * ty[i] * ii;
    wz[i] += h * tz[i] * ii;
  }
}

CHUTEWAVE_CLONES double touching_pair_forces(const PairArrays& a,
                                             const std::int32_t* __restrict hot, std::size_t nh,
                                             double dt, const ContactParams& law) {
  // Locals: loads through `a` inside the loop could alias its stores and would not vectorise.
  In x = a.x, y = a.y, z = a.z, r = a.r, vx = a.vx, vy = a.vy, vz = a.vz;
  In wx = a.wx, wy = a.wy, wz = a.wz;
  const std::int32_t* __restrict owner = a.owner;
  const std::int32_t* __restrict partner = a.partner;
  Out xi_x = a.xi_x, xi_y = a.xi_y, xi_z = a.xi_z;
  // The terms as doubles, 8 a pair, at 32-bit offsets (NeighborList::max_pairs): GCC 12 did not
  // vectorise stores into the struct's members, nor offsets of 64 bits ("not profitable").
  static_assert(sizeof(NeighborList::PairTerms) == 8 * sizeof(double));
  double* __restrict terms = a.terms[0].f;
  const NeighborList::MinimumImage image = a.image;
  const ContactParams p = law;
  // One pair, in a function of its own: OpenMP privatises the aggregates (Vec3) declared in a
  // simd loop's body into per-lane arrays the vectoriser cannot handle; inlined later, the
  // function's locals are plain registers.
  const auto pair = [&](std::size_t k) __attribute__((always_inline)) {
    const auto q = static_cast<std::size_t>(hot[k]);
    const auto i = static_cast<std::size_t>(owner[q]);
    const auto j = static_cast<std::size_t>(partner[q]);
    const double dx = image.dx(x[j] - x[i]), dy = image.dy(y[j] - y[i]), dz = z[j] - z[i];
    const double ri = r[i], rj = r[j];
    const double dist = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double delta = (ri + rj) - dist;
    const double inv = 1.0 / dist;
    const Vec3 nrm{dx * inv, dy * inv, dz * inv};
    const Vec3 w{ri * wx[i] + rj * wx[j], ri * wy[i] + rj * wy[j], ri * wz[i] + rj * wz[j]};
    const Vec3 v = Vec3{vx[i], vy[i], vz[i]} - Vec3{vx[j], vy[j], vz[j]} + cross(w, nrm);
    Vec3 sp{xi_x[q], xi_y[q], xi_z[q]};
    const ContactForce c = contact_force(delta, nrm, v, sp, dt, p, true);
    xi_x[q] = sp.x;
    xi_y[q] = sp.y;
    xi_z[q] = sp.z;
    const std::uint32_t t = 8u * static_cast<std::uint32_t>(hot[k]);
    terms[t] = c.force.x;
    terms[t + 1] = c.force.y;
    terms[t + 2] = c.force.z;
    terms[t + 3] = c.n_x_ft.x;
    terms[t + 4] = c.n_x_ft.y;
    terms[t + 5] = c.n_x_ft.z;
    return delta;
  };
  double worst = 0.0;
#pragma omp simd reduction(max : worst)
  for (std::size_t k = 0; k < nh; ++k) worst = std::max(worst, pair(k));
  return worst;
}

CHUTEWAVE_CLONES void touch_test(const PairArrays& a, std::size_t qb, std::size_t qe,
                                 std::uint8_t* __restrict on) {
  In x = a.x, y = a.y, z = a.z, contact = a.contact_distance;
  const std::int32_t* __restrict owner = a.owner;
  const std::int32_t* __restrict partner = a.partner;
  const NeighborList::MinimumImage image = a.image;
#pragma omp simd
  for (std::size_t q = qb; q < qe; ++q) {
    const auto i = static_cast<std::size_t>(owner[q]);
    const auto j = static_cast<std::size_t>(partner[q]);
    const double dx = image.dx(x[j] - x[i]), dy = image.dy(y[j] - y[i]), dz = z[j] - z[i];
    const double rs = contact[q];
    on[q - qb] = !(dx * dx + dy * dy + dz * dz >= rs * rs);
  }
}

CHUTEWAVE_CLONES void within_wall_reach(const WallReach& w, const double* __restrict z,
                                        const double* __restrict r,
                                        const std::uint8_t* __restrict near_lo,
                                        const std::uint8_t* __restrict near_hi, std::size_t b,
                                        std::size_t e, std::uint8_t* __restrict flag) {
  const double lo = w.lo, hi = w.hi, z_hi = w.z_hi;
#pragma omp simd
  for (std::size_t i = b; i < e; ++i)
    flag[i - b] =
        (z[i] - r[i] < lo) | ((z_hi - z[i]) - r[i] < hi) | (near_lo[i] != 0) | (near_hi[i] != 0);
}

CHUTEWAVE_CLONES void touching_something(const std::int32_t* __restrict contacts_of,
                                         const std::uint8_t* __restrict near_lo,
                                         const std::uint8_t* __restrict near_hi, std::size_t b,
                                         std::size_t e, std::uint8_t* __restrict flag) {
#pragma omp simd
  for (std::size_t i = b; i < e; ++i)
    flag[i - b] = (contacts_of[i] != 0) | (near_lo[i] != 0) | (near_hi[i] != 0);
}

CHUTEWAVE_CLONES void free_particle_forces(Particles& p, const std::int32_t* __restrict contacts_of,
                                           const std::uint8_t* __restrict near_lo,
                                           const std::uint8_t* __restrict near_hi,
                                           const double* __restrict inv_m,
                                           const double* __restrict inv_i, const double g[3],
                                           double h, bool kick, std::size_t b, std::size_t e) {
  In m = p.mass.data(), r = p.radius.data();
  Out fx = p.fx.data(), fy = p.fy.data(), fz = p.fz.data();
  Out tx = p.tx.data(), ty = p.ty.data(), tz = p.tz.data();
  Out vx = p.vx.data(), vy = p.vy.data(), vz = p.vz.data();
  Out wx = p.wx.data(), wy = p.wy.data(), wz = p.wz.data();
  const double gx = g[0], gy = g[1], gz = g[2];
  // What the gather computes for a particle whose sums are all zero: 0 + m g, and r * 0 for
  // the torque, so that the bits are the same (a spin of -0 stays -0 + 0 = +0 there too).
#pragma omp simd
  for (std::size_t i = b; i < e; ++i) {
    const bool free = (contacts_of[i] == 0) & (near_lo[i] == 0) & (near_hi[i] == 0);
    const double mi = m[i], ri = r[i];
    const double fxi = 0.0 + mi * gx, fyi = 0.0 + mi * gy, fzi = 0.0 + mi * gz;
    const double t0 = ri * 0.0;
    // Stored for the free particles only: the others' may have been gathered already.
    fx[i] = free ? fxi : fx[i], fy[i] = free ? fyi : fy[i], fz[i] = free ? fzi : fz[i];
    tx[i] = free ? t0 : tx[i], ty[i] = free ? t0 : ty[i], tz[i] = free ? t0 : tz[i];
    if (kick) {
      const double im = inv_m[i], ii = inv_i[i];
      const double vxn = vx[i] + h * fxi * im, vyn = vy[i] + h * fyi * im,
                   vzn = vz[i] + h * fzi * im;
      const double wxn = wx[i] + h * t0 * ii, wyn = wy[i] + h * t0 * ii, wzn = wz[i] + h * t0 * ii;
      vx[i] = free ? vxn : vx[i], vy[i] = free ? vyn : vy[i], vz[i] = free ? vzn : vz[i];
      wx[i] = free ? wxn : wx[i], wy[i] = free ? wyn : wy[i], wz[i] = free ? wzn : wz[i];
    }
  }
}

#undef CHUTEWAVE_CLONES

}  // namespace chutewave
