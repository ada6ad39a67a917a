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
  std::vector<std::uint64_t> snapshot_steps;  // strictly increasing, each <= last_step
  // time.settle: window length and the longest run in steps (both 0 without settle). Window
  // boundaries are the steps n_steps + k window_steps (k any integer) that hold two whole windows.
  std::uint64_t window_steps = 0;
  std::uint64_t max_steps = 0;
  // The last step the run may reach: max_steps with settle, else n_steps.
  std::uint64_t last_step = 0;
};
// Throws InputError naming the key when an interval rounds to zero steps, profile_every is
// not a whole number of samples, two snapshot times fall on the same step, or (settle) t_end
// or the window is not a whole number of samples, or max - t_end not a whole number of windows.
Schedule schedule(const Config& config);

}  // namespace chutewave
