#include "analysis/estimate_report.hpp"

#include <cmath>
#include <span>
#include <string>

#include "common/errors.hpp"
#include "common/number_text.hpp"

namespace chutewave::analysis {

namespace {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

nlohmann::json autocorrelation_json(const AutocorrelationTime& a, double dt) {
  return {{"tau", number(a.tau)},           {"tau_s", number(a.tau * dt)},
          {"tau_se", number(a.tau_se)},     {"window", a.window},
          {"window_found", a.window_found}, {"variance", number(a.variance)}};
}

nlohmann::json equilibration_json(const Equilibration& e, std::size_t first, double dt, double t0) {
  return {{"start", e.start},
          {"start_index", first + e.start},
          {"t_eq_s", number(e.t_eq_s)},
          {"t_eq", number(t0 + static_cast<double>(first) * dt + e.t_eq_s)},
          {"n_eff", number(e.n_eff)},
          {"tau", number(e.tau)},
          {"step", e.step},
          {"candidates", e.candidates},
          {"window_found", e.window_found}};
}

nlohmann::json wave_json(const Blocks& b, const BlockOptions& o) {
  nlohmann::json blocks = nlohmann::json::array();
  for (std::size_t k = 0; k < b.amplitude.size(); ++k)
    blocks.push_back({{"t_mid_s", b.t_mid[k]},
                      {"amplitude", b.amplitude[k]},
                      {"frequency_hz", number(b.frequency[k])}});
  return {{"block_s", b.block_s},
          {"block_samples", b.block_samples},
          {"min_blocks", o.min_blocks},
          {"amplitude", estimate_json(amplitude_estimate(b, o))},
          {"log_amplitude_trend_per_s", estimate_json(log_amplitude_trend(b, o))},
          {"frequency_hz", estimate_json(frequency_estimate(b, o))},
          {"blocks", blocks}};
}

}  // namespace

nlohmann::json estimate_json(const Estimate& e) {
  return {{"value", number(e.value)},
          {"standard_error", number(e.standard_error)},
          {"half_width", number(e.half_width)},
          {"lower", number(e.lower())},
          {"upper", number(e.upper())},
          {"confidence", e.confidence},
          {"dof", number(e.dof)},
          {"n", e.n},
          {"n_eff", number(e.n_eff)},
          {"tau", number(e.tau)},
          {"tau_s", number(e.tau_s)},
          {"check_standard_error", number(e.check_standard_error)},
          {"enough", e.enough},
          {"reason", e.reason}};
}

nlohmann::json estimate_report(const SeriesInput& s, const EstimateRequest& r) {
  const std::size_t total = s.x.size();
  if (r.first >= total)
    throw InputError("--first " + std::to_string(r.first) + ": outside " + s.source + " (" +
                     std::to_string(total) + " samples)");
  const std::size_t count = r.count.value_or(total - r.first);
  if (count > total - r.first)
    throw InputError("--count " + std::to_string(count) + ": runs past the end of " + s.source +
                     " (" + std::to_string(total - r.first) + " samples from --first " +
                     std::to_string(r.first) + ")");
  if (count < 3)
    throw InputError(s.source + ": a span of " + std::to_string(count) +
                     " samples; the estimates need at least 3");
  const double block_samples = r.blocks.block_s / s.dt;
  if (!(std::llround(block_samples) >= 4))
    throw InputError("--block " + shortest_text(r.blocks.block_s) + ": a block holds " +
                     shortest_text(block_samples) + " samples of " + shortest_text(s.dt) +
                     " s; it needs at least 4");
  const std::span<const double> x = std::span(s.x).subspan(r.first, count);
  const double dt = s.dt;
  const AutocorrelationTime act = integrated_autocorrelation_time(x, r.estimators.window_c);
  const Blocks blocks = wave_blocks(x, dt, r.blocks);
  return {
      {"format", estimate_format},
      {"source", s.source},
      {"span",
       {{"first", r.first},
        {"count", count},
        {"n_samples", total},
        {"dt", dt},
        {"t_start", s.t0 + static_cast<double>(r.first) * dt}}},
      {"options",
       {{"window_c", r.estimators.window_c},
        {"min_n_eff", r.estimators.min_n_eff},
        {"confidence", r.estimators.confidence},
        {"check_batches", r.estimators.check_batches},
        {"block_s", r.blocks.block_s},
        {"min_blocks", r.blocks.min_blocks},
        {"equilibration_grid", r.equilibration.grid}}},
      {"autocorrelation", autocorrelation_json(act, dt)},
      {"mean", estimate_json(mean_estimate(x, dt, r.estimators))},
      {"slope_per_s", estimate_json(slope_estimate(x, dt, r.estimators))},
      {"equilibration",
       equilibration_json(detect_equilibration(x, dt, r.equilibration), r.first, dt, s.t0)},
      {"wave", wave_json(blocks, r.blocks)},
  };
}

}  // namespace chutewave::analysis
