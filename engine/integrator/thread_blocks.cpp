#include "integrator/thread_blocks.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace chutewave {

void ThreadBlocks::reset(std::size_t n, int nt) {
  const auto m = static_cast<std::size_t>(std::max(nt, 1));
  bound.resize(m + 1);
  for (std::size_t t = 0; t <= m; ++t) bound[t] = n * t / m;
  busy.assign(m, Busy{});
  window_steps = 0;
}

void ThreadBlocks::set_bounds(std::vector<std::size_t> bounds) {
  if (bounds.size() < 2 || bounds.front() != 0 || !std::is_sorted(bounds.begin(), bounds.end()))
    throw std::invalid_argument("ThreadBlocks::set_bounds: need 0 = b[0] <= b[1] <= ... <= n");
  busy.assign(bounds.size() - 1, Busy{});
  bound = std::move(bounds);
  window_steps = 0;
}

void ThreadBlocks::rebalance(int steps) {
  const std::size_t m = busy.size();
  if (m < 2) return;
  window_steps += steps;
  if (window_steps < period) return;
  window_steps = 0;
  const std::size_t n = bound.back();
  // Each block keeps at least a quarter of its equal share, so that a window spoilt by noise
  // cannot starve a thread.
  const std::size_t least = n / (4 * m);
  std::vector<double> rate(m);
  double total = 0.0;
  bool measured = least >= align;
  for (std::size_t t = 0; t < m; ++t) {
    const auto size = static_cast<double>(bound[t + 1] - bound[t]);
    measured = measured && busy[t].seconds > 0.0;
    rate[t] = measured ? size / busy[t].seconds : 0.0;
    total += rate[t];
    busy[t].seconds = 0.0;
  }
  if (!measured) return;
  double target = 0.0;  // where boundary t + 1 would give equal times
  for (std::size_t t = 0; t + 1 < m; ++t) {
    target += static_cast<double>(n) * rate[t] / total;
    const double now = static_cast<double>(bound[t + 1]);
    const double moved = now + gain * (target - now);
    auto b = static_cast<std::size_t>(std::llround(moved / align)) * align;
    b = std::clamp(b, bound[t] + least, n - (m - 1 - t) * least);
    bound[t + 1] = b;
  }
}

}  // namespace chutewave
