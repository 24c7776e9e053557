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

vem::dem::EngineConfig engine_config(const Scene& s) {
  vem::dem::EngineConfig c;
  const auto& ms = s.structural.material;
  const auto& mv = s.voids.material;
  c.species = {{"S", ms.density, ms.k_n, ms.k_s, ms.mu}, {"V", mv.density, mv.k_n, mv.k_s, mv.mu}};
  c.box = vem::dem::PeriodicBox::cube(s.box_edge());
  c.skin = s.skin * s.structural.radius;
  c.damping = {s.damping, s.damping_coefficient, s.t0(), s.fire};
  c.inertia = {s.inertia, s.inertia_floor_q * s.structural.radius, 0};
  c.time_step = {s.dt_safety, s.coordination_bound};
  const double n_total = static_cast<double>(s.structural.count + s.voids.count);
  c.max_kinetic_energy = s.blowup_energy * n_total * ms.k_n * s.structural.radius * s.structural.radius;
  return c;
}

}  // namespace vem::protocol
