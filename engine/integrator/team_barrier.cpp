#include "integrator/team_barrier.hpp"

#include <sched.h>

namespace chutewave {

void TeamBarrier::wait() {
  if (size <= 1) return;
  const unsigned now = generation.load(std::memory_order_acquire);
  // The last to arrive releases the others: its acquire-release add has seen every other
  // thread's add (and what each wrote before), and its release store of the generation passes
  // that on to the waiters' acquire loads. The count is back at zero before anyone leaves.
  if (arrived.fetch_add(1, std::memory_order_acq_rel) == size - 1) {
    arrived.store(0, std::memory_order_relaxed);
    generation.store(now + 1, std::memory_order_release);
    return;
  }
  for (int polls = 0; generation.load(std::memory_order_acquire) == now; ++polls) {
    if (polls < spins_before_yield)
      __builtin_ia32_pause();
    else
      sched_yield();
  }
}

}  // namespace chutewave
