#include "scene.hpp"

#include <cmath>
#include <numbers>

namespace vem::protocol {

double Scene::box_edge() const {
  // Eq. 6: l = r_S (4 pi N_S / (3 Phi_S))^(1/3)
  return structural.radius *
         std::cbrt(4.0 * std::numbers::pi * static_cast<double>(structural.count) /
                   (3.0 * structural.volume_fraction));
}

double Scene::t0() const {
  const double r = structural.radius;
  const double m_s = structural.material.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return std::sqrt(m_s / structural.material.k_n);
}

}  // namespace vem::protocol
