// The unchecked team step (shares_step.hpp) waits for the other threads' copies into a thread's
// halo before that thread walks its boundary entries, and for nothing else. A mark that holds
// one thread back before its copies makes the other reach its boundary entries first, where it
// must wait: the step then ends in the one-thread step's bits. Without the hold the other
// thread's copies are nearly always written first (an interior walk takes far longer), so a
// missing wait would go unseen.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <thread>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "../support/lattice.hpp"
#include "dem/force_kernel.hpp"
#include "dem/integrator.hpp"
#include "dem/shares_step.hpp"
#include "dem/stepper.hpp"

namespace vem::dem {
namespace {

// Holds thread 1 back at the start of every step, before its halo copies.
struct HoldBackThreadOne {
  void operator()(int t, StepMark m) const {
    if (t == 1 && m == StepMark::entered) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
};

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

#ifdef _OPENMP
TEST(SharesStep, ABoundaryWalkWaitsForTheOtherThreadsHaloCopies) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(2);
  // 16^3 = 4096 particles: the half list has several domains; the overlaps move them.
  const System sys(test_support::lattice_config(16, DampingKind::viscous), test_support::lattice_state(16, 0.52, true));
  ParticleState team = sys.state(), one = sys.state();
  NeighborList list(sys.config().skin, ListKind::half);
  list.build(team, sys.box());
  ASSERT_EQ(list.force_shares().team, 2);
  StepContext team_ctx{team, sys.box(), sys.pairs(), list, sys.dt()};
  StepContext one_ctx{one, sys.box(), sys.pairs(), list, sys.dt()};
  ASSERT_TRUE(shares_step_applies(team_ctx));
  std::size_t remote = 0;
  for (const auto& r : list.force_shares().remote) remote += r.size();
  ASSERT_GT(remote, 0u) << "no halo: nothing to wait for";
  with_damping_policy<int>(sys.config().damping, [&](const auto& damping) {
    std::vector<StepSums> scratch;
    for (int step = 0; step < 3; ++step) {
      omp_set_num_threads(2);
      forces_and_update_in_shares(team_ctx, damping, scratch, HoldBackThreadOne{});
      // The list's shares are a team of two: on one thread the force pass and the update take
      // every particle in turn (the same sums).
      omp_set_num_threads(1);
      compute_forces(one_ctx, NoShear{});
      integrate<false>(one_ctx, damping, scratch);
    }
    return 0;
  });
  omp_set_num_threads(saved);
  EXPECT_TRUE(same_bits(team.position, one.position));
  EXPECT_TRUE(same_bits(team.velocity, one.velocity));
  // The steps did something.
  EXPECT_FALSE(same_bits(team.position, sys.state().position));
}
#endif

}  // namespace
}  // namespace vem::dem
