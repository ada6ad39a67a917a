// Thread blocks (integrator/thread_blocks.hpp): equal at the start, then sized so that threads
// of unequal speed take equal times, within bounds, on 64-byte boundaries.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "integrator/thread_blocks.hpp"

namespace cw = chutewave;

namespace {

// One window of `period` steps in which thread t spends cost[t] seconds per slot of its block.
void run_window(cw::ThreadBlocks& b, const double* cost, int nt) {
  for (int k = 0; k < cw::ThreadBlocks::period; ++k) {
    for (int t = 0; t < nt; ++t)
      b.add_busy(t, cost[t] * static_cast<double>(b.end(t) - b.begin(t)));
    b.rebalance();
  }
}

}  // namespace

TEST(ThreadBlocks, StartEqual) {
  cw::ThreadBlocks b;
  b.reset(1001, 3);
  EXPECT_EQ(b.begin(0), 0u);
  EXPECT_EQ(b.end(0), 333u);
  EXPECT_EQ(b.end(1), 667u);
  EXPECT_EQ(b.end(2), 1001u);
  EXPECT_TRUE(b.fits(1001, 3));
  EXPECT_FALSE(b.fits(1001, 2));
  EXPECT_FALSE(b.fits(1000, 3));
}

TEST(ThreadBlocks, OneWindowMovesHalfwayTowardEqualTimes) {
  cw::ThreadBlocks b;
  b.reset(1000, 2);
  const double cost[2] = {1.0e-6, 2.0e-6};  // thread 1 twice as slow per slot
  run_window(b, cost, 2);
  // Equal times at 2/3 of the slots on thread 0 (666.7); halfway from 500 is 583.3, and the
  // nearest multiple of 8 is 584.
  EXPECT_EQ(b.end(0), 584u);
}

TEST(ThreadBlocks, ConvergesToEqualTimesOnAlignedBoundaries) {
  cw::ThreadBlocks b;
  b.reset(10000, 2);
  const double cost[2] = {1.3e-6, 1.0e-6};  // thread 0 on a core 30 % slower
  for (int w = 0; w < 20; ++w) run_window(b, cost, 2);
  const double equal_times = 10000.0 * 1.0 / (1.0 + 1.3);  // 4347.8 slots on thread 0
  EXPECT_LE(std::abs(static_cast<double>(b.end(0)) - equal_times), 8.0) << b.end(0);
  EXPECT_EQ(b.end(0) % cw::ThreadBlocks::align, 0u);
  EXPECT_EQ(b.end(1), 10000u);
}

TEST(ThreadBlocks, EqualSpeedsKeepEqualBlocks) {
  cw::ThreadBlocks b;
  b.reset(4096, 4);
  const double cost[4] = {1.0e-6, 1.0e-6, 1.0e-6, 1.0e-6};
  for (int w = 0; w < 5; ++w) run_window(b, cost, 4);
  for (int t = 0; t < 4; ++t) EXPECT_EQ(b.end(t) - b.begin(t), 1024u) << "thread " << t;
}

TEST(ThreadBlocks, ASlowThreadKeepsAQuarterOfItsShare) {
  cw::ThreadBlocks b;
  b.reset(1000, 2);
  const double cost[2] = {1.0e-6, 1.0e-3};  // thread 1 a thousand times slower
  for (int w = 0; w < 20; ++w) run_window(b, cost, 2);
  EXPECT_EQ(b.end(1) - b.begin(1), 125u);  // a quarter of 500
}

TEST(ThreadBlocks, NoMeasurementOrTinySystemKeepsTheSplit) {
  cw::ThreadBlocks b;
  b.reset(1000, 2);
  for (int k = 0; k < 3 * cw::ThreadBlocks::period; ++k) b.rebalance();  // no busy time
  EXPECT_EQ(b.end(0), 500u);
  cw::ThreadBlocks tiny;
  tiny.reset(40, 2);  // a quarter share is under 8 slots
  const double cost[2] = {1.0e-6, 5.0e-6};
  run_window(tiny, cost, 2);
  EXPECT_EQ(tiny.end(0), 20u);
}

TEST(ThreadBlocks, SetBoundsChecksThem) {
  cw::ThreadBlocks b;
  b.set_bounds({0, 10, 100});
  EXPECT_EQ(b.end(0), 10u);
  EXPECT_TRUE(b.fits(100, 2));
  EXPECT_THROW(b.set_bounds({1, 10, 100}), std::invalid_argument);
  EXPECT_THROW(b.set_bounds({0, 50, 10}), std::invalid_argument);
  EXPECT_THROW(b.set_bounds({0}), std::invalid_argument);
}
