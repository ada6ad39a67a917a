#include "particles/particles.hpp"

namespace chutewave {

void Particles::resize(std::size_t n) {
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz, &radius,
                  &mass, &inertia}) {
    v->resize(n, 0.0);
  }
}

}  // namespace chutewave
