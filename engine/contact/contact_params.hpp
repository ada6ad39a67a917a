#pragma once
// The contact law's constants (the run config's `contact:` block, config/config.hpp), here so
// that the law sits below the config: it needs these numbers, not the rest of a run.
namespace chutewave {

// Table 1 of the paper; the same constants for every pair and for flat-rough walls.
struct ContactParams {
  double kappa_n = 1.57e6;  // N/m^{3/2}
  double kappa_t = 2.06e6;  // N/m^{3/2}
  double gamma_n = 0.285;   // N s/m^{5/4}
  double gamma_t = 0.326;   // N s/m^{5/4}
  double mu = 0.5;
};

}  // namespace chutewave
