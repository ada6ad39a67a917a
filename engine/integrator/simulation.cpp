#include "integrator/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>

#include "common/errors.hpp"
#include "contact/contact_law.hpp"
#include "integrator/step_kernels.hpp"

namespace chutewave {

namespace {

// Restrict pointers into the particle arrays: they never alias, and once the compiler knows it
// the integration loops vectorise.
using Out = double* __restrict;
using In = const double* __restrict;

double max_diameter(const Particles& p) {
  double d = 0.0;
  for (double r : p.radius) d = std::max(d, 2.0 * r);
  return d;
}

// Threads of the parallel regions: one below tuning::parallel_min_particles.
int threads_for(std::size_t n) {
  return n >= tuning::parallel_min_particles ? omp_get_max_threads() : 1;
}

// Calls visit(u) for every u < n with flag[u] != 0, reading the flags eight at a time: one
// branch per eight particles where most are not flagged. flag holds n rounded up to a multiple
// of 8 entries; the ones past n are set to zero here.
template <class Visit>
void for_each_flagged(std::uint8_t* flag, std::size_t n, Visit&& visit) {
  std::fill(flag + n, flag + (n + 7) / 8 * 8, std::uint8_t{0});
  for (std::size_t k = 0; k < n; k += 8) {
    std::uint64_t word;
    std::memcpy(&word, flag + k, sizeof word);
    if (word == 0) continue;
    for (std::size_t u = k; u < k + 8 && u < n; ++u)
      if (flag[u]) visit(u);
  }
}

// Particles a chunk of flags covers (wall_forces, gather_forces).
constexpr std::size_t flag_chunk = 256;

}  // namespace

Simulation::Simulation(const Config& c, Particles particles, bool initial_forces,
                       const std::vector<ContactHistoryEntry>& initial_springs)
    : cfg(c),
      p(std::move(particles)),
      nl(c.box,
         std::max(max_diameter(p), c.particles.diameter * (1.0 + c.particles.polydispersity)),
         skin_fraction * c.particles.diameter),
      ws(c, p.size()) {
  const std::size_t n = p.size();
  for (int k = 0; k < 3; ++k) {
    load_lo[k].assign(n, 0.0);
    load_hi[k].assign(n, 0.0);
  }
  // 1: the first force evaluation clears whatever an imported history holds out of reach.
  for (auto& f : near_wall) f.assign(n, 1);
  for (auto& side : wall_push)
    for (auto& a : side) a.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    check_initial_particle(i);
    // Periodic directions: positions live in [0, L).
    p.x[i] -= cfg.box.lx * std::floor(p.x[i] / cfg.box.lx);
    p.y[i] -= cfg.box.ly * std::floor(p.y[i] / cfg.box.ly);
    if (p.x[i] >= cfg.box.lx) p.x[i] = 0.0;  // -tiny wraps to lx after rounding
    if (p.y[i] >= cfg.box.ly) p.y[i] = 0.0;
  }
  id.resize(n);
  for (std::size_t i = 0; i < n; ++i) id[i] = static_cast<std::int32_t>(i);
  refresh_inverses();
  rebuild();
  if (!initial_springs.empty()) import_history(initial_springs);
  if (initial_forces) compute_forces(false);
}

void Simulation::rebuild() {
  list_age = 0;
  if (tuning::spatial_sort)
    reorder_and_build(nl.spatial_order(p));
  else
    nl.build(p, id);
}

void Simulation::reorder_and_build(const std::vector<std::int32_t>& order) {
  const std::size_t n = p.size();
  // 1/m and 1/I move with their particles (the same bits as recomputed) unless stale.
  const bool move_inverses = !inverses_stale && inv_mass.size() == n && inv_inertia.size() == n;
  std::vector<std::vector<double>*> arrays = {&p.x,  &p.y,  &p.z,  &p.vx,     &p.vy,   &p.vz,
                                              &p.wx, &p.wy, &p.wz, &p.fx,     &p.fy,   &p.fz,
                                              &p.tx, &p.ty, &p.tz, &p.radius, &p.mass, &p.inertia};
  if (move_inverses) {
    arrays.push_back(&inv_mass);
    arrays.push_back(&inv_inertia);
  }
  // The arrays shared out among the threads, each permuted whole.
#pragma omp parallel num_threads(threads_for(n))
  {
    std::vector<double> tmp(n);
#pragma omp for schedule(dynamic)
    for (std::size_t k = 0; k < arrays.size(); ++k) {
      std::vector<double>& a = *arrays[k];
      for (std::size_t s = 0; s < n; ++s) tmp[s] = a[static_cast<std::size_t>(order[s])];
      a.swap(tmp);
    }
  }
  std::vector<std::uint8_t> flags(n);
  for (auto& f : near_wall) {
    for (std::size_t k = 0; k < n; ++k) flags[k] = f[static_cast<std::size_t>(order[k])];
    f.swap(flags);
  }
  std::vector<std::int32_t> nid(n);
  identity = true;
  for (std::size_t k = 0; k < n; ++k) {
    nid[k] = id[static_cast<std::size_t>(order[k])];
    identity = identity && nid[k] == static_cast<std::int32_t>(k);
  }
  id.swap(nid);
  view_valid = false;
  list_age = 0;
  if (!move_inverses) refresh_inverses();
  nl.build(p, id);
}

void Simulation::refresh_inverses() {
  const std::size_t n = p.size();
  inv_mass.resize(n);
  inv_inertia.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    inv_mass[i] = 1.0 / p.mass[i];
    inv_inertia[i] = 1.0 / p.inertia[i];
  }
  inverses_stale = false;
}

const Particles& Simulation::particles() const {
  if (identity) return p;
  if (!view_valid) {
    const std::size_t n = p.size();
    view.resize(n);
    auto copy = [&](const std::vector<double>& from, std::vector<double>& to) {
      for (std::size_t k = 0; k < n; ++k) to[static_cast<std::size_t>(id[k])] = from[k];
    };
    copy(p.x, view.x), copy(p.y, view.y), copy(p.z, view.z);
    copy(p.vx, view.vx), copy(p.vy, view.vy), copy(p.vz, view.vz);
    copy(p.wx, view.wx), copy(p.wy, view.wy), copy(p.wz, view.wz);
    copy(p.fx, view.fx), copy(p.fy, view.fy), copy(p.fz, view.fz);
    copy(p.tx, view.tx), copy(p.ty, view.ty), copy(p.tz, view.tz);
    copy(p.radius, view.radius), copy(p.mass, view.mass), copy(p.inertia, view.inertia);
    view_valid = true;
  }
  return view;
}

Particles& Simulation::edit_particles() {
  if (!identity) {
    std::vector<std::int32_t> back(p.size());
    for (std::size_t k = 0; k < p.size(); ++k)
      back[static_cast<std::size_t>(id[k])] = static_cast<std::int32_t>(k);
    reorder_and_build(back);
  }
  inverses_stale = true;  // the caller may change masses
  return p;
}

void Simulation::check_geometry(const Config& c, double dmax) {
  const NeighborList probe(
      c.box, std::max(dmax, c.particles.diameter * (1.0 + c.particles.polydispersity)),
      skin_fraction * c.particles.diameter);
  const WallSet walls(c, 0);
}

void Simulation::advance(std::uint64_t n) {
  while (n > 0) n -= run_steps(n);
}

std::uint64_t Simulation::run_steps(std::uint64_t max_steps) {
  const std::size_t n = p.size();
  if (inverses_stale) refresh_inverses();
  const int nt = prepare_team();
  disp_sums.assign(3 * static_cast<std::size_t>(nt), 0.0);
  drift_results.assign(static_cast<std::size_t>(nt), DriftResult{});
  force_results.assign(static_cast<std::size_t>(nt), ForceResult{});
  view_valid = false;
  nl.predicted_reference(drift_ref);
  barrier.reset(nt);
  std::uint64_t done = 0;
  bool holds = true;
  // One parallel region for up to max_steps steps while the list holds: a fork/join costs as
  // much as thousands of particles' work, and at each the threads wait for the slowest. A step:
  // half kick and drift, barrier; every thread reads the same drift results and takes the same
  // decision (a rebuild, or a bad particle: leave the region); pair and wall forces, barrier;
  // every thread reads the same overlaps (one to report ends the run of steps); gather and
  // second half kick, then straight on to the next step's drift of the same particles.
#pragma omp parallel num_threads(nt)
  {
    const int t = omp_get_thread_num();
    const std::size_t b = blocks.begin(t), e = blocks.end(t);
    double start = omp_get_wtime();
    drift_block(t, b, e);
    double busy = omp_get_wtime() - start;
    for (std::uint64_t k = 0;; ++k) {
      barrier.wait();
      const bool ok = list_holds(n, list_age + k + 1);
      if (t == 0) {  // read by the others only after the next barrier
        double lo[3], hi[3];
        for (int c = 0; c < 3; ++c) {
          lo[c] = drift_results[0].lo[c];
          hi[c] = drift_results[0].hi[c];
        }
        list_dev2 = 0.0;
        for (const DriftResult& r : drift_results) {
          list_dev2 = std::max(list_dev2, r.max_dev2);
          for (int c = 0; c < 3; ++c) {
            lo[c] = std::min(lo[c], r.lo[c]);
            hi[c] = std::max(hi[c], r.hi[c]);
          }
        }
        nl.advance_reference(disp_sums.data(), nt, lo, hi);
        nl.predicted_reference(drift_ref);
        done = k + 1;
        holds = ok;
      }
      if (!ok) break;
      start = omp_get_wtime();
      ForceResult& mine = force_results[static_cast<std::size_t>(t)];
      mine = ForceResult{};
      pair_forces(t, b, e, mine.count, mine.worst);
      wall_forces(b, e, mine.count, mine.worst);
      busy += omp_get_wtime() - start;
      barrier.wait();
      double worst = 0.0;
      for (const ForceResult& r : force_results) worst = std::max(worst, r.worst);
      start = omp_get_wtime();
      const bool last = k + 1 == max_steps || overlap_stops(worst);
      // No barrier: each thread drifts the particles whose forces it has just gathered.
      gather_forces(b, e, true, mine.count, last ? -1 : t);
      busy += omp_get_wtime() - start;
      if (last) break;
    }
    blocks.add_busy(t, busy);
  }
  steps += done;
  list_age += done;
  throw_if_bad();
  if (holds) {
    n_contacts = 0;
    max_delta = 0.0;
    for (const ForceResult& r : force_results) {
      n_contacts += r.count;
      max_delta = std::max(max_delta, r.worst);
    }
  } else {
    if (tuning::adaptive_skin) nl.set_skin(next_skin(list_age, list_dev2));
    rebuild();
    compute_forces(true);  // and the second half kick
  }
  check_overlap();
  blocks.rebalance(static_cast<int>(std::min<std::uint64_t>(done, ThreadBlocks::period)));
  return done;
}

void Simulation::drift_block(int t, std::size_t b, std::size_t e, Pending pending) {
  const double dt = cfg.time.dt, h = 0.5 * dt;
  DriftResult& mine = drift_results[static_cast<std::size_t>(t)];
  mine.bad = p.size();
  double* sum = &disp_sums[3 * static_cast<std::size_t>(t)];
  bool ok = true;
  constexpr double inf = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) mine.lo[k] = inf, mine.hi[k] = -inf;
  if (pending == Pending::none) {
    ok = kick_drift(p, nl, inv_mass.data(), inv_inertia.data(), h, dt, cfg.box, b, e, drift_ref,
                    sum, mine.lo, mine.hi, &mine.max_dev2);
  } else {
    // What the last step left (the free particles' forces and kick, or every particle's kick),
    // then the drift, a cache-sized chunk at a time: the drift finds the arrays the first pass
    // has just read and written in L1 (two whole passes streamed them from memory twice).
    constexpr std::size_t chunk = 128;
    sum[0] = sum[1] = sum[2] = 0.0;
    mine.max_dev2 = 0.0;
    for (std::size_t c = b; c < e; c += chunk) {
      const std::size_t ce = std::min(e, c + chunk);
      if (pending == Pending::free_particles)
        free_particle_forces(p, nl.contacts_of.data(), near_wall[0].data(), near_wall[1].data(),
                             inv_mass.data(), inv_inertia.data(), cfg.gravity.data(), h, true, c,
                             ce);
      else
        half_kick(p, inv_mass.data(), inv_inertia.data(), h, c, ce);
      double part[3], dev2 = 0.0;
      ok = kick_drift(p, nl, inv_mass.data(), inv_inertia.data(), h, dt, cfg.box, c, ce, drift_ref,
                      part, mine.lo, mine.hi, &dev2) &&
           ok;
      for (int k = 0; k < 3; ++k) sum[k] += part[k];
      mine.max_dev2 = std::max(mine.max_dev2, dev2);
    }
  }
  if (!ok)
    for (std::size_t i = b; i < e; ++i)  // rare: find the first bad one
      if (!sound(p.x[i], p.y[i], p.z[i], p.wx[i] + p.wy[i] + p.wz[i], cfg.box.lx, cfg.box.ly,
                 cfg.box.lz))
        mine.bad = std::min(mine.bad, static_cast<std::size_t>(id[i]));
}

int Simulation::prepare_team() {
  const std::size_t n = p.size();
  const int nt = threads_for(n);
  if (!blocks.fits(n, nt)) blocks.reset(n, nt);
  pair_scratch.resize(static_cast<std::size_t>(nt));
  return nt;
}

void Simulation::compute_forces(bool kick) {
  const int nt = prepare_team();
  std::int64_t count = 0;
  double worst = 0.0;
  barrier.reset(nt);
#pragma omp parallel num_threads(nt) reduction(+ : count) reduction(max : worst)
  {
    const int t = omp_get_thread_num();
    const std::size_t b = blocks.begin(t), e = blocks.end(t);
    const double start = omp_get_wtime();
    pair_forces(t, b, e, count, worst);
    wall_forces(b, e, count, worst);
    const double paired = omp_get_wtime();
    barrier.wait();
    const double resumed = omp_get_wtime();
    gather_forces(b, e, kick, count, -1);
    blocks.add_busy(t, (paired - start) + (omp_get_wtime() - resumed));
  }
  n_contacts = count;
  max_delta = worst;
}

void Simulation::pair_forces(int th, std::size_t b, std::size_t end, std::int64_t& count,
                             double& worst) {
  const double dt = cfg.time.dt;
  const ContactParams& law = cfg.contact;
  // Restrict pointers and local copies of the bounds and the box: a store through a byte pointer
  // (touch) may alias anything, and without them the compiler reloads every vector's data, each
  // row's end and the box after each one.
  In px = p.x.data(), py = p.y.data(), pz = p.z.data(), pr = p.radius.data();
  In pvx = p.vx.data(), pvy = p.vy.data(), pvz = p.vz.data();
  In pwx = p.wx.data(), pwy = p.wy.data(), pwz = p.wz.data();
  const std::size_t* __restrict row = nl.row_start.data();
  const std::int32_t* __restrict partner = nl.partner.data();
  const std::int32_t* __restrict owner = nl.owner.data();
  std::uint8_t* __restrict touch = nl.touch.data();
  std::int32_t* __restrict contacts_of = nl.contacts_of.data();
  Out xix = nl.xi_x.data(), xiy = nl.xi_y.data(), xiz = nl.xi_z.data();
  NeighborList::PairTerms* __restrict terms = nl.terms.data();
  const NeighborList::MinimumImage image = nl.minimum_image();
  const double* __restrict contact = nl.contact_distance.data();
  const PairArrays pairs{px,  py,    pz,      pr,      pvx, pvy, pvz, pwx,   pwy,
                         pwz, owner, partner, contact, xix, xiy, xiz, terms, image};
  // Pass 1a: which listed pairs of these rows touch (vectorised), then the list of those that
  // do, built without a branch per pair (at high solid fraction a touch test is a coin toss: a
  // mispredicted branch per pair cost more than the test), and the rare start or end of a
  // contact.
  const std::size_t q0 = row[b], q1 = row[end];
  PairScratch& mine = pair_scratch[static_cast<std::size_t>(th)];
  mine.hot.resize(q1 - q0);
  mine.on.resize(q1 - q0);
  std::int32_t* __restrict h_out = mine.hot.data();
  const std::uint8_t* __restrict on_now = mine.on.data();
  touch_test(pairs, q0, q1, mine.on.data());
  std::size_t nh = 0;
  for (std::size_t q = q0; q < q1; ++q) {
    const std::uint8_t on = on_now[q - q0];
    h_out[nh] = static_cast<std::int32_t>(q);
    nh += on;
    if (on == touch[q]) continue;
    // Contact made, or lost (its spring forgotten).
    touch[q] = on;
    const std::int32_t change = on ? 1 : -1;
    if (!on) {
      xix[q] = xiy[q] = xiz[q] = 0.0;
      terms[q] = NeighborList::PairTerms{};
    }
    const auto i = static_cast<std::size_t>(owner[q]), j = static_cast<std::size_t>(partner[q]);
#pragma omp atomic update
    contacts_of[i] += change;
#pragma omp atomic update
    contacts_of[j] += change;
  }
  // Pass 1b: the contact law on the touching pairs, one per SIMD lane.
  worst = std::max(worst, touching_pair_forces(pairs, h_out, nh, dt, law));
  count += static_cast<std::int64_t>(nh);
}

void Simulation::wall_forces(std::size_t b, std::size_t e, std::int64_t& count, double& worst) {
  const double *pr = p.radius.data(), *pz = p.z.data();
  const std::uint8_t *near_lo = near_wall[0].data(), *near_hi = near_wall[1].data();
  const WallReach reach{ws.reach[0], ws.reach[1], ws.side[1].z};
  // Most particles are out of both walls' reach, and were last step: nothing to do for them.
  // The test (ws.may_touch's, both sides) vectorised a chunk at a time, and the flags scanned
  // eight at a time: a scalar test took four branches per particle.
  alignas(8) std::uint8_t flag[flag_chunk];
  for (std::size_t c = b; c < e; c += flag_chunk) {
    const std::size_t n = std::min(flag_chunk, e - c);
    within_wall_reach(reach, pz, pr, near_lo, near_hi, c, c + n, flag);
    for_each_flagged(flag, n, [&](std::size_t u) { wall_terms(c + u, count, worst); });
  }
}

// Out of line: inlined, its call and scattered stores crowded the loop's registers.
__attribute__((noinline)) void Simulation::wall_terms(std::size_t i, std::int64_t& count,
                                                      double& worst) {
  const double dt = cfg.time.dt;
  const double ri = p.radius[i];
  const auto u = static_cast<std::size_t>(id[i]);
  for (int s = 0; s < 2; ++s) {
    auto* load = s == 0 ? load_lo : load_hi;
    if (!ws.may_touch(s, p.z[i], ri)) {
      // Out of reach: the load and spring are zero, and stay so once cleared (most
      // particles: no scattered stores for them).
      if (near_wall[s][i]) {
        near_wall[s][i] = 0;
        load[0][u] = load[1][u] = load[2][u] = 0.0;
        ws.forget(s, u);
      }
      continue;
    }
    near_wall[s][i] = 1;
    const WallEffect w = ws.apply(s, i, u, p, dt);
    auto& push = wall_push[s];
    push[0][i] = w.force.x;
    push[1][i] = w.force.y;
    push[2][i] = w.force.z;
    push[3][i] = w.torque.x;
    push[4][i] = w.torque.y;
    push[5][i] = w.torque.z;
    load[0][u] = w.load.x;
    load[1][u] = w.load.y;
    load[2][u] = w.load.z;
    count += w.contacts;
    worst = std::max(worst, w.max_delta);
  }
}

void Simulation::gather_forces(std::size_t b, std::size_t e, bool kick, std::int64_t contacts,
                               int drift_thread) {
  const double h = 0.5 * cfg.time.dt;
  // With fewer contacts than a quarter of the particles (each involves two), most of them touch
  // nothing: those in a vectorised pass, the scalar loop over the others only. The pass comes
  // first, or with a drift to follow, after the loop, chunk by chunk with the drift.
  const bool sparse = tuning::free_particle_pass && 4 * contacts < static_cast<std::int64_t>(e - b);
  // A dense step with a drift to follow leaves the kick to it (vectorised there, and the scalar
  // loop here holds fewer arrays).
  const bool kick_here = kick && (sparse || drift_thread < 0);
  const std::uint8_t* near[2] = {near_wall[0].data(), near_wall[1].data()};
  if (sparse && drift_thread < 0)
    free_particle_forces(p, nl.contacts_of.data(), near[0], near[1], inv_mass.data(),
                         inv_inertia.data(), cfg.gravity.data(), h, kick, b, e);
  const double gx = cfg.gravity[0], gy = cfg.gravity[1], gz = cfg.gravity[2];
  // Local copies of the pointers: through the members the compiler reloaded each array's
  // address for every particle.
  const std::size_t* row = nl.row_start.data();
  const std::size_t* rev = nl.rev_start.data();
  const std::int32_t* rev_pair = nl.rev_pair.data();
  const std::int32_t* contacts_of = nl.contacts_of.data();
  const NeighborList::PairTerms* terms = nl.terms.data();
  const double *pr = p.radius.data(), *pm = p.mass.data();
  const double *im = inv_mass.data(), *ii = inv_inertia.data();
  double *ofx = p.fx.data(), *ofy = p.fy.data(), *ofz = p.fz.data();
  double *otx = p.tx.data(), *oty = p.ty.data(), *otz = p.tz.data();
  double *vx = p.vx.data(), *vy = p.vy.data(), *vz = p.vz.data();
  double *wx = p.wx.data(), *wy = p.wy.data(), *wz = p.wz.data();
  const std::uint8_t *near_lo = near[0], *near_hi = near[1];
  const auto gather_one = [&](std::size_t i) __attribute__((always_inline)) {
    double f[3] = {0.0, 0.0, 0.0}, c[3] = {0.0, 0.0, 0.0};
    // A pair out of contact holds exact zeros (cleared when its contact ended), and x + 0 = x:
    // summing every listed pair gives the sum over the contacts in index order, without a
    // branch per pair that a dense packing would mispredict half the time. A particle without
    // contacts (counted atomically in pass 1a, complete after its barrier) skips the scan.
    if (contacts_of[i] != 0) {
      for (std::size_t q = row[i], qe = row[i + 1]; q < qe; ++q) {
        const NeighborList::PairTerms& u = terms[q];
        f[0] += u.f[0];
        f[1] += u.f[1];
        f[2] += u.f[2];
        c[0] += u.c[0];
        c[1] += u.c[1];
        c[2] += u.c[2];
      }
      for (std::size_t k = rev[i], ke = rev[i + 1]; k < ke; ++k) {
        const NeighborList::PairTerms& u = terms[static_cast<std::size_t>(rev_pair[k])];
        f[0] -= u.f[0];
        f[1] -= u.f[1];
        f[2] -= u.f[2];
        c[0] += u.c[0];
        c[1] += u.c[1];
        c[2] += u.c[2];
      }
    }
    const double ri = pr[i];
    double t[3] = {ri * c[0], ri * c[1], ri * c[2]};
    for (int s = 0; s < 2; ++s) {  // then the walls' pushes (wall_forces)
      if (!near[s][i]) continue;
      for (int k = 0; k < 3; ++k) {
        f[k] += wall_push[s][k][i];
        t[k] += wall_push[s][3 + k][i];
      }
    }
    const double m = pm[i];
    const double fxi = f[0] + m * gx, fyi = f[1] + m * gy, fzi = f[2] + m * gz;
    ofx[i] = fxi;
    ofy[i] = fyi;
    ofz[i] = fzi;
    otx[i] = t[0];
    oty[i] = t[1];
    otz[i] = t[2];
    if (kick_here) {  // the step's second half kick, while the particle is in cache
      const double imi = im[i], iii = ii[i];
      vx[i] += h * fxi * imi;
      vy[i] += h * fyi * imi;
      vz[i] += h * fzi * imi;
      wx[i] += h * t[0] * iii;
      wy[i] += h * t[1] * iii;
      wz[i] += h * t[2] * iii;
    }
  };
  if (sparse) {
    // The free particles are the vectorised pass's (before or after); the others found by a
    // vectorised test a chunk at a time, eight flags per branch.
    alignas(8) std::uint8_t flag[flag_chunk];
    for (std::size_t ch = b; ch < e; ch += flag_chunk) {
      const std::size_t n = std::min(flag_chunk, e - ch);
      touching_something(contacts_of, near_lo, near_hi, ch, ch + n, flag);
      for_each_flagged(flag, n, [&](std::size_t u) { gather_one(ch + u); });
    }
  } else {
    // Dense packings: every particle. (Requesting the second-member terms of the particle four
    // ahead, __builtin_prefetch, paid 5-9 % on the Intel host at phi = 0.62; on the AMD one the
    // engine with it ran 0.88x of the one without there and 0.92x in the thin chute's wave:
    // docs/benchmarks.md.)
    for (std::size_t i = b; i < e; ++i) gather_one(i);
  }
  if (drift_thread >= 0)
    drift_block(drift_thread, b, e, sparse ? Pending::free_particles : Pending::kick);
}

WallLoads Simulation::wall_loads() const {
  WallLoads w;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      w.lo[static_cast<std::size_t>(k)] += load_lo[k][i];
      w.hi[static_cast<std::size_t>(k)] += load_hi[k][i];
    }
  return w;
}

std::vector<ContactHistoryEntry> Simulation::export_history() const {
  std::vector<ContactHistoryEntry> h;
  nl.export_history(h);
  ws.export_history(h);
  return h;
}

void Simulation::import_history(const std::vector<ContactHistoryEntry>& h) {
  nl.import_history(h);
  ws.import_history(h);
  for (auto& f : near_wall) std::fill(f.begin(), f.end(), std::uint8_t{1});
}

}  // namespace chutewave
