#include "settle/settle.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "analysis/classify.hpp"
#include "analysis/spectrum.hpp"
#include "common/errors.hpp"

namespace chutewave {

namespace {

// Regimes whose windows also compare amplitude and frequency.
bool oscillates(const std::string& regime) {
  return regime == "oscillatory" || regime == "decaying";
}

double relative_difference(double a, double b) {
  const double top = std::max(std::abs(a), std::abs(b));
  return top > 0.0 ? std::abs(a - b) / top : 0.0;
}

}  // namespace

SettleWindow judge_window(const std::vector<SeriesRow>& series, std::size_t first,
                          std::size_t count, double d, double g, analysis::AnalysisConfig c) {
  if (first + count > series.size() || count < 2)
    throw std::logic_error("judge_window: rows outside the series");
  analysis::RunSeries run;
  run.path = "settle window";
  run.d = d;
  run.g = g;
  for (std::size_t i = first; i < first + count; ++i) {
    const SeriesRow& r = series[i];
    run.t.push_back(r.t);
    run.com_z.push_back(r.com[2]);
    run.vel_y.push_back(r.vel[1]);
    run.temperature_lo.push_back(r.temperature_lo);
    run.temperature_hi.push_back(r.temperature_hi);
  }
  c.skip = 0.0;
  c.skip_fraction = 0.0;
  const double dt = (run.t.back() - run.t.front()) / static_cast<double>(count - 1);
  const analysis::Spectrum peak =
      analysis::compute_spectrum(run.com_z.data(), count, dt, c.window, c.pad_factor);
  const analysis::Classification k =
      analysis::classify(run, c, peak.peak_found ? peak.frequency_hz : 0.0);
  SettleWindow w;
  w.t_start = run.t.front();
  w.t_end = run.t.back();
  w.regime = k.regime;
  for (const auto& cr : k.criteria)
    if (cr.name == "accelerated") w.accel_g = cr.value;
  double sum = 0.0;
  for (const double v : run.vel_y) sum += v;
  w.mean_vy = sum / static_cast<double>(count);
  w.peak_found = peak.peak_found;
  w.frequency_hz = peak.peak_found ? peak.frequency_hz : 0.0;
  w.amplitude_m = peak.amplitude;
  w.prominence = peak.prominence;
  return w;
}

std::vector<SettleCheck> compare_windows(const SettleWindow& a, const SettleWindow& b,
                                         const SettleSpec& s) {
  std::vector<SettleCheck> out;
  const bool same = a.regime == b.regime;
  out.push_back({"same_regime", same ? 0.0 : 1.0, 0.0, same, a.regime + " then " + b.regime});
  const double da = std::abs(b.accel_g - a.accel_g);
  out.push_back(
      {"accel", da, s.accel_tolerance, da <= s.accel_tolerance, "|difference of -d<v_y>/dt| in g"});
  if (same && oscillates(a.regime)) {
    const bool peaks = a.peak_found && b.peak_found;
    const double dA = peaks ? relative_difference(a.amplitude_m, b.amplitude_m) : 1.0;
    const double df = peaks ? relative_difference(a.frequency_hz, b.frequency_hz) : 1.0;
    out.push_back({"amplitude", dA, s.amplitude_tolerance, peaks && dA <= s.amplitude_tolerance,
                   "|difference of z_COM amplitudes| / the larger"});
    out.push_back({"frequency", df, s.frequency_tolerance, peaks && df <= s.frequency_tolerance,
                   "|difference of dominant frequencies| / the larger"});
  }
  return out;
}

SettleMonitor::SettleMonitor(const Config& cfg, const Schedule& sch)
    : spec_(cfg.time.settle.value()),
      analysis_(cfg.analysis.value_or(analysis::AnalysisConfig{})),
      dt_(cfg.time.dt),
      d_(cfg.particles.diameter),
      g_(std::sqrt(cfg.gravity[0] * cfg.gravity[0] + cfg.gravity[1] * cfg.gravity[1] +
                   cfg.gravity[2] * cfg.gravity[2])),
      t_min_(cfg.time.t_end),
      n_min_(sch.n_steps),
      window_(sch.window_steps),
      max_(sch.max_steps),
      sample_(sch.sample_every_steps) {}

bool SettleMonitor::is_boundary(std::uint64_t step) const {
  return step >= window_ && step <= max_ && step % window_ == n_min_ % window_;
}

std::uint64_t SettleMonitor::next_boundary(std::uint64_t step) const {
  const std::uint64_t r = n_min_ % window_;
  std::uint64_t b = step < window_ ? window_ : step + 1;
  // the first b' >= b with b' = r (mod window)
  b += (r + window_ - b % window_) % window_;
  return std::min(b, max_);
}

bool SettleMonitor::at_boundary(std::uint64_t step, const std::vector<SeriesRow>& series) {
  const std::size_t last = static_cast<std::size_t>(step / sample_);
  const std::size_t rows = static_cast<std::size_t>(window_ / sample_) + 1;
  if (last >= series.size()) throw std::logic_error("settle: the series ends before the window");
  windows_.push_back(judge_window(series, last + 1 - rows, rows, d_, g_, analysis_));
  if (windows_.size() >= 2) {
    const SettleWindow& a = windows_[windows_.size() - 2];
    const SettleWindow& b = windows_.back();
    if (a.regime == "jammed" && b.regime == "jammed") {
      checks_ = compare_windows(a, b, spec_);
      stop_ = settled_ = true;
      reason_ = "jammed";
      return true;
    }
    if (step >= n_min_) {
      checks_ = compare_windows(a, b, spec_);
      if (std::all_of(checks_.begin(), checks_.end(), [](const SettleCheck& c) { return c.met; })) {
        stop_ = settled_ = true;
        reason_ = "agreed";
        return true;
      }
    }
  }
  if (step >= max_) {
    stop_ = true;
    settled_ = false;
    reason_ = "max";
    return true;
  }
  return false;
}

void SettleMonitor::replay(std::uint64_t step, const std::vector<SeriesRow>& series) {
  for (std::uint64_t b = next_boundary(0); b <= step && !stop_; b = next_boundary(b)) {
    at_boundary(b, series);
    if (b >= max_) break;
  }
  if (stop_) throw std::logic_error("settle: a resumed run had already stopped");
}

std::string SettleMonitor::json(double t_end_s) const {
  using nlohmann::json;
  json j;
  j["rule"] = {{"t_min_s", t_min_},
               {"window_s", spec_.window},
               {"t_max_s", spec_.max},
               {"accel_tolerance_g", spec_.accel_tolerance},
               {"amplitude_tolerance", spec_.amplitude_tolerance},
               {"frequency_tolerance", spec_.frequency_tolerance}};
  j["settled"] = settled_;
  j["reason"] = reason_;
  j["t_end_s"] = t_end_s;
  json checks = json::array(), failed = json::array();
  for (const auto& c : checks_) {
    checks.push_back({{"name", c.name},
                      {"value", c.value},
                      {"tolerance", c.tolerance},
                      {"met", c.met},
                      {"detail", c.detail}});
    if (!c.met) failed.push_back(c.name);
  }
  j["checks"] = checks;
  j["failed"] = failed;
  json ws = json::array();
  for (const auto& w : windows_) {
    ws.push_back({{"t_start", w.t_start},
                  {"t_end", w.t_end},
                  {"regime", w.regime},
                  {"accel_g", w.accel_g},
                  {"mean_vy", w.mean_vy},
                  {"frequency_hz", w.peak_found ? json(w.frequency_hz) : json(nullptr)},
                  {"amplitude_m", w.amplitude_m},
                  {"prominence", w.peak_found ? json(w.prominence) : json(nullptr)}});
  }
  j["windows"] = ws;
  return j.dump();
}

SettleMonitor replay_settle(const Config& cfg, const std::vector<SeriesRow>& series) {
  const Schedule sch = schedule(cfg);
  SettleMonitor m(cfg, sch);
  if (series.empty()) return m;
  // /series rows are every sample_every_steps from step 0
  const std::uint64_t last = (series.size() - 1) * sch.sample_every_steps;
  for (std::uint64_t b = m.next_boundary(0); b <= last; b = m.next_boundary(b)) {
    if (m.at_boundary(b, series) || b >= sch.max_steps) break;
  }
  return m;
}

}  // namespace chutewave
