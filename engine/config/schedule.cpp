#include "config/schedule.hpp"

#include <cmath>
#include <string>
#include <tuple>
#include <utility>

#include "analysis/spectrum.hpp"
#include "common/errors.hpp"
#include "common/number_text.hpp"

namespace chutewave {

namespace {

[[noreturn]] void out_of_range(const std::string& key, double value, const std::string& valid) {
  throw InputError(key + " = " + shortest_text(value) + " is out of range; valid: " + valid, key);
}

// The key that bounds a run's times: the longest it may go.
std::string last_key(const Config& c) { return c.time.settle ? "time.settle.max" : "time.t_end"; }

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
  s.last_step = s.n_steps;
  if (const auto& st = c.time.settle) {
    s.window_steps = steps(st->window, "time.settle.window");
    s.max_steps = steps(st->max, "time.settle.max");
    s.last_step = s.max_steps;
    // A window is judged on whole /series rows, so its ends must be sample steps.
    for (const auto& [key, n, value] :
         {std::tuple<const char*, std::uint64_t, double>{"time.t_end", s.n_steps, c.time.t_end},
          {"time.settle.window", s.window_steps, st->window}}) {
      if (n % s.sample_every_steps != 0) {
        throw InputError(std::string(key) + " = " + shortest_text(value) +
                             " is not a whole number of samples; valid with time.settle: a "
                             "multiple of output.sample_every = " +
                             shortest_text(c.output.sample_every),
                         key);
      }
    }
    // The first check, one window in, classifies the run so far: it must hold what the classifier
    // needs.
    const std::size_t need =
        analysis::min_analysis_samples(c.analysis.value_or(analysis::AnalysisConfig{}));
    const std::uint64_t held = s.window_steps / s.sample_every_steps + 1;
    if (held < need) {
      throw InputError("time.settle.window = " + shortest_text(st->window) + " holds " +
                           std::to_string(held) + " samples; valid: at least " +
                           std::to_string(need) + " samples of output.sample_every = " +
                           shortest_text(c.output.sample_every) + " (what the classifier needs)",
                       "time.settle.window");
    }
    if ((s.max_steps - s.n_steps) % s.window_steps != 0) {
      throw InputError("time.settle.max = " + shortest_text(st->max) +
                           " is not time.t_end plus a whole number of windows; valid: " +
                           shortest_text(c.time.t_end) + " + k * " + shortest_text(st->window) +
                           " s (k = 0, 1, 2, ...)",
                       "time.settle.max");
    }
  }
  const double t_last = c.time.t_last();
  if (const auto& w = c.output.profile_window) {
    const std::string key = "output.profile_window";
    if (!((*w)[0] >= 0.0 && (*w)[0] < (*w)[1] && (*w)[1] <= t_last)) {
      throw InputError(key + " = [" + shortest_text((*w)[0]) + ", " + shortest_text((*w)[1]) +
                           "] is not a window of the run; valid: 0 <= t0 < t1 <= " + last_key(c) +
                           " = " + shortest_text(t_last),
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
    if (!(t >= 0.0 && t <= t_last)) {
      out_of_range(key, t, "0 <= " + key + " <= " + last_key(c) + " = " + shortest_text(t_last));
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
