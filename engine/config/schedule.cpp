#include "config/schedule.hpp"

#include <cmath>
#include <string>

#include "common/errors.hpp"
#include "common/number_text.hpp"

namespace chutewave {

namespace {

[[noreturn]] void out_of_range(const std::string& key, double value, const std::string& valid) {
  throw InputError(key + " = " + shortest_text(value) + " is out of range; valid: " + valid, key);
}

}  // namespace

Schedule schedule(const Config& c) {
  Schedule s;
  const double dt = c.time.dt;
  const auto steps = [&](double interval, const std::string& key) -> std::uint64_t {
    const double n = std::round(interval / dt);
    if (n < 1.0) {
      throw InputError(key + " = " + shortest_text(interval) +
                           " is shorter than one step; valid: " + key +
                           " >= time.dt = " + shortest_text(dt),
                       key);
    }
    if (n > 9.0e18) out_of_range(key, interval, key + " / time.dt < 9e18 steps");
    return static_cast<std::uint64_t>(n);
  };
  s.n_steps = steps(c.time.t_end, "time.t_end");
  s.sample_every_steps = steps(c.output.sample_every, "output.sample_every");
  s.profile_every_steps = steps(c.output.profile_every, "output.profile_every");
  if (const auto& w = c.output.profile_window) {
    const std::string key = "output.profile_window";
    if (!((*w)[0] >= 0.0 && (*w)[0] < (*w)[1] && (*w)[1] <= c.time.t_end)) {
      throw InputError(key + " = [" + shortest_text((*w)[0]) + ", " + shortest_text((*w)[1]) +
                           "] is not a window of the run; valid: 0 <= t0 < t1 <= time.t_end = " +
                           shortest_text(c.time.t_end),
                       key);
    }
    s.profile_window_every_steps =
        steps(c.output.profile_window_every, "output.profile_window_every");
    s.profile_window_steps = {static_cast<std::uint64_t>(std::round((*w)[0] / dt)),
                              static_cast<std::uint64_t>(std::round((*w)[1] / dt))};
  }
  if (s.profile_every_steps % s.sample_every_steps != 0) {
    throw InputError("output.profile_every = " + shortest_text(c.output.profile_every) +
                         " is not a whole number of samples; valid: a multiple of "
                         "output.sample_every = " +
                         shortest_text(c.output.sample_every),
                     "output.profile_every");
  }
  for (std::size_t i = 0; i < c.output.snapshots.size(); ++i) {
    const std::string key = "output.snapshots[" + std::to_string(i) + "]";
    const double t = c.output.snapshots[i];
    if (!(t >= 0.0 && t <= c.time.t_end)) {
      out_of_range(key, t, "0 <= " + key + " <= time.t_end = " + shortest_text(c.time.t_end));
    }
    const auto n = static_cast<std::uint64_t>(std::round(t / dt));
    if (!s.snapshot_steps.empty() && n <= s.snapshot_steps.back()) {
      throw InputError(key + " = " + shortest_text(t) +
                           " is not after the previous snapshot (at step resolution); valid: "
                           "strictly increasing times at least time.dt apart",
                       key);
    }
    s.snapshot_steps.push_back(n);
  }
  return s;
}

}  // namespace chutewave
