#include "analysis/estimators.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "analysis/student_t.hpp"

namespace chutewave::analysis {

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

// Centred least squares through (i dt, x_i): slope, residuals and S_tt.
struct Fit {
  double mean = 0.0, slope = 0.0, stt = 0.0;
  std::vector<double> residuals;
};

Fit fit_uniform(std::span<const double> x, double dt) {
  Fit f;
  const std::size_t n = x.size();
  const double tm = 0.5 * static_cast<double>(n - 1) * dt;
  for (const double v : x) f.mean += v;
  f.mean /= static_cast<double>(n);
  double sty = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double u = static_cast<double>(i) * dt - tm;
    f.stt += u * u;
    sty += u * (x[i] - f.mean);
  }
  f.slope = sty / f.stt;
  f.residuals.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    f.residuals[i] = x[i] - f.mean - f.slope * (static_cast<double>(i) * dt - tm);
  return f;
}

// Slope of batch means against batch centre times, with its ordinary least-squares standard
// error on B - 2 degrees of freedom: the batch-means check of the slope's error.
double batch_slope_standard_error(std::span<const double> x, double dt, std::size_t batches) {
  const BatchMeans b = batch_means(x, batches);
  const std::size_t nb = b.means.size();
  double tm = 0.0, ym = 0.0;
  for (std::size_t k = 0; k < nb; ++k) {
    tm += b.centres[k] * dt;
    ym += b.means[k];
  }
  tm /= static_cast<double>(nb);
  ym /= static_cast<double>(nb);
  double stt = 0.0, sty = 0.0;
  for (std::size_t k = 0; k < nb; ++k) {
    stt += (b.centres[k] * dt - tm) * (b.centres[k] * dt - tm);
    sty += (b.centres[k] * dt - tm) * (b.means[k] - ym);
  }
  const double slope = sty / stt;
  double ss = 0.0;
  for (std::size_t k = 0; k < nb; ++k) {
    const double r = b.means[k] - ym - slope * (b.centres[k] * dt - tm);
    ss += r * r;
  }
  return std::sqrt(ss / (static_cast<double>(nb) - 2.0) / stt);
}

// The error of an estimate that is a fixed linear combination of samples, from the
// lag-window sum of the (residual) autocovariance: `params` parameters were fitted, so the sum
// is short by about params (2M + 1) / n of itself (the fitted line absorbs that much of the
// low-frequency power; with M = 0 this is the usual n - params divisor).
struct Correlated {
  double variance_factor = 0.0;  // sum_{|k|<=M} C(k) n / (n - params (2M + 1)), tau floored at 1
  double dof = 0.0;              // n / (2M + 1) - params
  AutocorrelationTime act;
};

Correlated correlated_error(std::span<const double> r, std::size_t params, double c) {
  Correlated e;
  e.act = integrated_autocorrelation_time(r, c);
  const double n = static_cast<double>(r.size());
  const double width = 2.0 * static_cast<double>(e.act.window) + 1.0;
  const double p = static_cast<double>(params);
  e.dof = n / width - p;
  const double left = n - p * width;
  e.variance_factor =
      left > 0.0 ? e.act.variance * std::max(e.act.tau, 1.0) * n / left : Estimate::nan;
  return e;
}

// Why an estimate over samples is not enough, or "" when it is.
std::string sample_reason(const Estimate& e, const AutocorrelationTime& act, double min_n_eff) {
  if (!act.window_found)
    return "no autocorrelation window: the series (" + std::to_string(e.n) +
           " samples) is shorter than the window constant times tau (" + fmt(act.tau) + " samples)";
  if (!(e.dof >= 1.0))
    return "fewer than 1 degree of freedom (" + fmt(e.dof) + ") for " + std::to_string(e.n) +
           " samples and an autocorrelation window of " + std::to_string(act.window) + " samples";
  if (!(e.n_eff >= min_n_eff))
    return "n_eff = " + fmt(e.n_eff) + " < " + fmt(min_n_eff) + " (" + std::to_string(e.n) +
           " samples, tau = " + fmt(e.tau) + " samples): too few independent samples";
  return "";
}

Estimate sample_estimate(double value, double variance, const Correlated& c, std::size_t n,
                         double dt, double check_se, const EstimatorOptions& o) {
  const double tau = c.act.tau;
  Estimate e =
      make_estimate(value, std::sqrt(variance), c.dof, n, tau, tau * dt, o.min_n_eff, o.confidence);
  e.check_standard_error = check_se;
  const std::string why = sample_reason(e, c.act, o.min_n_eff);
  if (!why.empty()) {
    e.enough = false;
    e.reason = why;
  }
  return e;
}

void require(std::size_t n, std::size_t need, const char* what) {
  if (n < need)
    throw std::invalid_argument(std::string(what) + ": needs at least " + std::to_string(need) +
                                " samples, got " + std::to_string(n));
}

}  // namespace

Estimate make_estimate(double value, double standard_error, double dof, std::size_t n, double tau,
                       double tau_s, double min_n_eff, double confidence) {
  Estimate e;
  e.value = value;
  e.standard_error = standard_error;
  e.dof = dof;
  e.n = n;
  e.tau = tau;
  e.tau_s = tau_s;
  e.confidence = confidence;
  e.n_eff = static_cast<double>(n) / std::max(tau, 1.0);
  const bool has_error = std::isfinite(standard_error) && dof > 0.0;
  if (has_error) {
    e.half_width = student_t_quantile(0.5 * (1.0 + confidence), dof) * standard_error;
  }
  e.enough = has_error && e.n_eff >= min_n_eff;
  if (!has_error) {
    e.reason =
        "no standard error (" + std::to_string(n) + " values, " + fmt(dof) + " degrees of freedom)";
  } else if (!e.enough) {
    e.reason = "n_eff = " + fmt(e.n_eff) + " < " + fmt(min_n_eff) + ": too few independent values";
  }
  return e;
}

Estimate mean_estimate(std::span<const double> x, double dt, const EstimatorOptions& o) {
  require(x.size(), 2, "mean_estimate");
  double m = 0.0;
  for (const double v : x) m += v;
  m /= static_cast<double>(x.size());
  const Correlated c = correlated_error(x, 1, o.window_c);
  const double check = x.size() >= 2 * o.check_batches
                           ? batch_means(x, o.check_batches).standard_error
                           : Estimate::nan;
  return sample_estimate(m, c.variance_factor / static_cast<double>(x.size()), c, x.size(), dt,
                         check, o);
}

Estimate slope_estimate(std::span<const double> x, double dt, const EstimatorOptions& o) {
  require(x.size(), 3, "slope_estimate");
  if (!(dt > 0.0)) throw std::invalid_argument("slope_estimate: dt must be > 0");
  const Fit f = fit_uniform(x, dt);
  const Correlated c = correlated_error(f.residuals, 2, o.window_c);
  const double check = x.size() >= 3 * o.check_batches && o.check_batches >= 3
                           ? batch_slope_standard_error(x, dt, o.check_batches)
                           : Estimate::nan;
  return sample_estimate(f.slope, c.variance_factor / f.stt, c, x.size(), dt, check, o);
}

}  // namespace chutewave::analysis
