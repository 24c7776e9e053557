#include "bench_state.hpp"

#include <algorithm>
#include <cmath>

#include "dem/rng.hpp"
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

}  // namespace vem::bench
