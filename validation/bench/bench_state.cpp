#include "bench_state.hpp"

#include <algorithm>
#include <cmath>

#include "dem/rng.hpp"
#include "dem/spatial_order.hpp"
#include "placement.hpp"
#include "scene_json.hpp"

namespace vem::bench {

vem::protocol::Scene bench_scene(const BenchScene& b) {
  nlohmann::json j = {{"structural", {{"count", b.structural}, {"volume_fraction", b.phi_s}}},
                      {"voids", {{"count", b.voids}}},
                      {"expansion", {{"q_max", 1.5}}},
                      {"seed", b.seed}};
  if (b.skin > 0) j["neighbor"] = {{"skin", b.skin}};
  return vem::protocol::parse_scene(j, "bench").scene;
}

vem::dem::EngineConfig bench_config(const vem::protocol::Scene& s, vem::dem::DampingKind damping) {
  vem::dem::EngineConfig c = vem::protocol::engine_config(s);
  c.damping = {damping, damping == vem::dem::DampingKind::local ? 0.7 : 0.5, s.t0(), {}};
  return c;
}

vem::dem::ParticleState prepare_state(const vem::protocol::Scene& s, double q) {
  const double r_s = s.structural.radius;
  const auto cfg = bench_config(s, vem::dem::DampingKind::viscous);
  vem::dem::Random rng(s.seed);
  std::vector<vem::dem::Vec3> centres;
  std::vector<double> radii;
  const int m = s.growth.steps;
  vem::protocol::place_without_overlap(cfg.box, rng, {s.structural.count, r_s / (m + 1), s.placement_tries}, centres,
                                       radii, "structural");
  const std::size_t ns = centres.size();
  vem::protocol::place_without_overlap(cfg.box, rng, {s.voids.count, s.voids.start_q * r_s, s.placement_tries},
                                       centres, radii, "void");
  vem::dem::ParticleState st;
  st.species.assign(centres.size(), 1);
  std::fill(st.species.begin(), st.species.begin() + static_cast<std::ptrdiff_t>(ns), 0);
  vem::protocol::order_spatially(cfg.box, centres, radii, 0, ns);  // as the protocol's placement
  vem::protocol::order_spatially(cfg.box, centres, radii, ns, centres.size());
  st.position = centres;
  st.radius = radii;
  vem::dem::System sys(cfg, std::move(st));
  const double t0 = s.t0();
  auto relax = [&](double length_t0) { sys.advance(static_cast<std::uint64_t>(std::ceil(length_t0 * t0 / sys.dt()))); };
  for (int k = 1; k <= m; ++k) {
    sys.set_species_radius(0, r_s * (k + 1) / (m + 1));
    relax(20);
  }
  for (double qq = 0.05; qq < q + 1e-12; qq += 0.05) {
    sys.set_species_radius(1, std::min(qq, q) * r_s);
    relax(10);
  }
  sys.set_species_radius(1, q * r_s);
  relax(50);
  return sys.state();
}

vem::dem::ParticleState tile_state(const vem::dem::ParticleState& st, vem::dem::Vec3 small, int k,
                                   const vem::dem::PeriodicBox& big) {
  vem::dem::ParticleState out;
  std::uint8_t species_count = 0;
  for (auto s : st.species) species_count = std::max<std::uint8_t>(species_count, static_cast<std::uint8_t>(s + 1));
  for (std::uint8_t sp = 0; sp < species_count; ++sp) {
    std::vector<vem::dem::Vec3> centres, velocity;
    std::vector<double> radii;
    for (int cz = 0; cz < k; ++cz)
      for (int cy = 0; cy < k; ++cy)
        for (int cx = 0; cx < k; ++cx)
          for (std::size_t i = 0; i < st.size(); ++i) {
            if (st.species[i] != sp) continue;
            const vem::dem::Vec3 shift{cx * small.x, cy * small.y, cz * small.z};
            centres.push_back(big.wrap_any(st.position[i] + shift));
            radii.push_back(st.radius[i]);
            velocity.push_back(st.velocity.empty() ? vem::dem::Vec3{} : st.velocity[i]);
          }
    // Morton order of this species in the large box; velocities and radii follow their particles.
    const auto order = vem::dem::morton_order(centres, big);
    vem::dem::apply_order(centres, order);
    vem::dem::apply_order(velocity, order);
    vem::dem::apply_order(radii, order);
    out.position.insert(out.position.end(), centres.begin(), centres.end());
    out.velocity.insert(out.velocity.end(), velocity.begin(), velocity.end());
    out.radius.insert(out.radius.end(), radii.begin(), radii.end());
    out.species.insert(out.species.end(), centres.size(), sp);
  }
  return out;
}

}  // namespace vem::bench
