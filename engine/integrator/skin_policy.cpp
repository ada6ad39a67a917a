// The Verlet skin policy (simulation.hpp: skin_fraction, target_list_steps): when a list must
// be rebuilt, and with which skin.
#include <algorithm>
#include <cmath>

#include "integrator/simulation.hpp"

namespace chutewave {

bool Simulation::list_holds(std::size_t n, std::uint64_t age) const {
  double dev = 0.0;
  for (const DriftResult& r : drift_results) {
    if (r.bad < n) return false;
    dev = std::max(dev, r.max_dev2);
  }
  if (nl.skin_exceeded(dev)) return false;
  // A list that has outlived twice its target with many pairs apart (a jammed packing barely
  // moves): rebuild with a smaller skin when the next would be markedly smaller.
  if (!tuning::adaptive_skin || age < 2 * target_list_steps) return true;
  const auto apart = static_cast<std::int64_t>(nl.size()) - n_contacts;
  return 4 * apart < static_cast<std::int64_t>(n) || next_skin(age, dev) > 0.7 * nl.skin;
}

double Simulation::next_skin(std::uint64_t age, double max_dev2) const {
  const double s = nl.skin;
  if (age == 0) return s;
  // The list would have lasted age / used steps had its displacements kept growing linearly;
  // the square root of the ratio to the target converges whether they grow linearly or
  // diffusively (skin ~ sqrt(steps)). At most a factor 2 a build.
  const double used = std::max(2.0 * std::sqrt(max_dev2) / s, 1.0e-3);
  const double lasted = static_cast<double>(age) / used;
  const double f = std::clamp(std::sqrt(static_cast<double>(target_list_steps) / lasted), 0.5, 2.0);
  const double d = cfg.particles.diameter;
  return std::clamp(s * f, std::min(smallest_skin_fraction * d, nl.largest_skin()),
                    nl.largest_skin());
}

}  // namespace chutewave
