#include "analysis/span.hpp"

#include <algorithm>
#include <span>
#include <sstream>

#include "analysis/equilibration.hpp"
#include "common/errors.hpp"

namespace chutewave::analysis {

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

}  // namespace

std::size_t min_analysis_samples(const AnalysisConfig&) { return 2 * min_window_samples; }

AnalysisWindow analysis_window(const std::vector<double>& t, const std::vector<double>& vel_y,
                               const AnalysisConfig& c, const std::string& where) {
  AnalysisWindow w;
  if (t.size() < 2 || vel_y.size() != t.size())
    throw InputError(where + ": series has " + std::to_string(t.size()) +
                     " samples, shorter than any analysis window");
  const double t0 = t.front();
  const double span = t.back() - t0;
  // Samples at t0 + skip exactly belong to the span; allow rounding of the sample times.
  const double earliest = t0 + c.skip - 1e-9 * span;
  const std::size_t skip_first =
      static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), earliest) - t.begin());
  const std::size_t rest = t.size() - std::min(skip_first, t.size());
  const std::size_t need = min_analysis_samples(c);
  if (rest < need) {
    throw InputError(where + ": series shorter than the analysis needs: /series/t spans " +
                     fmt(t0) + " .. " + fmt(t.back()) + " s (" + std::to_string(t.size()) +
                     " samples); analysis.skip = " + fmt(c.skip) + " s leaves " +
                     std::to_string(rest) + " samples, need at least " + std::to_string(need));
  }
  const std::span<const double> v(vel_y.data() + skip_first, rest);
  std::size_t start = 0;
  if (std::all_of(v.begin(), v.end(), [&](double x) { return x == v.front(); })) {
    w.eq_constant = true;  // nothing relaxes: a packing at rest
  } else {
    const double dt = span / static_cast<double>(t.size() - 1);
    EquilibrationOptions eo;
    eo.earliest = true;  // the earliest start as good as the best (equilibration.hpp)
    const Equilibration eq = detect_equilibration(v, dt, eo);
    start = eq.start;
    w.eq_n_eff = eq.n_eff;
    w.eq_tau = eq.tau;
    w.eq_step = eq.step;
    if (start > rest / 2) {
      start = rest / 2;
      w.eq_capped = true;
    }
  }
  w.first = skip_first + start;
  w.count = t.size() - w.first;
  w.t_start = t[w.first];
  w.t_end = t.back();
  w.skip_used = w.t_start - t0;
  w.t_eq_s = w.skip_used;
  return w;
}

}  // namespace chutewave::analysis
