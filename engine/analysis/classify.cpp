#include "analysis/classify.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/spectrum_file.hpp"
#include "chutewave_version.hpp"
#include "common/errors.hpp"
#include "common/wall_class.hpp"

namespace chutewave::analysis {

namespace {

double mean(const std::vector<double>& v, std::size_t first, std::size_t n) {
  double s = 0.0;
  for (std::size_t i = first; i < first + n; ++i) s += v[i];
  return s / static_cast<double>(n);
}

nlohmann::json criterion_json(const Criterion& c) {
  return {{"value", c.value},
          {"threshold", c.threshold},
          {"rule", c.rule},
          {"met", c.met},
          {"meaning", c.meaning}};
}

}  // namespace

Classification classify(const RunSeries& run, const AnalysisConfig& c, double dominant_hz) {
  Classification k;
  k.window = analysis_window(run.t, c, run.path);
  const std::size_t first = k.window.first, n = k.window.count;

  // Final window: the last final_window fraction of the analysis window (at least 3 samples,
  // which analysis_window guarantees).
  k.final_count = std::max<std::size_t>(
      3, static_cast<std::size_t>(std::llround(c.final_window * static_cast<double>(n))));
  k.final_count = std::min(k.final_count, n);
  k.final_first = first + n - k.final_count;
  k.final_t_start = run.t[k.final_first];
  k.mean_vy_final = mean(run.vel_y, k.final_first, k.final_count);
  k.slope_vy_final =
      fit_line(run.t.data() + k.final_first, run.vel_y.data() + k.final_first, k.final_count).slope;
  k.temperature_lo_final = mean(run.temperature_lo, k.final_first, k.final_count);
  k.temperature_hi_final = mean(run.temperature_hi, k.final_first, k.final_count);

  // Acceleration window: the last accel_window fraction of the analysis window (default all of
  // it). M d<v_y>/dt = -M g + (wall forces on the flow), so its mean slope is g times the share of
  // the weight the walls do not carry, integrated over every step (the sampled wall forces are
  // single steps, 1 ms apart). A held flow's mean speed wanders; over a window of duration T a
  // wander of size dv shows as a slope of about dv / T, so the window is as long as the run allows.
  k.accel_count = std::max<std::size_t>(
      3, static_cast<std::size_t>(std::llround(c.accel_window * static_cast<double>(n))));
  k.accel_count = std::min(k.accel_count, n);
  k.accel_first = first + n - k.accel_count;
  k.accel_t_start = run.t[k.accel_first];
  k.slope_vy_accel =
      fit_line(run.t.data() + k.accel_first, run.vel_y.data() + k.accel_first, k.accel_count).slope;

  const double sqrt_gd = std::sqrt(run.g * run.d);
  // Flow is along -y (docs/design.md §2), so the flow speeds up when v_y decreases.
  Criterion accel{"accelerated",
                  -k.slope_vy_accel / run.g,
                  c.accel_slope,
                  "value > threshold",
                  "-d<v_y>/dt over the acceleration window (analysis.accel_window), in g: the "
                  "share of the weight the walls do not carry (threshold: analysis.accel_slope)",
                  false};
  accel.met = accel.value > accel.threshold;
  Criterion jam{"jammed",
                std::abs(k.mean_vy_final) / sqrt_gd,
                c.jammed_speed,
                "value < threshold",
                "|<v_y>| over the final window, in sqrt(g d) (threshold: analysis.jammed_speed)",
                false};
  jam.met = jam.value < jam.threshold;

  // Oscillation, from the amplitude history: the dominant peak of each successive window. The
  // strongest window must show a clear oscillation (prominent peak, enough periods, amplitude);
  // it is sustained if the last window still shows a clear peak whose amplitude is above the
  // threshold and has kept decay_ratio of the largest earlier one.
  // A short record gets fewer parts (down to 2) so that each can still hold min_periods periods
  // of the dominant frequency of the whole window.
  const double span = k.window.t_end - k.window.t_start;
  k.parts = c.windows;
  if (dominant_hz > 0.0) {
    const double fit = std::floor(dominant_hz * span / c.min_periods);
    k.parts = static_cast<int>(std::clamp(fit, 2.0, static_cast<double>(c.windows)));
  }
  k.windows = window_peaks(run.t.data() + first, run.com_z.data() + first, n, k.parts, c.window,
                           c.pad_factor);
  std::size_t strongest = 0;
  double a_max_earlier = 0.0;
  for (std::size_t i = 0; i < k.windows.size(); ++i) {
    if (k.windows[i].amplitude > k.windows[strongest].amplitude) strongest = i;
    if (i + 1 < k.windows.size()) a_max_earlier = std::max(a_max_earlier, k.windows[i].amplitude);
  }
  k.strongest_window = strongest;
  const WindowPeak& top = k.windows[strongest];
  const WindowPeak& end = k.windows.back();
  const double window_length = span / static_cast<double>(k.parts);

  Criterion prom{"strongest_part_prominence",
                 top.prominence,
                 c.min_prominence,
                 "value >= threshold",
                 "peak power / median power around it in the strongest part (threshold: "
                 "analysis.min_prominence)",
                 false};
  prom.met = top.peak_found && prom.value >= prom.threshold;
  Criterion periods{"periods_per_part",
                    top.frequency_hz * window_length,
                    c.min_periods,
                    "value >= threshold",
                    "periods of the strongest part's peak frequency in one part (threshold: "
                    "analysis.min_periods)",
                    false};
  periods.met = top.peak_found && periods.value >= periods.threshold;
  Criterion amp{"strongest_part_amplitude",
                top.amplitude / run.d,
                c.oscillation_amplitude,
                "value >= threshold",
                "z_COM amplitude of the strongest part, in d (threshold: "
                "analysis.oscillation_amplitude)",
                false};
  amp.met = amp.value >= amp.threshold;
  Criterion end_prom{"last_part_prominence",
                     end.prominence,
                     c.min_prominence,
                     "value >= threshold",
                     "peak power / median power around it in the last part (threshold: "
                     "analysis.min_prominence)",
                     false};
  end_prom.met = end.peak_found && end_prom.value >= end_prom.threshold;
  Criterion last{"last_part_amplitude",
                 end.amplitude / run.d,
                 c.oscillation_amplitude,
                 "value >= threshold",
                 "z_COM amplitude of the last part, in d (threshold: "
                 "analysis.oscillation_amplitude)",
                 false};
  last.met = last.value >= last.threshold;
  Criterion ratio{"amplitude_ratio",
                  a_max_earlier > 0.0 ? end.amplitude / a_max_earlier : 0.0,
                  c.decay_ratio,
                  "value >= threshold",
                  "last-part amplitude / largest earlier one (threshold: analysis.decay_ratio)",
                  false};
  ratio.met = ratio.value >= ratio.threshold;

  const bool clear = prom.met && periods.met && amp.met;
  const bool sustained = end_prom.met && last.met && ratio.met;
  if (accel.met) {
    k.regime = "accelerated";
  } else if (jam.met) {
    k.regime = "jammed";
  } else if (clear && sustained) {
    k.regime = "oscillatory";
  } else if (clear) {
    k.regime = "decaying";
  } else {
    k.regime = "steady";
  }
  k.criteria = {accel, jam, prom, periods, amp, end_prom, last, ratio};
  return k;
}

namespace {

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
