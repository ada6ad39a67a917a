#pragma once
// When a run has settled (time.settle; docs/engine.md, "Settling"). After t_end the run goes on
// one window at a time; at each window boundary the window that ends there is classified by the
// analysis library's classifier (the one chute-analyze uses, not a copy) and compared with the
// window before it. The run stops when the two agree: the same regime, the same acceleration of
// the mean flow within accel_tolerance and, for an oscillation, the same amplitude and frequency
// within their tolerances. A packing jammed in two consecutive windows stops at once, even before
// t_end. A run that never agrees stops at settle.max, unsettled, with the checks that failed.
//
// Everything is a function of the /series rows, which are bit-identical across thread counts and
// resumes, and the boundaries are fixed steps (config/schedule.hpp), so the stop step depends on
// the config alone.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/analysis_config.hpp"
#include "config/config.hpp"
#include "config/schedule.hpp"
#include "observables/record.hpp"

namespace chutewave {

// One window's verdict and what the agreement test compares.
struct SettleWindow {
  double t_start = 0.0, t_end = 0.0;  // s, its first and last /series row (both included)
  std::string regime;                 // the classifier's, on this window alone
  double accel_g = 0.0;  // the acceleration test's value: -d<v_y>/dt over the window, in g
  double mean_vy = 0.0;  // m/s, mean flow velocity over the window
  bool peak_found = false;
  double frequency_hz = 0.0;  // dominant z_COM peak of the whole window (0 without a peak)
  double amplitude_m = 0.0;
  double prominence = 0.0;
};

// One test between the last two windows: value against tolerance (met: value <= tolerance), or
// for the regime, whether the two are the same (detail: "A then B").
struct SettleCheck {
  std::string name;  // same_regime | accel | amplitude | frequency
  double value = 0.0, tolerance = 0.0;
  bool met = false;
  std::string detail;
};

// The classifier's verdict on rows [first, first + count) of a series: the window judged whole
// (analysis.skip and skip_fraction unused), d and g the run's.
SettleWindow judge_window(const std::vector<SeriesRow>& series, std::size_t first,
                          std::size_t count, double d, double g, analysis::AnalysisConfig c);

// The agreement tests between an earlier window a and the next one b.
std::vector<SettleCheck> compare_windows(const SettleWindow& a, const SettleWindow& b,
                                         const SettleSpec& s);

class SettleMonitor {
 public:
  // cfg.time.settle must be set; without cfg.analysis the analysis defaults judge the windows.
  SettleMonitor(const Config& cfg, const Schedule& sch);

  // The first step after `step` at which a window ends (the run's last step if none is left).
  std::uint64_t next_boundary(std::uint64_t step) const;
  bool is_boundary(std::uint64_t step) const;

  // At a boundary, with the series recorded up to and including it: judges the window ending
  // here and returns true when the run stops at this step.
  bool at_boundary(std::uint64_t step, const std::vector<SeriesRow>& series);
  // After a resume at `step`: the windows of the boundaries up to it, judged again from the
  // stored series (none of them stopped the run, or it would have ended there).
  void replay(std::uint64_t step, const std::vector<SeriesRow>& series);

  bool stopped() const { return stop_; }
  bool settled() const { return settled_; }
  const std::string& reason() const { return reason_; }  // agreed | jammed | max
  const std::vector<SettleWindow>& windows() const { return windows_; }
  const std::vector<SettleCheck>& last_checks() const { return checks_; }

  // run.h5's `settle` attribute and metrics.json's `settle`: the rule, the outcome and every
  // window (docs/output.md). t_end_s: the time the run ended.
  std::string json(double t_end_s) const;

 private:
  SettleSpec spec_;
  analysis::AnalysisConfig analysis_;
  double dt_ = 0.0, d_ = 0.0, g_ = 0.0, t_min_ = 0.0;
  std::uint64_t n_min_ = 0, window_ = 0, max_ = 0, sample_ = 0;
  std::vector<SettleWindow> windows_;
  std::vector<SettleCheck> checks_;
  bool stop_ = false, settled_ = false;
  std::string reason_;
};

// `chute settle`: the rule of cfg (time.t_end, time.settle, analysis) applied to a series that
// was recorded already (a run of the same dynamics, e.g. one without settle or a longer one; the
// rule only reads /series, so it stops where a run under it would have stopped, provided the
// series reaches that far). The monitor is returned as it stands at the series' last boundary.
SettleMonitor replay_settle(const Config& cfg, const std::vector<SeriesRow>& series);

}  // namespace chutewave
