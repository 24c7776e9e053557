// What the blow-up detector costs, against a whole step (docs/stability.md). The engine's check
// is fused into the integrator: the kinetic energy is summed in the same loop that updates each
// velocity (it is also the quiet rule's input), and one comparison per step tests it against the
// bound (NaN fails the comparison). Its cost is therefore bounded above by a separate pass that
// does the same work (m v^2 / 2 summed in fixed blocks, plus an isfinite test of every position
// and velocity), which this program times next to System::advance on the same state.
//
//   stability_blowup_cost [N_S] [steps] [q]      (defaults: 4000 2000 1.0, n 0.5, Phi_S 0.4)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "dem/parallel.hpp"
#include "dem/rng.hpp"
#include "dem/system.hpp"
#include "placement.hpp"
#include "scene_json.hpp"

namespace {
double seconds(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

int main(int argc, char** argv) {
  using namespace vem::protocol;
  const long ns = argc > 1 ? std::atol(argv[1]) : 4000;
  const long steps = argc > 2 ? std::atol(argv[2]) : 2000;
  const double q = argc > 3 ? std::atof(argv[3]) : 1.0;
  const Scene s = parse_scene(nlohmann::json{{"structural", {{"count", ns}}}, {"voids", {{"count", ns / 2}}}}, "cost").scene;
  vem::dem::EngineConfig c = engine_config(s);
  const double r_s = s.structural.radius;
  vem::dem::Random rng(1);
  std::vector<vem::dem::Vec3> centres;
  std::vector<double> radii;
  // Random sequential addition jams near 0.38: place at 0.9 r_S (Phi 0.29), then grow to r_S.
  place_without_overlap(c.box, rng, {s.structural.count, 0.9 * r_s, s.placement_tries}, centres, radii, "structural");
  place_without_overlap(c.box, rng, {s.voids.count, 0.005 * r_s, s.placement_tries}, centres, radii, "void");
  vem::dem::ParticleState st;
  st.position = centres;
  st.radius = radii;
  st.species.assign(centres.size(), 1);
  std::fill(st.species.begin(), st.species.begin() + ns, 0);
  vem::dem::System sys(c, std::move(st));
  sys.set_species_radius(0, r_s);
  sys.advance(500);
  // Bring the voids to q in coarse increments so that the timed state is in contact.
  for (double qq = 0.1; qq < q + 1e-9; qq += 0.1) {
    sys.set_species_radius(1, std::min(qq, q) * r_s);
    sys.advance(200);
  }
  sys.advance(500);

  std::vector<double> scratch;
  double sink = 0;
  auto check_pass = [&] {
    const auto& p = sys.state();
    return vem::dem::blocked_reduce(p.size(), 0.0, scratch, [&](std::size_t b, std::size_t e) {
      double twice = 0;
      bool finite = true;
      for (std::size_t i = b; i < e; ++i) {
        const auto& v = p.velocity[i];
        const auto& x = p.position[i];
        twice += (v.x * v.x + v.y * v.y + v.z * v.z) / p.inv_mass[i];
        finite = finite && std::isfinite(x.x + x.y + x.z + v.x + v.y + v.z);
      }
      return finite ? 0.5 * twice : NAN;
    });
  };
  for (int rep = 0; rep < 3; ++rep) {
    auto t = std::chrono::steady_clock::now();
    sys.advance(static_cast<std::uint64_t>(steps));
    const double t_step = seconds(t) / static_cast<double>(steps);
    t = std::chrono::steady_clock::now();
    for (long k = 0; k < steps; ++k) {
      const double ke = check_pass();
      sink += ke <= 1.0 ? ke : 0.0;
    }
    const double t_check = seconds(t) / static_cast<double>(steps);
    std::printf("N %zu, q %.2f: step %.2f us, separate check pass %.3f us = %.2f%% of a step "
                "(the fused check costs at most this)\n",
                sys.state().size(), q, t_step * 1e6, t_check * 1e6, 100 * t_check / t_step);
  }
  std::printf("(checksum %g)\n", sink);
  return 0;
}
