#pragma once
// Contiguous blocks of particle slots, one per thread, sized from each thread's measured busy
// time. A step has barriers, and with equal blocks a thread on a slower core (a shared VM, a
// node with other jobs on it) keeps the others waiting at every one of them: on the 2-core
// benchmark VM one core ran 20-35 % slower than the other for minutes at a time. Moving a
// boundary changes which thread computes a particle, never what is computed, so results stay
// the same bit for bit (integrator/simulation.hpp, determinism). The blocks stay contiguous and
// move a little at a time: each thread keeps its particles in its own cache (dynamic chunks,
// which do not, measured slower).
#include <cstddef>
#include <vector>

namespace chutewave {

class ThreadBlocks {
 public:
  // Steps between two resizings, and how far a boundary moves toward its target at each: one
  // window's noise (a core descheduled for a millisecond) moves it only part of the way.
  static constexpr int period = 32;
  static constexpr double gain = 0.5;
  // Moved boundaries fall on multiples of 8 slots (64 bytes of a double array), so that no two
  // threads write to one cache line of a particle array, except where the quarter floor of
  // rebalance() holds a boundary. Systems too small for that keep equal blocks.
  static constexpr std::size_t align = 8;

  // Equal blocks of [0, n) for nt threads; resets the measurements.
  void reset(std::size_t n, int nt);
  // Given boundaries (tests: an uneven split), 0 = bounds[0] <= ... <= bounds[nt] = n.
  void set_bounds(std::vector<std::size_t> bounds);
  bool fits(std::size_t n, int nt) const {
    return static_cast<int>(bound.size()) == nt + 1 && bound.back() == n;
  }
  std::size_t begin(int t) const { return bound[static_cast<std::size_t>(t)]; }
  std::size_t end(int t) const { return bound[static_cast<std::size_t>(t) + 1]; }
  // Thread t spent `seconds` working on its block (barrier waits excluded). Called by thread t
  // only: one cache line per thread, so the threads do not contend for it.
  void add_busy(int t, double seconds) { busy[static_cast<std::size_t>(t)].seconds += seconds; }
  // Between steps, on one thread, after `steps` steps: every `period` steps, moves each boundary
  // toward the split at which every thread, at the rate measured over the window (slots per
  // busy second), would take the same time.
  void rebalance(int steps = 1);

 private:
  struct alignas(64) Busy {
    double seconds = 0.0;
  };
  std::vector<std::size_t> bound;  // nt + 1 boundaries, bound[0] = 0, bound[nt] = n
  std::vector<Busy> busy;
  int window_steps = 0;
};

}  // namespace chutewave
