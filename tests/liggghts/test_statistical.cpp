// The statistical level, which is the CI cross-check: the small cross-check scene
// (studies/scenes/crosscheck_small.json: N_S 300, N_V 150, viscous damping in both codes, the
// same inertia rule, fixed relaxation), three seeds, both engines. q_i and CN_i must agree within
// the combined seed-to-seed scatter; a deliberately wrong stiffness mapping must make it fail; and
// LIGGGHTS on 2 MPI ranks must give the same curve as on 1 rank, within the scatter.
#include <gtest/gtest.h>

#include "crosscheck.hpp"
#include "helpers.hpp"

using namespace vem::liggghts;
using vem::liggghts::test::crosscheck_scene;
using vem::liggghts::test::scratch;

namespace {

const std::vector<std::uint64_t> kSeeds = {1, 2, 3};

std::vector<SeedRun> engine_runs(const std::string& tag) {
  std::vector<SeedRun> runs;
  for (auto seed : kSeeds)
    runs.push_back(run_engine(with_seed(crosscheck_scene(), seed), scratch(tag + "_engine_" + std::to_string(seed))));
  return runs;
}

std::vector<SeedRun> liggghts_runs(const std::string& tag, int ranks, const std::function<void(Deck&)>& tamper = {}) {
  std::vector<SeedRun> runs;
  for (auto seed : kSeeds)
    runs.push_back(run_liggghts_scene(with_seed(crosscheck_scene(), seed),
                                      scratch(tag + "_liggghts_np" + std::to_string(ranks) + "_" + std::to_string(seed)),
                                      ranks, tamper));
  return runs;
}

void print(const std::string& what, const ModeComparison& m) {
  std::printf("  %s: q_i %.4f +- %.4f vs %.4f +- %.4f (delta %+.4f, scatter %.4f); CN_i %.3f vs %.3f (delta %+.3f, "
              "scatter %.3f); slope delta %+.2f (scatter %.2f); max |delta CN(q)| %.3f (max scatter %.3f)\n",
              what.c_str(), m.q_i.mean_a, m.q_i.sd_a, m.q_i.mean_b, m.q_i.sd_b, m.q_i.delta(), m.q_i.combined(),
              m.cn_i.mean_a, m.cn_i.mean_b, m.cn_i.delta(), m.cn_i.combined(), m.slope.delta(), m.slope.combined(),
              m.max_delta_cn, m.max_scatter);
}

}  // namespace

TEST(Statistical, CriterionIsTheCombinedScatter) {
  const auto c = compare_values({1.0, 1.2, 1.4}, {1.1, 1.3, 1.5});
  EXPECT_NEAR(c.delta(), 0.1, 1e-12);
  EXPECT_NEAR(c.combined(), std::sqrt(0.04 + 0.04), 1e-12);
  EXPECT_TRUE(c.within());
  EXPECT_FALSE(compare_values({1.0, 1.2, 1.4}, {1.5, 1.7, 1.9}).within());
  EXPECT_FALSE(compare_values({1.0, 1.0}, {1.1, 1.1}).within());  // no scatter, a difference: disagree
}

TEST(Statistical, SamePhysicsAgreesWithinSeedScatter) {
  REQUIRE_LIGGGHTS();
  const auto m = compare_runs(engine_runs("stat"), liggghts_runs("stat", 1), quick_inflection);
  print("engine vs LIGGGHTS", m);
  ASSERT_EQ(m.q.size(), 151u);
  EXPECT_GT(m.q_i.combined(), 0.0);
  EXPECT_TRUE(m.q_i.within()) << "q_i: delta " << m.q_i.delta() << " > scatter " << m.q_i.combined();
  EXPECT_TRUE(m.cn_i.within()) << "CN_i: delta " << m.cn_i.delta() << " > scatter " << m.cn_i.combined();
  EXPECT_LE(m.max_delta_cn, m.max_scatter);
  // Both codes ran the same number of steps (the deck follows the engine's step counts).
  for (std::size_t k = 0; k < m.a.size(); ++k) EXPECT_EQ(m.a[k].steps, m.b[k].steps);
}

// A stiffness mapping in the wrong unit (N/mm taken for N/m: every k_n 1000x too soft) must fail the
// statistical criterion. (A factor-2 error, particle instead of series stiffness, moves q_i by less
// than the seed scatter of this small scene: the deterministic level catches that one.)
TEST(Statistical, WrongStiffnessMappingIsCaught) {
  REQUIRE_LIGGGHTS();
  const auto soft = [](Deck& d) {
    auto species = engine_config(d.scene).species;
    for (auto& sp : species) sp.k_n /= 1000;
    d.pairs = vem::dem::PairTable(species);
  };
  const auto m = compare_runs(engine_runs("wrong_k"), liggghts_runs("wrong_k", 1, soft), quick_inflection);
  print("engine vs LIGGGHTS with k_n / 1000", m);
  EXPECT_FALSE(m.agree()) << "the criterion did not catch a 1000x stiffness error";
}

TEST(Statistical, TwoRanksGiveTheSameCurveAsOne) {
  REQUIRE_LIGGGHTS();
  if (find_mpirun().empty()) GTEST_SKIP() << "mpirun is not on PATH (Debian package openmpi-bin)";
  const auto m = compare_runs(liggghts_runs("ranks", 1), liggghts_runs("ranks", 2), quick_inflection);
  print("LIGGGHTS 1 rank vs 2 ranks", m);
  EXPECT_TRUE(m.agree());
  EXPECT_LE(m.max_delta_cn, m.max_scatter);
  for (std::size_t k = 0; k < m.b.size(); ++k) EXPECT_EQ(m.b[k].ranks, 2);
}
