#include "phase_times.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <stdexcept>
#include <vector>

#include "dem/force_kernel.hpp"
#include "dem/integrator.hpp"
#include "dem/subnormals.hpp"

namespace vem::bench {

namespace {

using Clock = std::chrono::steady_clock;

// The fastest of `repeats` runs of f, in ns per particle.
template <class F>
double fastest_ns(int repeats, std::size_t particles, F&& f) {
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    f();
    best = std::min(best, std::chrono::duration<double, std::nano>(Clock::now() - t0).count());
  }
  return best / static_cast<double>(particles);
}

template <class Damping>
double update_ns(vem::dem::StepContext& ctx, const Damping& damping, int repeats) {
  std::vector<vem::dem::StepSums> scratch;
  double sink = 0.0;
  // Without the kinetic energy, as at all but one in kEnergyEvery of the stepper's steps.
  const double ns = fastest_ns(repeats, ctx.state.size(), [&] { sink += integrate<false>(ctx, damping, scratch).speed_squared; });
  if (sink < 0.0) throw std::logic_error("time_phases: negative speed");  // keeps the sums live
  return ns;
}

}  // namespace

PhaseTimes time_phases(const vem::dem::System& sys, int repeats) {
  using namespace vem::dem;
  if (sys.frictional()) throw std::invalid_argument("time_phases: needs a frictionless system (half list)");
  if (repeats < 1) throw std::invalid_argument("time_phases: repeats must be at least 1");
  ParticleState st = sys.state();
  NeighborList list(sys.config().skin, ListKind::half);
  StepContext ctx{st, sys.box(), sys.pairs(), list, sys.dt()};
  const std::size_t n = st.size();
  // As System::advance steps (subnormals.hpp): an update of velocities decayed into subnormals
  // would otherwise cost many times a stepped one.
  const FlushSubnormals flush(n >= static_cast<std::size_t>(kParallelMin));
  PhaseTimes t;
  t.build_ns = fastest_ns(repeats, n, [&] { list.build(st, sys.box()); });
  t.forces_ns = fastest_ns(repeats, n, [&] { compute_forces(ctx, NoShear{}); });
  if (list.force_shares().split_now(n))
    t.shares_in_turn_ns = fastest_ns(repeats, n, [&] { compute_forces_shares_in_turn(ctx); });
  double worst = 0.0;
  t.measure_ns = fastest_ns(repeats, n, [&] { worst = std::max(worst, list.displacement(st, sys.box()).worst); });
  if (!(worst < std::numeric_limits<double>::infinity())) throw std::logic_error("time_phases: the list was not built");
  // Last: the update moves the copy (by `repeats` steps of the forces above).
  if (sys.config().damping.kind == DampingKind::fire)
    throw std::invalid_argument("time_phases: damping must be none, local or viscous");
  t.update_ns = with_damping_policy<double>(sys.config().damping,
                                            [&](const auto& policy) { return update_ns(ctx, policy, repeats); });
  return t;
}

}  // namespace vem::bench
