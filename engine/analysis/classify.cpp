#include "analysis/classify.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "common/errors.hpp"

namespace chutewave::analysis {

namespace {

// The estimate of a constant series (a packing at rest): exact, with every sample independent.
Estimate exact(double value, std::size_t n, double min_n_eff) {
  Estimate e = make_estimate(value, 0.0, static_cast<double>(n) - 1.0, n, 1.0, 0.0, min_n_eff);
  e.half_width = 0.0;
  return e;
}

bool constant(std::span<const double> x) {
  return std::all_of(x.begin(), x.end(), [&](double v) { return v == x.front(); });
}

Estimate mean_of(std::span<const double> x, double dt, const EstimatorOptions& o) {
  return constant(x) ? exact(x.front(), x.size(), o.min_n_eff) : mean_estimate(x, dt, o);
}

Estimate slope_of(std::span<const double> x, double dt, const EstimatorOptions& o) {
  return constant(x) ? exact(0.0, x.size(), o.min_n_eff) : slope_estimate(x, dt, o);
}

// An estimate in other units: value and error times k (k > 0).
Estimate scaled(Estimate e, double k) {
  e.value *= k;
  e.standard_error *= k;
  e.half_width *= k;
  e.check_standard_error *= k;
  return e;
}

// |x| of an estimate of x, with the same error (a lower bound below zero is harmless: the jammed
// test reads the upper bound, and the lower one only against a positive threshold).
Estimate magnitude(Estimate e) {
  e.value = std::abs(e.value);
  return e;
}

// Batch estimates, for spans too short for the lag-window error (a few tau: Sokal's window then
// holds more than the series allows, or no window at all when the residuals about one line are
// no stationary noise, as in a fall whose speed curves while the walls' drag changes): the span in
// 2 analysis.min_blocks equal batches (nonoverlapping batch means, Schmeiser 1982). The mean is
// the mean of the batch means with the error of their scatter on B - 1 degrees of freedom; the
// slope the least-squares line through the batch means against the batches' centres, with the
// error of their residuals on B - 2 (the slope of each batch's own line, averaged, would rest on
// within-batch slopes whose error grows as batch^-3/2: B times the error of the line through the
// means). They are decided only when the samples about each batch's own line are min_n_eff times
// their correlation time (n / tau of those residuals): a batch then spans at least min_n_eff / B
// of that tau, which a wander slower than a batch lowers, so the means' scatter may still be
// short (measured: 93 % coverage at batches of 2 tau, classify_test.cpp).
struct Batches {
  std::vector<double> centres, means, residuals;  // centres: seconds from the span's start
  double batch_s = 0.0;
};

Batches batches(std::span<const double> x, double dt, const AnalysisConfig& c) {
  Batches b;
  const std::size_t nb = 2 * static_cast<std::size_t>(c.min_blocks);
  const std::size_t len = x.size() / nb;
  if (len < 4) return b;
  b.batch_s = static_cast<double>(len) * dt;
  std::vector<double> t(len);
  for (std::size_t i = 0; i < len; ++i) t[i] = static_cast<double>(i) * dt;
  for (std::size_t k = 0; k < nb; ++k) {
    const double* y = x.data() + k * len;
    const Line l = fit_line(t.data(), y, len);
    b.centres.push_back((static_cast<double>(k * len) + 0.5 * static_cast<double>(len - 1)) * dt);
    double m = 0.0;
    for (std::size_t i = 0; i < len; ++i) {
      m += y[i];
      b.residuals.push_back(y[i] - l.intercept - l.slope * t[i]);
    }
    b.means.push_back(m / static_cast<double>(len));
  }
  return b;
}

// An estimate from the batches: `value` and its standard error on `dof`, gated by the n_eff of
// the samples about the batches' own lines.
Estimate gated_batch_estimate(double value, double se, double dof, const Batches& b, std::size_t n,
                              const AnalysisConfig& c) {
  const bool quiet = std::all_of(b.residuals.begin(), b.residuals.end(),
                                 [&](double r) { return r == b.residuals.front(); });
  const double tau = quiet ? 1.0 : std::max(1.0, integrated_autocorrelation_time(b.residuals).tau);
  Estimate e = make_estimate(value, se, dof, n, tau, Estimate::nan, c.min_n_eff);
  if (!e.enough && e.reason.empty())
    e.reason = "n_eff = " + std::to_string(e.n_eff) +
               " < analysis.min_n_eff = " + std::to_string(c.min_n_eff) + " about the " +
               std::to_string(b.means.size()) + " batches' own lines";
  return e;
}

Estimate batch_mean_estimate(const Batches& b, std::size_t n, const AnalysisConfig& c) {
  const std::size_t nb = b.means.size();
  if (nb < 2) return Estimate{};
  double mean = 0.0, ss = 0.0;
  for (const double v : b.means) mean += v;
  mean /= static_cast<double>(nb);
  for (const double v : b.means) ss += (v - mean) * (v - mean);
  const double se = std::sqrt(ss / static_cast<double>(nb - 1) / static_cast<double>(nb));
  return gated_batch_estimate(mean, se, static_cast<double>(nb - 1), b, n, c);
}

Estimate batch_slope_estimate(const Batches& b, std::size_t n, const AnalysisConfig& c) {
  const std::size_t nb = b.means.size();
  if (nb < 3) return Estimate{};
  const Line l = fit_line(b.centres.data(), b.means.data(), nb);
  double tm = 0.0;
  for (const double t : b.centres) tm += t;
  tm /= static_cast<double>(nb);
  double ss = 0.0, stt = 0.0;
  for (std::size_t k = 0; k < nb; ++k) {
    const double r = b.means[k] - l.intercept - l.slope * b.centres[k];
    ss += r * r;
    stt += (b.centres[k] - tm) * (b.centres[k] - tm);
  }
  const double se = std::sqrt(ss / static_cast<double>(nb - 2) / stt);
  return gated_batch_estimate(l.slope, se, static_cast<double>(nb - 2), b, n, c);
}

// The lag-window estimate, or the batch one where the span is too short for it.
Estimate with_batches(Estimate lag, Estimate batch, double dt) {
  if (lag.enough) return lag;
  if (!std::isfinite(batch.half_width)) return lag;
  batch.tau_s = batch.tau * dt;
  return batch;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// A criterion's state: met when its whole interval lies on the met side of the threshold, not met
// when it lies wholly on the other side, undecided when it straddles the threshold or the
// estimate rests on too few independent samples. `above`: met means value > threshold.
Criterion judge(std::string name, const Estimate& e, double threshold, bool above,
                std::string meaning) {
  Criterion c;
  c.name = std::move(name);
  c.value = e.value;
  c.lower = e.lower();
  c.upper = e.upper();
  c.threshold = threshold;
  c.rule = above ? "interval above threshold" : "interval below threshold";
  c.meaning = std::move(meaning);
  c.best = above ? e.value > threshold : e.value < threshold;
  const bool lower_clear = c.lower > threshold, upper_clear = c.upper < threshold;
  if (!e.enough || !std::isfinite(e.value)) {
    c.state = CriterionState::undecided;
  } else if (above) {
    c.state = lower_clear ? CriterionState::met
                          : (upper_clear ? CriterionState::not_met : CriterionState::undecided);
  } else {
    c.state = upper_clear ? CriterionState::met
                          : (lower_clear ? CriterionState::not_met : CriterionState::undecided);
  }
  return c;
}

bool outcome(const Criterion& c) {
  return c.state == CriterionState::undecided ? c.best : c.state == CriterionState::met;
}

}  // namespace

const char* to_string(CriterionState s) {
  switch (s) {
    case CriterionState::met:
      return "met";
    case CriterionState::not_met:
      return "not met";
    case CriterionState::undecided:
      return "undecided";
  }
  return "undecided";
}

RunEstimates estimate_run(const RunSeries& run, const AnalysisConfig& c, const AnalysisWindow& w) {
  RunEstimates e;
  const std::size_t first = w.first, n = w.count;
  const double dt = (run.t.back() - run.t.front()) / static_cast<double>(run.t.size() - 1);
  if (std::llround(c.block / dt) < 4)
    throw InputError(run.path + ": analysis.block = " + std::to_string(c.block) + " s holds " +
                     std::to_string(std::llround(c.block / dt)) + " samples of " +
                     std::to_string(dt) + " s; valid: at least 4 samples a block");
  EstimatorOptions o;
  o.min_n_eff = c.min_n_eff;
  const std::span<const double> vy(run.vel_y.data() + first, n);
  const double sqrt_gd = std::sqrt(run.g * run.d);
  // The mean flow's acceleration is the slope of <v_y>: M d<v_y>/dt = -M g + (wall forces), so
  // -slope / g is the share of the weight the walls do not carry, over the whole span after the
  // transient (a one-second episode inside a held state widens the interval, it is no fall).
  const auto accel_of = [&](std::span<const double> x, const Batches& bx) {
    Estimate a = scaled(with_batches(slope_of(x, dt, o), batch_slope_estimate(bx, x.size(), c), dt),
                        1.0 / run.g);
    a.value = -a.value;
    return a;
  };
  const Batches bv = batches(vy, dt, c);
  e.accel_g = accel_of(vy, bv);
  const std::span<const double> first_half = vy.first(n / 2), second_half = vy.subspan(n / 2);
  e.accel_g_halves = {accel_of(first_half, batches(first_half, dt, c)),
                      accel_of(second_half, batches(second_half, dt, c))};
  e.mean_vy = with_batches(mean_of(vy, dt, o), batch_mean_estimate(bv, n, c), dt);
  e.speed = scaled(magnitude(e.mean_vy), 1.0 / sqrt_gd);
  for (auto [series, out] : {std::pair{&run.temperature_lo, &e.temperature_lo},
                             std::pair{&run.temperature_hi, &e.temperature_hi}}) {
    const std::span<const double> x(series->data() + first, n);
    const Batches bt = batches(x, dt, c);
    *out = with_batches(mean_of(x, dt, o), batch_mean_estimate(bt, n, c), dt);
  }

  BlockOptions b;
  b.block_s = c.block;
  b.min_blocks = c.min_blocks;
  b.window = c.window;
  b.pad_factor = c.pad_factor;
  const std::span<const double> z(run.com_z.data() + first, n);
  e.blocks = wave_blocks(z, dt, b);
  e.amplitude_d = scaled(amplitude_estimate(e.blocks, b), 1.0 / run.d);
  e.amplitude_trend = log_amplitude_trend(e.blocks, b);
  // The wave's frequency where it waves: a block in which it had collapsed shows the noise's.
  Blocks waving = e.blocks;
  if (!e.blocks.amplitude.empty()) {
    const double cut = c.decay_ratio * median(e.blocks.amplitude);
    waving.t_mid.clear();
    waving.amplitude.clear();
    waving.frequency.clear();
    for (std::size_t i = 0; i < e.blocks.amplitude.size(); ++i) {
      if (e.blocks.amplitude[i] < cut) continue;
      waving.t_mid.push_back(e.blocks.t_mid[i]);
      waving.amplitude.push_back(e.blocks.amplitude[i]);
      waving.frequency.push_back(e.blocks.frequency[i]);
    }
    e.collapsed_share = 1.0 - static_cast<double>(waving.amplitude.size()) /
                                  static_cast<double>(e.blocks.amplitude.size());
  }
  e.frequency_hz = frequency_estimate(waving, b);
  e.scaled_frequency = scaled(e.frequency_hz, std::sqrt(run.d / run.g));
  return e;
}

Classification decide(const RunEstimates& e, const Spectrum& line, const AnalysisWindow& w,
                      const RunSeries& run, const AnalysisConfig& c) {
  Classification k;
  k.window = w;
  k.estimates = e;
  k.line = line;
  Criterion accel =
      judge("accelerated", e.accel_g, c.accel_slope, true,
            "-d<v_y>/dt over the analysed span, in g: the share of the weight the walls do not "
            "carry (threshold: analysis.accel_slope); met only when each half of the span falls "
            "too (a collapse of a few seconds inside a held state is no sustained fall)");
  // A sustained fall falls throughout: the span's interval above the threshold and each half's.
  // A held state's collapse into free fall for a few seconds, which the wave then brakes, lifts
  // a short span's slope clear of the threshold while the half before it is held.
  if (accel.state == CriterionState::met)
    for (const Estimate& h : e.accel_g_halves)
      if (!(h.enough && h.lower() > c.accel_slope)) accel.state = CriterionState::undecided;
  const Criterion jam = judge("jammed", e.speed, c.jammed_speed, false,
                              "|<v_y>| over the analysed span, in sqrt(g d) (threshold: "
                              "analysis.jammed_speed)");
  // A wave: a clear line in the whole span's spectrum (prominence >= analysis.min_prominence) at a
  // frequency the blocks resolve, whatever its amplitude, so that a small sustained wave near the
  // onset is not forced to `steady` by an absolute amplitude cut. No wave: no such line, and the
  // block amplitude's interval below analysis.oscillation_amplitude. Anything else (a large
  // motion without a clear line, or a line the blocks cannot resolve yet) is open.
  Criterion wave = judge("wave", e.amplitude_d, c.oscillation_amplitude, true,
                         "a prominent z_COM line (prominence >= analysis.min_prominence) at a "
                         "frequency the blocks resolve; value: the mean block amplitude, in d "
                         "(no wave: below analysis.oscillation_amplitude without such a line)");
  // The blocks resolve the line: it gives each block main-lobe + 1 periods (a line closer to zero
  // frequency lies in a detrended block's DC lobe), and the blocks' mean frequency is its own.
  const bool resolved =
      line.peak_found && line.frequency_hz * c.block >= main_lobe_half_width(c.window) + 1.0 &&
      e.frequency_hz.enough &&
      std::abs(e.frequency_hz.value - line.frequency_hz) <= 0.25 * line.frequency_hz;
  const bool clear_line = resolved && line.prominence >= c.min_prominence;
  wave.best = clear_line;
  if (clear_line)
    wave.state = CriterionState::met;
  else if (e.amplitude_d.enough && wave.upper < wave.threshold)
    wave.state = CriterionState::not_met;
  else
    wave.state = CriterionState::undecided;
  // Decay: the amplitude would fall to analysis.decay_ratio of itself within the analysed span.
  const double span_s = w.t_end - w.t_start;
  const double rate = span_s > 0.0 ? std::log(c.decay_ratio) / span_s : 0.0;
  const Criterion decay =
      judge("decaying", e.amplitude_trend, rate, false,
            "d ln(block amplitude)/dt, 1/s; threshold ln(analysis.decay_ratio) / the span: the "
            "wave falls to decay_ratio of itself within the analysed span");

  k.criteria = {accel, jam, wave, decay};
  // The classifier's order; an undecided criterion takes the side of its value and stays open.
  const auto on_path = [&](const Criterion& cr) {
    if (cr.state == CriterionState::undecided) k.open.push_back(cr.name);
    return outcome(cr);
  };
  if (on_path(accel)) {
    k.regime = "accelerated";
  } else if (on_path(jam)) {
    k.regime = "jammed";
  } else if (!on_path(wave)) {
    k.regime = "steady";
  } else {
    k.regime = on_path(decay) ? "decaying" : "oscillatory";
  }
  k.decided = k.open.empty();
  (void)run;
  return k;
}

Classification classify(const RunSeries& run, const AnalysisConfig& c, const Spectrum& line) {
  const AnalysisWindow w = analysis_window(run.t, run.vel_y, c, run.path);
  return decide(estimate_run(run, c, w), line, w, run, c);
}

Classification classify(const RunSeries& run, const AnalysisConfig& c) {
  const AnalysisWindow w = analysis_window(run.t, run.vel_y, c, run.path);
  const double dt = (run.t.back() - run.t.front()) / static_cast<double>(run.t.size() - 1);
  const Spectrum line =
      compute_spectrum(run.com_z.data() + w.first, w.count, dt, c.window, c.pad_factor);
  return decide(estimate_run(run, c, w), line, w, run, c);
}

}  // namespace chutewave::analysis
