// The barrier between the phases of a step (integrator/team_barrier.hpp): no thread passes it
// before all have arrived, and each sees what the others wrote before it, round after round.
#include <gtest/gtest.h>
#include <omp.h>

#include <vector>

#include "integrator/team_barrier.hpp"

namespace cw = chutewave;

TEST(TeamBarrier, EveryThreadSeesEveryWriteOfTheRoundBefore) {
  const int nt = 3, rounds = 2000;
  cw::TeamBarrier barrier;
  barrier.reset(nt);
  std::vector<int> slot(nt, -1);  // thread t writes its round number; the others read it
  int stale = 0;
#pragma omp parallel num_threads(nt) reduction(+ : stale)
  {
    const int t = omp_get_thread_num();
    for (int r = 0; r < rounds; ++r) {
      slot[static_cast<std::size_t>(t)] = r;
      barrier.wait();
      for (int u = 0; u < nt; ++u) stale += slot[static_cast<std::size_t>(u)] != r;
      barrier.wait();  // nobody writes round r + 1 before everyone has read round r
    }
  }
  EXPECT_EQ(stale, 0) << "a thread read a slot of another round: it passed the barrier early";
}

TEST(TeamBarrier, OneThreadDoesNotWait) {
  cw::TeamBarrier barrier;
  barrier.reset(1);
  for (int r = 0; r < 10; ++r) barrier.wait();  // returns at once, or the test hangs
}
