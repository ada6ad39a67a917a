#include "analysis/metrics.hpp"

#include <cmath>

#include "analysis/estimate_report.hpp"
#include "analysis/spectrum_file.hpp"
#include "chutewave_version.hpp"
#include "common/errors.hpp"
#include "common/wall_class.hpp"

namespace chutewave::analysis {

namespace {

// A number, or null when it is not finite (an estimate the run has no data for).
nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json criterion_json(const Criterion& c) {
  return {{"value", number(c.value)}, {"lower", number(c.lower)},
          {"upper", number(c.upper)}, {"threshold", number(c.threshold)},
          {"rule", c.rule},           {"state", to_string(c.state)},
          {"best", c.best},           {"meaning", c.meaning}};
}

nlohmann::json doubles(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (const double x : v) a.push_back(number(x));
  return a;
}

// A wall's parameters from its run.h5 attribute (null when the file predates them).
nlohmann::json wall_params(const RunSeries& run, const std::string& text, const char* attr) {
  if (text.empty()) return nullptr;
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j["geometry"].is_string() ||
      !j["friction"].is_number()) {
    throw InputError(run.path + ": attribute " + attr +
                     " is not a JSON object with geometry and friction");
  }
  return j;
}

// The wall's class as a two-letter code: flat or bumpy, rough (friction > 0) or smooth. A named
// wall keeps its code (FR, BS); the parameters decide the others (FS, BR).
std::string wall_class(const std::string& kind, const nlohmann::json& params) {
  if (params.is_null()) return wall_code(kind);
  return std::string(
      wall_class_code(params["geometry"].get<std::string>(), params["friction"].get<double>()));
}

// The run.h5 initial_state attribute as an object; null for a random packing.
nlohmann::json initial_state_json(const RunSeries& run) {
  if (run.initial_state.empty()) return nullptr;
  nlohmann::json j = nlohmann::json::parse(run.initial_state, nullptr, false);
  if (j.is_discarded() || !j.is_object())
    throw InputError(run.path + ": attribute initial_state is not a JSON object");
  return j;
}

}  // namespace

nlohmann::json metrics_json(const RunSeries& run, const Spectrum& peak, const AnalysisConfig& c,
                            const Classification& k) {
  using nlohmann::json;
  json m;
  m["format"] = "chutewave-metrics/2";
  const json lo = wall_params(run, run.wall_lo_params, "wall_lo_params");
  const json hi = wall_params(run, run.wall_hi_params, "wall_hi_params");
  m["walls"] = wall_class(run.wall_lo, lo) + "-" + wall_class(run.wall_hi, hi);
  m["wall_lo"] = run.wall_lo;
  m["wall_hi"] = run.wall_hi;
  m["wall_lo_params"] = lo;
  m["wall_hi_params"] = hi;
  m["phi"] = run.phi_actual;
  m["phi_target"] = run.phi_target ? json(*run.phi_target) : json(nullptr);
  m["seed"] = run.seed;
  // Where the initial state came from (issue 21), so that a chain of runs traces back.
  m["initial_state"] = initial_state_json(run);
  m["regime"] = k.regime;
  m["decided"] = k.decided;
  m["open"] = k.open;
  // When the run ended, and whether it settled (null: a run without a settle rule, judged at
  // its fixed t_end); settle: the engine's record, checks included.
  m["t_end_s"] = run.t.empty() ? json(nullptr) : json(run.t.back());
  m["settled"] = run.settled ? json(*run.settled) : json(nullptr);
  m["settle"] = run.settle.empty() ? json(nullptr) : json::parse(run.settle);
  m["d"] = run.d;
  m["g"] = run.g;
  const RunEstimates& e = k.estimates;
  m["t_eq_s"] = k.window.t_eq_s;
  m["span"] = {{"t_start", k.window.t_start},
               {"t_end", k.window.t_end},
               {"n_samples", k.window.count},
               {"equilibration",
                {{"n_eff", k.window.eq_n_eff},
                 {"tau_samples", k.window.eq_tau},
                 {"candidate_step_samples", k.window.eq_step},
                 {"capped_at_half", k.window.eq_capped},
                 {"constant", k.window.eq_constant}}}};
  m["estimates"] = {{"accel_g", estimate_json(e.accel_g)},
                    {"accel_g_first_half", estimate_json(e.accel_g_halves[0])},
                    {"accel_g_second_half", estimate_json(e.accel_g_halves[1])},
                    {"mean_vy", estimate_json(e.mean_vy)},
                    {"speed", estimate_json(e.speed)},
                    {"amplitude_d", estimate_json(e.amplitude_d)},
                    {"amplitude_trend", estimate_json(e.amplitude_trend)},
                    {"frequency_hz", estimate_json(e.frequency_hz)},
                    {"scaled_frequency", estimate_json(e.scaled_frequency)},
                    {"temperature_lo", estimate_json(e.temperature_lo)},
                    {"temperature_hi", estimate_json(e.temperature_hi)}};
  m["collapsed_share"] = number(e.collapsed_share);
  std::vector<double> amp_d;
  for (const double a : e.blocks.amplitude) amp_d.push_back(a / run.d);
  std::vector<double> t_mid;
  for (const double tm : e.blocks.t_mid) t_mid.push_back(k.window.t_start + tm);
  m["blocks"] = {{"block_s", e.blocks.block_s},
                 {"t_mid", doubles(t_mid)},
                 {"amplitude_d", doubles(amp_d)},
                 {"frequency_hz", doubles(e.blocks.frequency)}};
  m["line"] = {{"peak_found", peak.peak_found},
               {"frequency_hz", peak.peak_found ? json(peak.frequency_hz) : json(nullptr)},
               {"amplitude_m", peak.amplitude},
               {"prominence", peak.peak_found ? json(peak.prominence) : json(nullptr)}};
  // The values the tables and figures read, from the estimates: a frequency only for a run with
  // a wave (oscillatory or decaying), the prominence of the whole span's line.
  const bool wave = k.regime == "oscillatory" || k.regime == "decaying";
  const bool f_known = wave && std::isfinite(e.frequency_hz.value);
  m["frequency_hz"] = f_known ? json(e.frequency_hz.value) : json(nullptr);
  m["scaled_frequency"] = f_known ? json(e.scaled_frequency.value) : json(nullptr);
  m["amplitude_m"] = std::isfinite(e.amplitude_d.value) ? e.amplitude_d.value * run.d : 0.0;
  m["prominence"] = peak.peak_found ? json(peak.prominence) : json(nullptr);
  m["mean_vy_final"] = e.mean_vy.value;
  m["slope_vy_accel"] = -e.accel_g.value * run.g;
  m["temperature_lo_final"] = e.temperature_lo.value;
  m["temperature_hi_final"] = e.temperature_hi.value;
  m["thresholds"] = {
      {"skip", c.skip},
      {"window", to_string(c.window)},
      {"pad_factor", c.pad_factor},
      {"min_n_eff", c.min_n_eff},
      {"block", c.block},
      {"min_blocks", c.min_blocks},
      {"accel_slope", c.accel_slope},
      {"jammed_speed", c.jammed_speed},
      {"min_prominence", c.min_prominence},
      {"oscillation_amplitude", c.oscillation_amplitude},
      {"decay_ratio", c.decay_ratio},
  };
  json crit = json::object();
  json order = json::array();
  for (const auto& cr : k.criteria) {
    crit[cr.name] = criterion_json(cr);
    order.push_back(cr.name);
  }
  m["criteria"] = crit;
  m["criteria_order"] = order;
  m["regime_rule"] =
      "each criterion met, not met or undecided as its 95 % interval lies on one side of its "
      "threshold or across it (or rests on too few independent samples); accelerated if "
      "criteria.accelerated; else jammed if criteria.jammed; else steady unless criteria.wave; "
      "else decaying if criteria.decaying, oscillatory if not. An undecided criterion takes the "
      "side of its value (best) and is named in open; decided when open is empty";
  m["provenance"] = {{"tool", "chute-analyze"},         {"engine_version", build::version},
                     {"git_commit", build::git_commit}, {"git_dirty", build::git_dirty},
                     {"compiler", build::compiler},     {"flags", build::flags}};
  return m;
}

}  // namespace chutewave::analysis
