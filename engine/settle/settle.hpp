#pragma once
// When a run has its answer (time.settle; docs/engine.md, "Settling"; docs/analysis.md, "Regimes
// decided with their confidence"). Every `window` seconds the run so far is classified by the
// analysis library's classifier (the one chute-analyze uses, not a copy) over its whole span after
// the transient, each criterion an estimate with its interval. From t_end on the run stops when
// its regime is decided and, for a wave, the intervals of its amplitude and frequency are within
// `precision` of their values; a packing decided jammed stops at once, even before t_end; a run
// still open at settle.max stops there, unsettled, naming what is open.
//
// Everything is a function of the /series rows, which are bit-identical across thread counts and
// resumes, and the checks are fixed steps (config/schedule.hpp), so the stop step depends on the
// config alone.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/analysis_config.hpp"
#include "analysis/classify.hpp"
#include "config/config.hpp"
#include "config/schedule.hpp"
#include "observables/record.hpp"

namespace chutewave {

// One check: the regime of the run so far and what is still open.
struct SettleCheck {
  double t_s = 0.0;  // time of the check (the last row classified)
  double t_eq_s = 0.0;
  std::string regime;  // "none" while the span after analysis.skip is too short to classify
  bool decided = false;
  bool precise = true;  // a wave's amplitude and frequency within the precision (true otherwise)
  // undecided criteria, then "precision" if that alone fails; "span" before the span is long enough
  std::vector<std::string> open;
};

// The classifier's verdict on rows [0, count) of a series (the run so far), d and g the run's.
analysis::Classification classify_rows(const std::vector<SeriesRow>& series, std::size_t count,
                                       double d, double g, const analysis::AnalysisConfig& c);

// Whether a classification's wave (oscillatory or decaying) has amplitude and frequency within
// `precision` (95 % half-width / value); true for the other regimes.
bool precise_enough(const analysis::Classification& k, double precision);

class SettleMonitor {
 public:
  // cfg.time.settle must be set; without cfg.analysis the analysis defaults judge the run.
  SettleMonitor(const Config& cfg, const Schedule& sch);

  // The first step after `step` at which a check falls (the run's last step if none is left).
  std::uint64_t next_boundary(std::uint64_t step) const;
  bool is_boundary(std::uint64_t step) const;

  // At a check, with the series recorded up to and including it: classifies the run so far and
  // returns true when the run stops at this step.
  bool at_boundary(std::uint64_t step, const std::vector<SeriesRow>& series);
  // After a resume at `step`: the checks up to it, made again from the stored series (none of
  // them stopped the run, or it would have ended there).
  void replay(std::uint64_t step, const std::vector<SeriesRow>& series);

  bool stopped() const { return stop_; }
  bool settled() const { return settled_; }
  const std::string& reason() const { return reason_; }  // decided | jammed | max
  const std::vector<SettleCheck>& checks() const { return checks_; }

  // run.h5's `settle` attribute and metrics.json's `settle`: the rule, the outcome, the last
  // check's open criteria and every check (docs/output.md). t_end_s: the time the run ended.
  std::string json(double t_end_s) const;

 private:
  SettleSpec spec_;
  analysis::AnalysisConfig analysis_;
  double d_ = 0.0, g_ = 0.0, t_min_ = 0.0;
  std::uint64_t n_min_ = 0, window_ = 0, max_ = 0, sample_ = 0;
  std::vector<SettleCheck> checks_;
  bool stop_ = false, settled_ = false;
  std::string reason_;
};

// `chute settle`: the rule of cfg (time.t_end, time.settle, analysis) applied to a series that
// was recorded already (a run of the same dynamics, e.g. one without settle or a longer one; the
// rule only reads /series, so it stops where a run under it would have stopped, provided the
// series reaches that far). The monitor is returned as it stands at the series' last check.
SettleMonitor replay_settle(const Config& cfg, const std::vector<SeriesRow>& series);

}  // namespace chutewave
