#pragma once
// Regime of a run (docs/design.md §4; docs/analysis.md, "Regimes decided with their
// confidence"). Over the analysed span, from the end of the transient t_eq to the end of the run,
// every quantity a regime rests on is an estimate with a 95 % interval that allows for
// autocorrelation (estimators.hpp, wave_blocks.hpp). Each criterion is then met, not met or
// undecided, as its interval lies above, below or across its threshold, and the regime follows the
// classifier's order: accelerated, jammed, then (wave or steady) decaying or oscillatory. A regime
// is decided when every criterion on its path is; otherwise the run carries the regime of the
// criteria's values (its best estimate) and names the criteria still open.
#include <array>
#include <string>
#include <vector>

#include "analysis/analysis_config.hpp"
#include "analysis/estimators.hpp"
#include "analysis/run_series.hpp"
#include "analysis/spectrum.hpp"
#include "analysis/wave_blocks.hpp"

namespace chutewave::analysis {

enum class CriterionState { met, not_met, undecided };
const char* to_string(CriterionState s);

// One test of the classification: the value measured with its 95 % interval, the threshold it was
// held against, how they are compared, and its state.
struct Criterion {
  std::string name;
  double value = 0.0, lower = 0.0, upper = 0.0;
  double threshold = 0.0;
  std::string rule;  // e.g. "value > threshold"
  std::string meaning;
  CriterionState state = CriterionState::undecided;
  bool best = false;  // the value's side of the threshold: what an undecided criterion stands for
};

// The quantities of a run over its analysed span, each with its error.
struct RunEstimates {
  Estimate accel_g;  // -d<v_y>/dt / g (flow along -y: positive when the flow speeds up)
  // the same over the span's first and second halves: a sustained fall is a fall in both
  std::array<Estimate, 2> accel_g_halves;
  Estimate mean_vy;                         // m/s
  Estimate speed;                           // |<v_y>| / sqrt(g d)
  Estimate amplitude_d;                     // mean block amplitude of z_COM, in d
  Estimate amplitude_trend;                 // d ln(block amplitude) / dt, 1/s
  Estimate frequency_hz;                    // mean of the blocks' dominant frequencies
  Estimate scaled_frequency;                // frequency_hz sqrt(d / g)
  Estimate temperature_lo, temperature_hi;  // m^2/s^2
  Blocks blocks;
  // Share of the blocks in which the wave had collapsed: block amplitude below
  // analysis.decay_ratio times the median block amplitude (NaN without blocks).
  double collapsed_share = Estimate::nan;
};

struct Classification {
  std::string regime;  // accelerated | jammed | oscillatory | decaying | steady: the best estimate
  bool decided = false;
  std::vector<std::string> open;  // criteria on the regime's path still undecided
  AnalysisWindow window;          // the analysed span
  RunEstimates estimates;
  Spectrum line;                    // the whole span's dominant z_COM line
  std::vector<Criterion> criteria;  // in the order they were tested
};

// The estimates over `window` of a run (its span: analysis_window).
RunEstimates estimate_run(const RunSeries& run, const AnalysisConfig& c, const AnalysisWindow& w);

// The criteria's states from the estimates and the whole span's line, and the regime they give.
Classification decide(const RunEstimates& e, const Spectrum& line, const AnalysisWindow& w,
                      const RunSeries& run, const AnalysisConfig& c);

// Classifies a run over analysis_window(run, c); `line` is the spectrum of that span (0 peaks if
// none was found): the spectrum step computes it once for the spectrum file.
Classification classify(const RunSeries& run, const AnalysisConfig& c, const Spectrum& line);

// classify with the line computed here.
Classification classify(const RunSeries& run, const AnalysisConfig& c);

}  // namespace chutewave::analysis
