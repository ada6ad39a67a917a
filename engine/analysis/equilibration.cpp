#include "analysis/equilibration.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace chutewave::analysis {

Equilibration detect_equilibration(std::span<const double> x, double dt,
                                   const EquilibrationOptions& o) {
  const std::size_t n = x.size();
  if (n < 2)
    throw std::invalid_argument("detect_equilibration: needs at least 2 samples, got " +
                                std::to_string(n));
  if (o.grid < 1) throw std::invalid_argument("detect_equilibration: grid must be >= 1");
  Equilibration best;
  best.step = std::max<std::size_t>(1, (n + o.grid - 1) / o.grid);
  struct Candidate {
    std::size_t start;
    double n_eff, tau;
    bool window_found;
  };
  std::vector<Candidate> seen;
  double best_rel_se = 0.0;
  for (std::size_t t0 = 0; n - t0 >= 2; t0 += best.step) {
    const AutocorrelationTime a = integrated_autocorrelation_time(x.subspan(t0), o.window_c);
    const double tau = std::max(a.tau, 1.0);
    const double n_eff = static_cast<double>(n - t0) / tau;
    ++best.candidates;
    seen.push_back({t0, n_eff, tau, a.window_found});
    // A rest too short for Sokal's window has no tau to speak of; the first start is kept as the
    // answer of last resort.
    const bool better = a.window_found && (!best.window_found || n_eff > best.n_eff);
    if (t0 == 0 || better) {
      best.window_found = a.window_found;
      best.start = t0;
      best.n_eff = n_eff;
      best.tau = tau;
      best_rel_se = a.tau > 0.0 ? a.tau_se / a.tau : 0.0;
    }
    if (n - t0 < best.step + 2) break;
  }
  if (o.earliest && best.window_found) {
    const double floor = best.n_eff / (1.0 + best_rel_se);
    for (const Candidate& c : seen) {
      if (c.window_found && c.n_eff >= floor) {
        best.start = c.start;
        best.n_eff = c.n_eff;
        best.tau = c.tau;
        break;
      }
    }
  }
  best.t_eq_s = static_cast<double>(best.start) * dt;
  return best;
}

}  // namespace chutewave::analysis
