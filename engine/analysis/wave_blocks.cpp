#include "analysis/wave_blocks.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "analysis/spectrum.hpp"

namespace chutewave::analysis {

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

// sqrt(2) x the standard deviation of x about its least-squares line (divisor n).
double block_amplitude(std::span<const double> x, double dt) {
  std::vector<double> t(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) t[i] = static_cast<double>(i) * dt;
  const Line l = fit_line(t.data(), x.data(), x.size());
  double ss = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double r = x[i] - (l.intercept + l.slope * t[i]);
    ss += r * r;
  }
  return std::sqrt(2.0 * ss / static_cast<double>(x.size()));
}

// Mean and standard error of the mean of independent values.
struct MeanSe {
  double mean = 0.0, se = Estimate::nan;
};
MeanSe mean_se(const std::vector<double>& v) {
  MeanSe m;
  for (const double a : v) m.mean += a;
  m.mean /= static_cast<double>(v.size());
  if (v.size() < 2) return m;
  double ss = 0.0;
  for (const double a : v) ss += (a - m.mean) * (a - m.mean);
  const double n = static_cast<double>(v.size());
  m.se = std::sqrt(ss / (n - 1.0) / n);
  return m;
}

// An estimate over B independent blocks (tau = 1 block).
Estimate block_estimate(double value, double se, double dof, const Blocks& b, std::size_t count,
                        const BlockOptions& o) {
  Estimate e = make_estimate(value, se, dof, count, 1.0, b.block_s,
                             static_cast<double>(o.min_blocks), o.confidence);
  if (e.enough) return e;
  if (e.reason.rfind("n_eff", 0) == 0)
    e.reason = std::to_string(count) + " blocks of " + fmt(b.block_s) + " s < " +
               std::to_string(o.min_blocks) + " (the fewest an estimate over blocks may rest on)";
  return e;
}

}  // namespace

Blocks wave_blocks(std::span<const double> x, double dt, const BlockOptions& o) {
  if (!(dt > 0.0)) throw std::invalid_argument("wave_blocks: dt must be > 0");
  if (!(o.block_s > 0.0)) throw std::invalid_argument("wave_blocks: block_s must be > 0");
  Blocks b;
  b.block_samples = static_cast<std::size_t>(std::llround(o.block_s / dt));
  if (b.block_samples < 4)
    throw std::invalid_argument("wave_blocks: a block of " + fmt(o.block_s) + " s holds " +
                                std::to_string(b.block_samples) + " samples of " + fmt(dt) +
                                " s; it needs at least 4");
  b.block_s = static_cast<double>(b.block_samples) * dt;
  const std::size_t nb = x.size() / b.block_samples;
  for (std::size_t k = 0; k < nb; ++k) {
    const std::span<const double> blk = x.subspan(k * b.block_samples, b.block_samples);
    b.t_mid.push_back((static_cast<double>(k) + 0.5) * b.block_s - 0.5 * dt);
    b.amplitude.push_back(block_amplitude(blk, dt));
    const Spectrum s = compute_spectrum(blk.data(), blk.size(), dt, o.window, o.pad_factor);
    b.frequency.push_back(s.peak_found ? s.frequency_hz : Estimate::nan);
  }
  return b;
}

Estimate amplitude_estimate(const Blocks& b, const BlockOptions& o) {
  const std::size_t nb = b.amplitude.size();
  if (nb == 0) return block_estimate(Estimate::nan, Estimate::nan, 0.0, b, 0, o);
  const MeanSe m = mean_se(b.amplitude);
  return block_estimate(m.mean, m.se, static_cast<double>(nb) - 1.0, b, nb, o);
}

Estimate log_amplitude_trend(const Blocks& b, const BlockOptions& o) {
  const std::size_t nb = b.amplitude.size();
  std::vector<double> y;
  for (const double a : b.amplitude) y.push_back(a > 0.0 ? std::log(a) : Estimate::nan);
  for (const double v : y) {
    if (!std::isfinite(v)) {
      Estimate e = block_estimate(Estimate::nan, Estimate::nan, 0.0, b, nb, o);
      e.enough = false;
      e.reason = "a block has zero amplitude: no log-amplitude trend";
      return e;
    }
  }
  if (nb < 3) return block_estimate(Estimate::nan, Estimate::nan, 0.0, b, nb, o);
  const Line l = fit_line(b.t_mid.data(), y.data(), nb);
  double tm = 0.0;
  for (const double t : b.t_mid) tm += t;
  tm /= static_cast<double>(nb);
  double stt = 0.0, ss = 0.0;
  for (std::size_t k = 0; k < nb; ++k) {
    stt += (b.t_mid[k] - tm) * (b.t_mid[k] - tm);
    const double r = y[k] - (l.intercept + l.slope * b.t_mid[k]);
    ss += r * r;
  }
  const double dof = static_cast<double>(nb) - 2.0;
  return block_estimate(l.slope, std::sqrt(ss / dof / stt), dof, b, nb, o);
}

Estimate frequency_estimate(const Blocks& b, const BlockOptions& o) {
  std::vector<double> f;
  for (const double v : b.frequency)
    if (std::isfinite(v)) f.push_back(v);
  const std::size_t missing = b.frequency.size() - f.size();
  if (f.empty()) {
    Estimate e = block_estimate(Estimate::nan, Estimate::nan, 0.0, b, 0, o);
    e.enough = false;
    e.reason = "no block has a spectral peak";
    return e;
  }
  const MeanSe m = mean_se(f);
  Estimate e = block_estimate(m.mean, m.se, static_cast<double>(f.size()) - 1.0, b, f.size(), o);
  const double periods = m.mean * b.block_s, need = main_lobe_half_width(o.window) + 1.0;
  if (e.enough && missing > 0) {
    e.enough = false;
    e.reason = std::to_string(missing) + " of " + std::to_string(b.frequency.size()) +
               " blocks have no spectral peak";
  } else if (e.enough && periods < need) {
    e.enough = false;
    e.reason = "a block of " + fmt(b.block_s) + " s holds " + fmt(periods) + " periods of " +
               fmt(m.mean) + " Hz, fewer than the " + fmt(need) +
               " its spectrum resolves beyond the zero-frequency lobe";
  }
  return e;
}

}  // namespace chutewave::analysis
