#include "settle/settle.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace chutewave {

namespace {

bool oscillates(const std::string& regime) {
  return regime == "oscillatory" || regime == "decaying";
}

bool within(const analysis::Estimate& e, double precision) {
  return e.enough && std::isfinite(e.half_width) && e.value != 0.0 &&
         e.half_width <= precision * std::abs(e.value);
}

}  // namespace

analysis::Classification classify_rows(const std::vector<SeriesRow>& series, std::size_t count,
                                       double d, double g, const analysis::AnalysisConfig& c) {
  if (count > series.size() || count < 2)
    throw std::logic_error("classify_rows: rows outside the series");
  analysis::RunSeries run;
  run.path = "settle check";
  run.d = d;
  run.g = g;
  for (std::size_t i = 0; i < count; ++i) {
    const SeriesRow& r = series[i];
    run.t.push_back(r.t);
    run.com_z.push_back(r.com[2]);
    run.vel_y.push_back(r.vel[1]);
    run.temperature_lo.push_back(r.temperature_lo);
    run.temperature_hi.push_back(r.temperature_hi);
  }
  return analysis::classify(run, c);
}

bool precise_enough(const analysis::Classification& k, double precision) {
  if (!oscillates(k.regime)) return true;
  return within(k.estimates.amplitude_d, precision) && within(k.estimates.frequency_hz, precision);
}

SettleMonitor::SettleMonitor(const Config& cfg, const Schedule& sch)
    : spec_(cfg.time.settle.value()),
      analysis_(cfg.analysis.value_or(analysis::AnalysisConfig{})),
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
  const std::size_t rows = static_cast<std::size_t>(step / sample_) + 1;
  if (rows > series.size()) throw std::logic_error("settle: the series ends before the check");
  SettleCheck c;
  c.t_s = series[rows - 1].t;
  // A check before the span after analysis.skip holds what the classifier needs decides nothing.
  const double earliest = series.front().t + analysis_.skip - 1e-9 * (c.t_s - series.front().t);
  std::size_t after_skip = 0;
  for (std::size_t i = 0; i < rows; ++i) after_skip += series[i].t >= earliest ? 1 : 0;
  if (after_skip < analysis::min_analysis_samples(analysis_)) {
    c.t_eq_s = analysis_.skip;
    c.regime = "none";
    c.decided = false;
    c.open = {"span"};
  } else {
    const analysis::Classification k = classify_rows(series, rows, d_, g_, analysis_);
    c.t_eq_s = k.window.t_eq_s;
    c.regime = k.regime;
    c.decided = k.decided;
    c.precise = precise_enough(k, spec_.precision);
    c.open = k.open;
    if (c.decided && !c.precise) c.open.push_back("precision");
  }
  checks_.push_back(c);
  if (c.decided && c.regime == "jammed") {
    stop_ = settled_ = true;
    reason_ = "jammed";
  } else if (step >= n_min_ && c.decided && c.precise) {
    stop_ = settled_ = true;
    reason_ = "decided";
  } else if (step >= max_) {
    stop_ = true;
    settled_ = false;
    reason_ = "max";
  }
  return stop_;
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
               {"check_every_s", spec_.window},
               {"t_max_s", spec_.max},
               {"precision", spec_.precision}};
  j["settled"] = settled_;
  j["reason"] = reason_;
  j["t_end_s"] = t_end_s;
  j["t_eq_s"] = checks_.empty() ? json(nullptr) : json(checks_.back().t_eq_s);
  j["open"] = checks_.empty() ? json::array() : json(checks_.back().open);
  json cs = json::array();
  for (const auto& c : checks_) {
    cs.push_back({{"t_s", c.t_s},
                  {"t_eq_s", c.t_eq_s},
                  {"regime", c.regime},
                  {"decided", c.decided},
                  {"precise", c.precise},
                  {"open", c.open}});
  }
  j["checks"] = cs;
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
