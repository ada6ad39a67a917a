#pragma once
// Student's t distribution for confidence intervals with a non-integer number of degrees of
// freedom (the effective degrees of freedom of an autocorrelated series, estimators.hpp).
namespace chutewave::analysis {

// P(T <= t) for T ~ Student t with nu > 0 degrees of freedom (nu may be non-integer).
double student_t_cdf(double t, double nu);

// The t with P(T <= t) = p, 0 < p < 1, nu > 0: e.g. student_t_quantile(0.975, nu) is the factor
// of a two-sided 95 % interval. Throws std::invalid_argument outside that domain.
double student_t_quantile(double p, double nu);

}  // namespace chutewave::analysis
