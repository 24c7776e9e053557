// N_S 10^6: not a whole run (hours), but its set-up must be possible in bounded time and memory:
// placement of 10^6 structural particles and 5 x 10^5 voids (n 0.5), the DEM system (masses, time
// step, neighbour grids), the first growth step and a few steps. Prints the times and the
// resident memory per particle (docs/stability.md quotes them).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

#include "dem/rng.hpp"
#include "dem/system.hpp"
#include "placement.hpp"
#include "scene_json.hpp"

namespace {

long rss_kb() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmRSS:") {
      long kb = 0;
      in >> kb;
      return kb;
    }
    std::getline(in, key);
  }
  return 0;
}

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

TEST(MillionParticles, SetUpPlacementSystemAndFirstStepsInBoundedTimeAndMemory) {
  using namespace vem::protocol;
  const auto parsed = parse_scene(nlohmann::json{{"structural", {{"count", 1000000}}}, {"voids", {{"count", 500000}}}},
                                  "million.json");
  const Scene& s = parsed.scene;
  const long rss0 = rss_kb();
  const auto t0 = std::chrono::steady_clock::now();

  vem::dem::EngineConfig c = engine_config(s);
  const double r_s = s.structural.radius, r0 = r_s / (s.growth.steps + 1);

  vem::dem::Random rng(s.seed);
  std::vector<vem::dem::Vec3> centres;
  std::vector<double> radii;
  place_without_overlap(c.box, rng, {s.structural.count, r0, s.placement_tries}, centres, radii, "structural");
  place_without_overlap(c.box, rng, {s.voids.count, s.voids.start_q * r_s, s.placement_tries}, centres, radii, "void");
  const double t_place = since(t0);
  const long rss_placed = rss_kb();

  vem::dem::ParticleState st;
  st.position = std::move(centres);
  st.radius = std::move(radii);
  st.species.assign(st.position.size(), 1);
  std::fill(st.species.begin(), st.species.begin() + s.structural.count, 0);
  const auto t1 = std::chrono::steady_clock::now();
  vem::dem::System sys(c, std::move(st));
  sys.set_species_radius(0, 2 * r0);  // growth step 1
  sys.advance(5);
  const double t_system = since(t1);
  const long rss1 = rss_kb();
  const double n = 1.5e6;
  const double bytes_per_particle = (rss1 - rss0) * 1024.0 / n;
  std::printf("[stability] 10^6 structural + 5x10^5 voids: placement %.1f s, system + growth step 1 + 5 steps %.1f s; "
              "resident memory +%.0f MB after placement, +%.0f MB in all = %.0f bytes per particle; "
              "%zu neighbour entries, %zu builds\n",
              t_place, t_system, (rss_placed - rss0) / 1024.0, (rss1 - rss0) / 1024.0, bytes_per_particle,
              sys.neighbors().entries(), sys.neighbors().builds());
  RecordProperty("placement_s", std::to_string(t_place));
  RecordProperty("system_s", std::to_string(t_system));
  RecordProperty("bytes_per_particle", std::to_string(bytes_per_particle));
  EXPECT_EQ(sys.step_count(), 5u);
  EXPECT_TRUE(std::isfinite(sys.kinetic_energy()));
  // Bounds with a wide margin over the measurement (docs/stability.md): a regression to quadratic
  // placement or a per-particle blow-up of memory fails here.
  EXPECT_LT(t_place + t_system, 120.0);
  EXPECT_LT(bytes_per_particle, 2000.0);
}
