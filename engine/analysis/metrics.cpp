#include "analysis/metrics.hpp"

#include "analysis/spectrum_file.hpp"
#include "chutewave_version.hpp"
#include "common/errors.hpp"
#include "common/wall_class.hpp"

namespace chutewave::analysis {

namespace {

nlohmann::json criterion_json(const Criterion& c) {
  return {{"value", c.value},
          {"threshold", c.threshold},
          {"rule", c.rule},
          {"met", c.met},
          {"meaning", c.meaning}};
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
  m["format"] = "chutewave-metrics/1";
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
  // When the run ended, and whether it settled (null: a run without a settle rule, judged at
  // its fixed t_end); settle: the engine's record, windows included.
  m["t_end_s"] = run.t.empty() ? json(nullptr) : json(run.t.back());
  m["settled"] = run.settled ? json(*run.settled) : json(nullptr);
  m["settle"] = run.settle.empty() ? json(nullptr) : json::parse(run.settle);
  m["d"] = run.d;
  m["g"] = run.g;
  if (peak.peak_found) {
    m["frequency_hz"] = peak.frequency_hz;
    m["scaled_frequency"] = scaled_frequency(peak.frequency_hz, run.d, run.g);
  } else {
    m["frequency_hz"] = nullptr;
    m["scaled_frequency"] = nullptr;
  }
  m["amplitude_m"] = peak.amplitude;
  m["prominence"] = peak.peak_found ? json(peak.prominence) : json(nullptr);
  m["mean_vy_final"] = k.mean_vy_final;
  m["slope_vy_final"] = k.slope_vy_final;
  m["slope_vy_accel"] = k.slope_vy_accel;
  m["temperature_lo_final"] = k.temperature_lo_final;
  m["temperature_hi_final"] = k.temperature_hi_final;

  json amps = json::array();
  for (const auto& w : k.windows)
    amps.push_back({{"t_start", w.t_start},
                    {"t_end", w.t_end},
                    {"frequency_hz", w.peak_found ? json(w.frequency_hz) : json(nullptr)},
                    {"amplitude_m", w.amplitude},
                    {"prominence", w.prominence}});
  m["window"] = {
      {"t_start", k.window.t_start},
      {"t_end", k.window.t_end},
      {"skip_used", k.window.skip_used},
      {"n_samples", k.window.count},
      {"final",
       {{"t_start", k.final_t_start}, {"t_end", k.window.t_end}, {"n_samples", k.final_count}}},
      {"accel",
       {{"t_start", k.accel_t_start}, {"t_end", k.window.t_end}, {"n_samples", k.accel_count}}},
      {"parts", amps},
      {"strongest_part", k.strongest_window},
      {"n_parts", k.parts},
  };
  m["thresholds"] = {
      {"skip", c.skip},
      {"skip_fraction", c.skip_fraction},
      {"window", to_string(c.window)},
      {"pad_factor", c.pad_factor},
      {"final_window", c.final_window},
      {"accel_window", c.accel_window},
      {"accel_slope", c.accel_slope},
      {"jammed_speed", c.jammed_speed},
      {"min_prominence", c.min_prominence},
      {"oscillation_amplitude", c.oscillation_amplitude},
      {"decay_ratio", c.decay_ratio},
      {"windows", c.windows},
      {"min_periods", c.min_periods},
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
      "accelerated if criteria.accelerated; else jammed if criteria.jammed; else oscillatory if "
      "strongest_part_prominence, periods_per_part, strongest_part_amplitude (a clear "
      "oscillation) and last_part_prominence, last_part_amplitude, amplitude_ratio (it is "
      "sustained) are all met; else decaying if the first three are met; else steady";
  m["provenance"] = {{"tool", "chute-analyze"},         {"engine_version", build::version},
                     {"git_commit", build::git_commit}, {"git_dirty", build::git_dirty},
                     {"compiler", build::compiler},     {"flags", build::flags}};
  return m;
}

}  // namespace chutewave::analysis
