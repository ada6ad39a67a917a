#include "neighbor/neighbor_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "common/errors.hpp"

namespace chutewave {

namespace {

// Pair arrays change length at every build: a few per cent of room above the length keeps the
// next builds from reallocating (fresh pages fault in one by one, slowly in a virtual machine).
template <class T>
void resize_with_room(std::vector<T>& v, std::size_t size) {
  if (v.capacity() < size) v.reserve(size + size / 16);
  v.resize(size);
}

// keep[k] = 1 for the candidates k < n with a larger id than idi and within ri + r_k + skin of
// (xi, yi, zi), one candidate per SIMD lane; one clone per instruction set, chosen when the
// program loads (integrator/step_kernels.hpp).
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void within_cutoff_kernel(
    const double* __restrict x, const double* __restrict y, const double* __restrict z,
    const double* __restrict r, const double* __restrict cid, std::uint8_t* __restrict keep,
    std::size_t n, double xi, double yi, double zi, double ri, double idi, double skin,
    NeighborList::MinimumImage image) {
#pragma omp simd
  for (std::size_t k = 0; k < n; ++k) {
    const double dx = image.dx(x[k] - xi), dy = image.dy(y[k] - yi), dz = z[k] - zi;
    const double cut = ri + r[k] + skin;
    keep[k] = (cid[k] > idi) & (dx * dx + dy * dy + dz * dz < cut * cut);
  }
}

}  // namespace

void NeighborList::CandidateBuffer::reserve(std::size_t n) {
  if (x.size() >= n) return;
  for (auto* v : {&x, &y, &z, &r, &id}) v->resize(n + n / 2);
  slot.resize(n + n / 2);
  keep.resize(n + n / 2);
}

NeighborList::NeighborList(const Box& box, double max_diameter, double skin_)
    : lx(box.lx), ly(box.ly), lz(box.lz), d_max(max_diameter), skin_limit(skin_) {
  // Minimum image is exact only while every listed pair is closer than half a period.
  if (box.lx < 2.0 * (d_max + skin_) || box.ly < 2.0 * (d_max + skin_)) {
    std::ostringstream m;
    m << "box.lx = " << box.lx << ", box.ly = " << box.ly
      << ": the periodic box must be at least 2 (d_max + skin) = " << 2.0 * (d_max + skin_)
      << " m wide in x and y";
    throw InputError(m.str());
  }
  half_lx = 0.5 * lx;
  half_ly = 0.5 * ly;
  set_skin(skin_);
}

void NeighborList::set_skin(double s) {
  if (!(s > 0.0 && s <= skin_limit)) {
    std::ostringstream m;
    m << "neighbour skin " << s << " m: valid 0 < skin <= " << skin_limit << " m";
    throw std::invalid_argument(m.str());
  }
  skin = s;
  grid.reshape(lx, ly, 0.0, lz, d_max + skin);
}

std::vector<std::int32_t> NeighborList::spatial_order(const Particles& p) const {
  CellGrid g = grid.geometry();
  g.fill(p.x.data(), p.y.data(), p.z.data(), p.size());
  return std::move(g.items);
}

void NeighborList::build(const Particles& p) {
  std::vector<std::int32_t> id(p.size());
  std::iota(id.begin(), id.end(), 0);
  build(p, id);
}

int NeighborList::stencil_runs(int cell, std::size_t run_b[27], std::size_t run_e[27]) const {
  const int ncx = grid.nx, ncy = grid.ny, ncz = grid.nz;
  const std::size_t* cstart = grid.start.data();
  const int ci[3] = {cell % ncx, (cell / ncx) % ncy, cell / (ncx * ncy)};
  int sxs[3], sys[3], szs[3];
  const int nx = CellGrid::stencil(ci[0], ncx, true, sxs),
            ny = CellGrid::stencil(ci[1], ncy, true, sys),
            nz = CellGrid::stencil(ci[2], ncz, false, szs);
  int runs = 0;
  for (int a = 0; a < nz; ++a)
    for (int bb = 0; bb < ny; ++bb) {
      const int base = (szs[a] * ncy + sys[bb]) * ncx;
      for (int k = 0; k < nx; ++k) {
        const auto cc = static_cast<std::size_t>(base + sxs[k]);
        if (runs > 0 && k > 0 && sxs[k] == sxs[k - 1] + 1) {
          run_e[runs - 1] = cstart[cc + 1];
        } else {
          run_b[runs] = cstart[cc];
          run_e[runs] = cstart[cc + 1];
          ++runs;
        }
      }
    }
  return runs;
}

void NeighborList::search_rows(const Particles& p, const std::vector<std::int32_t>& id,
                               std::size_t b, std::size_t e, std::vector<std::int32_t>& rows,
                               CandidateBuffer& cb, std::size_t* count) const {
  // The rows are written through a local length, and the vector (whose header shares a cache
  // line with the next chunk's, another thread's) only grows now and then: resizing it for
  // every particle made the two threads' caches fight over that line.
  std::size_t used = 0;
  const double *px = p.x.data(), *py = p.y.data(), *pz = p.z.data(), *pr = p.radius.data();
  const std::int32_t* pid_of = id.data();
  const std::int32_t* items = grid.items.data();
  const std::size_t* cstart = grid.start.data();
  const int* cell_of = grid.cell_of.data();
  const MinimumImage image = minimum_image();
  const double sk = skin;
  // The stencil of the current cell, recomputed when the cell changes: the particles are stored
  // in cell order (spatial_order), so consecutive particles share it.
  int current = -1;
  bool buffered = false;  // cb holds the current stencil's candidates
  std::size_t run_b[27], run_e[27];
  int runs = 0;
  std::size_t nc = 0;
  for (std::size_t i = b; i < e; ++i) {
    const int cell = cell_of[i];
    if (cell != current) {
      current = cell;
      buffered = false;
      runs = stencil_runs(cell, run_b, run_e);
      nc = 0;
      for (int r = 0; r < runs; ++r) nc += run_e[r] - run_b[r];
    }
    const std::size_t row0 = used;
    if (rows.size() < row0 + nc) rows.resize(2 * (row0 + nc));
    std::int32_t* out = rows.data() + row0;
    std::size_t m = 0;
    const double xi = px[i], yi = py[i], zi = pz[i], ri = pr[i];
    const std::int32_t idi = pid_of[i];
    // Every candidate written and kept by its test, without a branch: a coin toss at every
    // candidate mispredicted.
    const auto c = static_cast<std::size_t>(cell);
    if (cstart[c + 1] - cstart[c] >= 2) {
      // A cell shared: its stencil's candidates copied side by side once, and tested for each
      // of its particles one per SIMD lane.
      if (!buffered) {
        buffered = true;
        cb.reserve(nc);
        std::size_t k = 0;
        for (int r = 0; r < runs; ++r)
          for (std::size_t q = run_b[r]; q < run_e[r]; ++q, ++k) {
            const std::int32_t j = items[q];
            const auto uj = static_cast<std::size_t>(j);
            cb.x[k] = px[uj], cb.y[k] = py[uj], cb.z[k] = pz[uj], cb.r[k] = pr[uj];
            cb.id[k] = static_cast<double>(pid_of[uj]);
            cb.slot[k] = j;
          }
      }
      within_cutoff_kernel(cb.x.data(), cb.y.data(), cb.z.data(), cb.r.data(), cb.id.data(),
                           cb.keep.data(), nc, xi, yi, zi, ri, static_cast<double>(idi), sk, image);
      for (std::size_t k = 0; k < nc; ++k) {
        out[m] = cb.slot[k];
        m += cb.keep[k];
      }
    } else {
      // A particle alone in its cell (most, in a dilute flow): no copy to share, the test in
      // place.
      for (int r = 0; r < runs; ++r)
        for (std::size_t q = run_b[r]; q < run_e[r]; ++q) {
          const std::int32_t j = items[q];
          const auto uj = static_cast<std::size_t>(j);
          const double dx = image.dx(px[uj] - xi);
          const double dy = image.dy(py[uj] - yi);
          const double dz = pz[uj] - zi;
          const double cut = ri + pr[uj] + sk;
          const bool keep = (pid_of[uj] > idi) & (dx * dx + dy * dy + dz * dz < cut * cut);
          out[m] = j;
          m += keep;
        }
    }
    // Sorted by id (insertion sort: a row holds a handful): history merges linearly and the
    // force sums run in an order that does not depend on when the list was built.
    for (std::size_t k = 1; k < m; ++k) {
      const std::int32_t j = out[k];
      const std::int32_t key = pid_of[static_cast<std::size_t>(j)];
      std::size_t at = k;
      for (; at > 0 && pid_of[static_cast<std::size_t>(out[at - 1])] > key; --at)
        out[at] = out[at - 1];
      out[at] = j;
    }
    used = row0 + m;
    count[i + 1] = m;
  }
  rows.resize(used);
}

void NeighborList::build(const Particles& p, const std::vector<std::int32_t>& id) {
  const std::size_t n = p.size();
  // Bin particles (counting sort; items of a cell in ascending slot).
  grid.fill(p.x.data(), p.y.data(), p.z.data(), n);

  // Rows, in contiguous chunks of particles joined in chunk order. Chunks handed out as threads
  // come free: the cost of a row follows the local density, and equal halves of the particles
  // took unequal times.
  const int nt = n >= tuning::parallel_min_particles ? omp_get_max_threads() : 1;
  const int chunks = nt == 1 ? 1 : 16 * nt;
  auto& part = scratch.rows;
  part.resize(static_cast<std::size_t>(chunks));
  std::vector<std::size_t>& count = scratch.start;
  count.assign(n + 1, 0);
  scratch.candidates.resize(static_cast<std::size_t>(nt));
#pragma omp parallel for num_threads(nt) schedule(dynamic)
  for (int ch = 0; ch < chunks; ++ch)
    search_rows(p, id, block_begin(n, ch, chunks), block_begin(n, ch + 1, chunks),
                part[static_cast<std::size_t>(ch)],
                scratch.candidates[static_cast<std::size_t>(omp_get_thread_num())], count.data());
  std::vector<std::size_t>& new_start = scratch.start;  // the counts, summed in place
  std::partial_sum(count.begin(), count.end(), new_start.begin());
  const std::size_t np = new_start[n];
  // The force loop keeps pair indices in 32 bits (half the width of its gathers), and the offsets
  // of the pairs' terms, 8 doubles a pair, too (max_pairs).
  if (np > max_pairs) {
    std::ostringstream m;
    m << "neighbour list of " << np << " pairs exceeds the supported " << max_pairs;
    throw InputError(m.str());
  }
  std::vector<std::int32_t>& new_partner = scratch.partner;
  std::vector<std::int32_t>& new_pid = scratch.pid;
  std::vector<std::int32_t>& new_owner = scratch.owner;
  std::vector<double>& nxx = scratch.xi_x;
  std::vector<double>& nxy = scratch.xi_y;
  std::vector<double>& nxz = scratch.xi_z;
  std::vector<double>& new_contact = scratch.contact_distance;
  for (auto* v : {&new_partner, &new_pid, &new_owner}) resize_with_room(*v, np);
  for (auto* v : {&nxx, &nxy, &nxz, &new_contact}) resize_with_room(*v, np);
  resize_with_room(terms, np);
  std::vector<std::int32_t>& new_slot_of = scratch.slot_of;
  new_slot_of.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    new_slot_of[static_cast<std::size_t>(id[i])] = static_cast<std::int32_t>(i);
  const bool have_old = row_start.size() == n + 1 && slot_of.size() == n;
  // Per chunk, over its own rows: the partners joined in, their ids and owner (the force loop
  // walks touching pairs by index, without their row), the history carried over by merging the
  // old and new rows of the same particle (both sorted by id), and the pair forces cleared.
#pragma omp parallel for num_threads(nt) schedule(dynamic)
  for (int ch = 0; ch < chunks; ++ch) {
    const std::size_t b = block_begin(n, ch, chunks), e = block_begin(n, ch + 1, chunks);
    const auto& mine = part[static_cast<std::size_t>(ch)];
    std::copy(mine.begin(), mine.end(),
              new_partner.begin() + static_cast<std::ptrdiff_t>(new_start[b]));
    for (std::size_t i = b; i < e; ++i) {
      std::size_t o = 0, oe = 0;
      if (have_old) {
        const auto old_i = static_cast<std::size_t>(slot_of[static_cast<std::size_t>(id[i])]);
        o = row_start[old_i];
        oe = row_start[old_i + 1];
      }
      for (std::size_t q = new_start[i]; q < new_start[i + 1]; ++q) {
        const std::int32_t u = id[static_cast<std::size_t>(new_partner[q])];
        new_pid[q] = u;
        new_owner[q] = static_cast<std::int32_t>(i);
        new_contact[q] = p.radius[i] + p.radius[static_cast<std::size_t>(new_partner[q])];
        nxx[q] = nxy[q] = nxz[q] = 0.0;
        terms[q] = PairTerms{};
        while (o < oe && pid[o] < u) ++o;
        if (o < oe && pid[o] == u) {
          nxx[q] = xi_x[o];
          nxy[q] = xi_y[o];
          nxz[q] = xi_z[o];
        }
      }
    }
  }
  // The old arrays become the next build's scratch (their memory is reused: no allocation, and
  // no page faults, per build).
  row_start.swap(new_start);
  partner.swap(new_partner);
  owner.swap(new_owner);
  pid.swap(new_pid);
  slot_of.swap(new_slot_of);
  xi_x.swap(nxx);
  xi_y.swap(nxy);
  xi_z.swap(nxz);
  contact_distance.swap(new_contact);

  // Reverse index, first members visited in id order, hence sorted by first member's id.
  rev_start.assign(n + 1, 0);
  for (std::size_t q = 0; q < np; ++q) ++rev_start[static_cast<std::size_t>(partner[q]) + 1];
  std::partial_sum(rev_start.begin(), rev_start.end(), rev_start.begin());
  resize_with_room(rev_pair, np);
  {
    std::vector<std::size_t> fill(rev_start.begin(), rev_start.end() - 1);
    for (std::size_t u = 0; u < n; ++u) {
      const auto i = static_cast<std::size_t>(slot_of[u]);
      for (std::size_t q = row_start[i]; q < row_start[i + 1]; ++q)
        rev_pair[fill[static_cast<std::size_t>(partner[q])]++] = static_cast<std::int32_t>(q);
    }
  }
  touch_from_springs();
  disp_x.assign(n, 0.0);
  disp_y.assign(n, 0.0);
  disp_z.assign(n, 0.0);
  for (double& m : mean_disp) m = 0.0;  // mean_step, the flow's pace, carries on
  for (double& m : centre) m = 0.0;
  ++n_builds;
}

bool NeighborList::needs_rebuild() const {
  const std::size_t n = disp_x.size();
  if (n == 0) return row_start.empty();
  const int nt = n >= tuning::parallel_min_particles ? omp_get_max_threads() : 1;
  std::vector<double> sums(3 * static_cast<std::size_t>(nt), 0.0);
  double worst = 0.0;
#pragma omp parallel num_threads(nt) reduction(max : worst)
  {
    const int t = omp_get_thread_num();
    const std::size_t b = block_begin(n, t, nt), e = block_begin(n, t + 1, nt);
    displacement_sum(b, e, &sums[3 * static_cast<std::size_t>(t)]);
#pragma omp barrier
    double m[3];
    mean_displacement(sums.data(), nt, m);
    worst = max_deviation2(b, e, m);
  }
  return skin_exceeded(worst);
}

// Vector reductions reorder these sums, which can move a rebuild by a step now and then; the
// forces do not depend on when the list was built.
void NeighborList::displacement_sum(std::size_t b, std::size_t e, double sum[3]) const {
  const double *__restrict sx = disp_x.data(), *__restrict sy = disp_y.data(),
               *__restrict sz = disp_z.data();
  double s0 = 0.0, s1 = 0.0, s2 = 0.0;
#pragma omp simd reduction(+ : s0, s1, s2)
  for (std::size_t i = b; i < e; ++i) {
    s0 += sx[i];
    s1 += sy[i];
    s2 += sz[i];
  }
  sum[0] = s0;
  sum[1] = s1;
  sum[2] = s2;
}

void NeighborList::predicted_reference(double m[3]) const {
  for (int k = 0; k < 3; ++k) m[k] = centre[k] + mean_step[k];
}

void NeighborList::advance_reference(const double* block_sums, int blocks, const double lo[3],
                                     const double hi[3]) {
  double m[3];
  mean_displacement(block_sums, blocks, m);
  for (int k = 0; k < 3; ++k) {
    mean_step[k] = m[k] - mean_disp[k];
    mean_disp[k] = m[k];
    centre[k] = lo[k] <= hi[k] ? 0.5 * (lo[k] + hi[k]) : m[k];  // no particles: no box
  }
}

void NeighborList::mean_displacement(const double* block_sums, int blocks, double mean[3]) const {
  mean[0] = mean[1] = mean[2] = 0.0;
  for (int u = 0; u < blocks; ++u)
    for (int k = 0; k < 3; ++k) mean[k] += block_sums[3 * static_cast<std::size_t>(u) + k];
  for (int k = 0; k < 3; ++k) mean[k] /= static_cast<double>(disp_x.size());
}

double NeighborList::max_deviation2(std::size_t b, std::size_t e, const double mean[3]) const {
  const double *__restrict sx = disp_x.data(), *__restrict sy = disp_y.data(),
               *__restrict sz = disp_z.data();
  const double m0 = mean[0], m1 = mean[1], m2 = mean[2];
  double w = 0.0;
#pragma omp simd reduction(max : w)
  for (std::size_t i = b; i < e; ++i) {
    const double dx = sx[i] - m0, dy = sy[i] - m1, dz = sz[i] - m2;
    w = std::max(w, dx * dx + dy * dy + dz * dz);
  }
  return w;
}

void NeighborList::export_history(std::vector<ContactHistoryEntry>& out) const {
  // In original indices, ordered by (id i, id j): independent of how the particles are stored.
  const std::size_t n = particles();
  for (std::size_t u = 0; u < n; ++u) {
    const auto i = static_cast<std::size_t>(slot_of[u]);
    for (std::size_t q = row_start[i]; q < row_start[i + 1]; ++q)
      if (xi_x[q] != 0.0 || xi_y[q] != 0.0 || xi_z[q] != 0.0) {
        ContactHistoryEntry e;
        e.i = static_cast<std::int64_t>(u);
        e.j = pid[q];
        e.xi[0] = xi_x[q];
        e.xi[1] = xi_y[q];
        e.xi[2] = xi_z[q];
        out.push_back(e);
      }
  }
}

void NeighborList::import_history(const std::vector<ContactHistoryEntry>& in) {
  const std::size_t n = particles();
  std::fill(xi_x.begin(), xi_x.end(), 0.0);
  std::fill(xi_y.begin(), xi_y.end(), 0.0);
  std::fill(xi_z.begin(), xi_z.end(), 0.0);
  for (const auto& e : in) {
    if (e.j < 0) continue;  // wall entries belong to the walls
    if (e.i < 0 || e.j <= e.i || static_cast<std::size_t>(e.j) >= n) {
      std::ostringstream m;
      m << "contact history entry (" << e.i << ", " << e.j << ") does not name a pair i < j < "
        << n;
      throw InputError(m.str());
    }
    const auto i = static_cast<std::size_t>(slot_of[static_cast<std::size_t>(e.i)]);
    const auto b = pid.begin() + static_cast<std::ptrdiff_t>(row_start[i]);
    const auto en = pid.begin() + static_cast<std::ptrdiff_t>(row_start[i + 1]);
    const auto it = std::lower_bound(b, en, static_cast<std::int32_t>(e.j));
    if (it == en || *it != e.j) {
      std::ostringstream m;
      m << "contact history entry (" << e.i << ", " << e.j
        << ") is not a neighbour pair of the stored positions";
      throw InputError(m.str());
    }
    const auto q = static_cast<std::size_t>(it - pid.begin());
    xi_x[q] = e.xi[0];
    xi_y[q] = e.xi[1];
    xi_z[q] = e.xi[2];
  }
  touch_from_springs();
}

void NeighborList::touch_from_springs() {
  const std::size_t np = partner.size(), n = particles();
  resize_with_room(touch, np);
  contacts_of.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t q = row_start[i]; q < row_start[i + 1]; ++q) {
      const bool on = xi_x[q] != 0.0 || xi_y[q] != 0.0 || xi_z[q] != 0.0;
      touch[q] = on ? 1 : 0;
      if (!on) continue;
      ++contacts_of[i];
      ++contacts_of[static_cast<std::size_t>(partner[q])];
    }
}

}  // namespace chutewave
