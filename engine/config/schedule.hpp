#pragma once
// A run's schedules in steps, from the config's times (time.*, output.*).
#include <array>
#include <cstdint>
#include <vector>

#include "config/config.hpp"

namespace chutewave {

// Step counts of a run: every schedule in the config converted once, the same way for the
// engine, checkpoints and tests (n = round(interval / dt)).
struct Schedule {
  std::uint64_t n_steps = 0;              // round(t_end / dt)
  std::uint64_t sample_every_steps = 0;   // /series rows
  std::uint64_t profile_every_steps = 0;  // /profiles windows (a multiple of sample_every_steps)
  // /profiles_window: the steps k0 <= k <= k1 with (k - k0) a multiple of every; none when
  // output.profile_window is absent (profile_window_every_steps = 0)
  std::array<std::uint64_t, 2> profile_window_steps{0, 0};
  std::uint64_t profile_window_every_steps = 0;
  std::vector<std::uint64_t> snapshot_steps;  // strictly increasing, each <= n_steps
};
// Throws InputError naming the key when an interval rounds to zero steps, profile_every is
// not a whole number of samples, or two snapshot times fall on the same step.
Schedule schedule(const Config& config);

}  // namespace chutewave
