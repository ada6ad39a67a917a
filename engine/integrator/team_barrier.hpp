#pragma once
// The barrier between the phases of a step (Simulation::run_steps), in place of OpenMP's. How a
// thread waits decides the speed of a 2-thread run more than anything it computes: libgomp's
// waiter spins GOMP_SPINCOUNT polls and then sleeps in the kernel, and on a shared VM the
// wake-up took so long that with the short spin chute used to set (GOMP_SPINCOUNT=3000) 3000
// steps at phi 0.35 took 3.2 s on 2 threads against 2.3 s on 1. Spinning without end instead
// starves the thread being waited for when the machine has fewer free cores than threads. This
// barrier spins a little, then yields the core at every poll: when nothing else wants the core, a
// yield returns at once and the wait stays a spin; when something does, it runs.
#include <atomic>

namespace chutewave {

class TeamBarrier {
 public:
  // Polls with a pause instruction before the first yield (about 10-50 us).
  static constexpr int spins_before_yield = 1000;

  // For a team of n threads; not while any thread waits.
  void reset(int n) {
    size = n;
    arrived.store(0, std::memory_order_relaxed);
  }
  // Returns when all n threads have called it. What each thread wrote before is visible to all
  // after.
  void wait();

 private:
  int size = 1;
  alignas(64) std::atomic<int> arrived{0};
  alignas(64) std::atomic<unsigned> generation{0};
};

}  // namespace chutewave
