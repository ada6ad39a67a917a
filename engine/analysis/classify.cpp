#include "analysis/classify.hpp"

#include <algorithm>
#include <cmath>

namespace chutewave::analysis {

namespace {

double mean(const std::vector<double>& v, std::size_t first, std::size_t n) {
  double s = 0.0;
  for (std::size_t i = first; i < first + n; ++i) s += v[i];
  return s / static_cast<double>(n);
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

}  // namespace chutewave::analysis
