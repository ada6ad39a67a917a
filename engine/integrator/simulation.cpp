#include "integrator/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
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

std::string where(std::uint64_t step, double t, std::size_t i) {
  std::ostringstream m;
  m.precision(9);
  m << "at step " << step << " (t = " << t << " s), particle " << i;
  return m.str();
}

// A value as the English diagnostic prints it (`precision` significant digits): the fields of
// the machine-readable diagnostic then agree with the message digit for digit.
double as_printed(double v, int precision) {
  std::ostringstream m;
  m.precision(precision);
  m << v;
  return std::strtod(m.str().c_str(), nullptr);
}

std::array<double, 3> as_printed(double x, double y, double z, int precision) {
  return {as_printed(x, precision), as_printed(y, precision), as_printed(z, precision)};
}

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
    if (!(p.radius[i] > 0.0) || !(p.mass[i] > 0.0) || !(p.inertia[i] > 0.0)) {
      std::ostringstream m;
      m << "initial state: particle " << i << " has radius " << p.radius[i] << " m, mass "
        << p.mass[i] << " kg, inertia " << p.inertia[i] << " kg m^2; valid: all positive";
      throw InputError(m.str());
    }
    // A particle given outside the walls (or not finite) is a numerical guard failure at step 0
    // (design §3: a particle through a wall), not silently moved.
    if (!(p.z[i] >= 0.0 && p.z[i] <= cfg.box.lz) ||
        !std::isfinite(p.x[i] + p.y[i] + p.vx[i] + p.vy[i] + p.vz[i] + p.wx[i] + p.wy[i] +
                       p.wz[i])) {
      std::ostringstream m;
      m.precision(9);
      m << where(0, 0.0, i) << ": initial position (" << p.x[i] << ", " << p.y[i] << ", " << p.z[i]
        << ") m is outside the walls z = 0 and " << cfg.box.lz << " m or the state is not finite";
      GuardFailure f;
      f.kind = std::isfinite(p.x[i] + p.y[i] + p.z[i] + p.vx[i] + p.vy[i] + p.vz[i] + p.wx[i] +
                             p.wy[i] + p.wz[i])
                   ? "outside-walls"
                   : "not-finite";
      f.step = 0;
      f.time = 0.0;
      f.particle = i;
      f.position = as_printed(p.x[i], p.y[i], p.z[i], 9);
      f.velocity = as_printed(p.vx[i], p.vy[i], p.vz[i], 9);
      throw NumericalError(m.str(), f);
    }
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
  nl.predicted_mean(drift_ref);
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
        nl.advance_mean(disp_sums.data(), nt);
        nl.predicted_mean(drift_ref);
        list_dev2 = 0.0;
        for (const DriftResult& r : drift_results) list_dev2 = std::max(list_dev2, r.max_dev2);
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
  if (pending == Pending::none) {
    ok = kick_drift(p, nl, inv_mass.data(), inv_inertia.data(), h, dt, cfg.box, b, e, drift_ref,
                    sum, &mine.max_dev2);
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
                      part, &dev2) &&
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

void Simulation::throw_if_bad() const {
  const std::size_t n = p.size();
  std::size_t who = n;
  for (const DriftResult& r : drift_results) who = std::min(who, r.bad);
  if (who == n) return;
  const auto i = static_cast<std::size_t>(nl.slot_of[who]);
  std::ostringstream m;
  m.precision(9);
  const bool finite = std::isfinite(p.x[i] + p.y[i] + p.z[i] + p.vx[i] + p.vy[i] + p.vz[i] +
                                    p.wx[i] + p.wy[i] + p.wz[i]);
  m << where(steps, time(), who) << ": "
    << (!finite ? "position, velocity or spin is not finite (NaN/Inf)"
                : "left the box between the walls")
    << "; position (" << p.x[i] << ", " << p.y[i] << ", " << p.z[i] << ") m, velocity (" << p.vx[i]
    << ", " << p.vy[i] << ", " << p.vz[i] << ") m/s, walls at z = 0 and " << cfg.box.lz << " m";
  GuardFailure f;
  f.kind = finite ? "left-box" : "not-finite";
  f.step = steps;
  f.time = as_printed(time(), 9);
  f.particle = who;
  f.position = as_printed(p.x[i], p.y[i], p.z[i], 9);
  f.velocity = as_printed(p.vx[i], p.vy[i], p.vz[i], 9);
  throw NumericalError(m.str(), f);
}

bool Simulation::overlap_stops(double worst) const {
  const double d = cfg.particles.diameter;
  return worst > overlap_fail_fraction * d ||
         (!warned_overlap && worst > overlap_warn_fraction * d);
}

int Simulation::prepare_team() {
  const std::size_t n = p.size();
  const int nt = threads_for(n);
  if (!blocks.fits(n, nt)) blocks.reset(n, nt);
  pair_scratch.resize(static_cast<std::size_t>(nt));
  return nt;
}

bool Simulation::list_holds(std::size_t n, std::uint64_t age) const {
  double dev = 0.0;
  for (const DriftResult& r : drift_results) {
    if (r.bad < n) return false;
    dev = std::max(dev, r.max_dev2);
  }
  if (nl.skin_exceeded(dev)) return false;
  // A list that has outlived twice its target with many pairs apart (a jammed packing barely
  // moves): rebuild with a smaller skin when the next would be markedly smaller.
  if (!tuning::adaptive_skin || age < 2 * target_list_steps) return true;
  const auto apart = static_cast<std::int64_t>(nl.size()) - n_contacts;
  return 4 * apart < static_cast<std::int64_t>(n) || next_skin(age, dev) > 0.7 * nl.skin;
}

double Simulation::next_skin(std::uint64_t age, double max_dev2) const {
  const double s = nl.skin;
  if (age == 0) return s;
  // The list would have lasted age / used steps had its displacements kept growing linearly;
  // the square root of the ratio to the target converges whether they grow linearly or
  // diffusively (skin ~ sqrt(steps)). At most a factor 2 a build.
  const double used = std::max(2.0 * std::sqrt(max_dev2) / s, 1.0e-3);
  const double lasted = static_cast<double>(age) / used;
  const double f = std::clamp(std::sqrt(static_cast<double>(target_list_steps) / lasted), 0.5, 2.0);
  const double d = cfg.particles.diameter;
  return std::clamp(s * f, std::min(smallest_skin_fraction * d, nl.largest_skin()),
                    nl.largest_skin());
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
  Out fx = nl.f_x.data(), fy = nl.f_y.data(), fz = nl.f_z.data();
  Out cx = nl.c_x.data(), cy = nl.c_y.data(), cz = nl.c_z.data();
  const NeighborList::MinimumImage image = nl.minimum_image();
  const PairArrays pairs{px,      py,  pz,  pr,  pvx, pvy, pvz, pwx, pwy, pwz, owner,
                         partner, xix, xiy, xiz, fx,  fy,  fz,  cx,  cy,  cz,  image};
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
    if (!on) xix[q] = xiy[q] = xiz[q] = fx[q] = fy[q] = fz[q] = cx[q] = cy[q] = cz[q] = 0.0;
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
  const double *fx = nl.f_x.data(), *fy = nl.f_y.data(), *fz = nl.f_z.data();
  const double *cx = nl.c_x.data(), *cy = nl.c_y.data(), *cz = nl.c_z.data();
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
        f[0] += fx[q];
        f[1] += fy[q];
        f[2] += fz[q];
        c[0] += cx[q];
        c[1] += cy[q];
        c[2] += cz[q];
      }
      for (std::size_t k = rev[i], ke = rev[i + 1]; k < ke; ++k) {
        const auto q = static_cast<std::size_t>(rev_pair[k]);
        f[0] -= fx[q];
        f[1] -= fy[q];
        f[2] -= fz[q];
        c[0] += cx[q];
        c[1] += cy[q];
        c[2] += cz[q];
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
    // Dense packings: the pairs in which a particle is second member lie in other rows, and
    // their loads missed the cache. They are requested this many particles ahead.
    constexpr std::size_t ahead = 4;
    for (std::size_t i = b; i < e; ++i) {
      if (i + ahead < e)
        for (std::size_t k = rev[i + ahead], ke = rev[i + ahead + 1]; k < ke; ++k) {
          const auto q = static_cast<std::size_t>(rev_pair[k]);
          for (const double* a : {fx, fy, fz, cx, cy, cz}) __builtin_prefetch(a + q);
        }
      gather_one(i);
    }
  }
  if (drift_thread >= 0)
    drift_block(drift_thread, b, e, sparse ? Pending::free_particles : Pending::kick);
}

void Simulation::check_overlap() const {
  const double d = cfg.particles.diameter;
  if (max_delta <= overlap_warn_fraction * d) return;
  if (max_delta > overlap_fail_fraction * d) {
    // Find the contact (rare path: only when the run is about to stop).
    // slot of the particle named, so that the diagnostic can say where in the chute it is
    std::size_t who = 0, slot = p.size();
    std::string what = "a wall";
    GuardFailure f;
    f.kind = "overlap";
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (std::size_t q = nl.row_start[i]; q < nl.row_start[i + 1]; ++q) {
        const auto j = static_cast<std::size_t>(nl.partner[q]);
        const double dx = nl.wrap_dx(p.x[j] - p.x[i]), dy = nl.wrap_dy(p.y[j] - p.y[i]),
                     dz = p.z[j] - p.z[i];
        if (p.radius[i] + p.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz) >= max_delta) {
          who = static_cast<std::size_t>(id[i]);
          slot = i;
          what = "particle " + std::to_string(id[j]);
          f.partner_particle = static_cast<std::uint64_t>(id[j]);
          f.partner_wall.clear();
        }
      }
      const bool lo = p.radius[i] - p.z[i] >= max_delta;
      if (lo || p.radius[i] - (cfg.box.lz - p.z[i]) >= max_delta) {
        who = static_cast<std::size_t>(id[i]);
        slot = i;
        what = lo ? "the lo wall" : "the hi wall";
        f.partner_particle.reset();
        f.partner_wall = lo ? "lo" : "hi";
      }
    }
    std::ostringstream m;
    m.precision(4);
    m << where(steps, time(), who) << ": overlap with " << what << " is " << max_delta / d
      << " d, beyond the bound " << overlap_fail_fraction
      << " d (time step too large for the impact speeds, or particles placed overlapping)";
    if (slot < p.size())
      m << "; position (" << p.x[slot] << ", " << p.y[slot] << ", " << p.z[slot]
        << ") m, velocity (" << p.vx[slot] << ", " << p.vy[slot] << ", " << p.vz[slot] << ") m/s";
    f.step = steps;
    f.time = as_printed(time(), 9);
    f.overlap_d = as_printed(max_delta / d, 4);
    f.bound_d = as_printed(overlap_fail_fraction, 4);
    // who stays 0 when no pair or flat wall holds the overlap (a bumpy wall's sphere): the
    // message says particle 0 then, and so does the diagnostic.
    f.particle = who;
    if (slot < p.size()) {
      f.position = as_printed(p.x[slot], p.y[slot], p.z[slot], 4);
      f.velocity = as_printed(p.vx[slot], p.vy[slot], p.vz[slot], 4);
    }
    throw NumericalError(m.str(), f);
  }
  if (!warned_overlap) {
    warned_overlap = true;
    std::ostringstream m;
    m.precision(4);
    m << "warning: at step " << steps << " (t = " << time() << " s) the largest overlap is "
      << max_delta / d << " d, above " << overlap_warn_fraction << " d: consider a smaller time.dt";
    warnings.push_back(m.str());
  }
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

double Simulation::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t u = 0; u < p.size(); ++u) {
    const auto i = static_cast<std::size_t>(nl.slot_of[u]);
    e += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]) +
         0.5 * p.inertia[i] * (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]);
  }
  return e;
}

double Simulation::elastic_energy() const {
  const ContactParams& law = cfg.contact;
  double e = 0.0;
  for (std::size_t u = 0; u < p.size(); ++u) {
    const auto i = static_cast<std::size_t>(nl.slot_of[u]);
    for (std::size_t q = nl.row_start[i]; q < nl.row_start[i + 1]; ++q) {
      const auto j = static_cast<std::size_t>(nl.partner[q]);
      const double dx = nl.wrap_dx(p.x[j] - p.x[i]), dy = nl.wrap_dy(p.y[j] - p.y[i]),
                   dz = p.z[j] - p.z[i];
      const double delta = p.radius[i] + p.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
      e += normal_elastic_energy(delta, law) +
           tangential_elastic_energy(Vec3{nl.xi_x[q], nl.xi_y[q], nl.xi_z[q]}, delta, law);
    }
    for (int s = 0; s < 2; ++s) e += ws.elastic_energy(s, i, u, p);
  }
  return e;
}

}  // namespace chutewave
