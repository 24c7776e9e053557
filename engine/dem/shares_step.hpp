#pragma once
// An unchecked frictionless step on the force shares' team in one parallel region: each thread
// fills the others' halos, sums its interior entries, waits once, adds the boundary entries
// that name its particles, and then updates those particles at once. After the barrier no
// thread reads another's positions (the halo holds them), so a thread's update need not wait for
// the others' forces, and the step forks once instead of twice. The same kernels as the
// separate passes (half_share, then integrate's shares split): the same bits.
#include <cstddef>
#include <vector>

#include "force_kernel.hpp"
#include "integrator.hpp"
#include "step_context.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace vem::dem {

// True when the step below applies: a half list split for the team a region opened now gets,
// and no rotation.
inline bool shares_step_applies(const StepContext& ctx) {
  return ctx.neighbors.kind() == ListKind::half && !ctx.state.has_rotation() &&
         ctx.neighbors.force_shares().split_now(ctx.state.size());
}

// The moments of the step at which each thread calls `marks(thread, mark)`: a caller that times
// the step's parts (vem bench) passes a clock; the default marks nothing and compiles away.
enum class StepMark {
  entered,   // the region has started on this thread
  exported,  // its halo copies are written
  interior,  // its interior entries are summed (it is about to wait for the others' copies)
  released,  // the wait is over
  boundary,  // its boundary entries are summed
  updated,   // its particles are updated
};
struct NoStepMarks {
  void operator()(int, StepMark) const {}
};

// compute_forces then integrate<false>, for a context where shares_step_applies; the largest
// speed is the shares' maximum (a maximum: the same in any split).
template <class Damping, class Marks = NoStepMarks>
StepSums forces_and_update_in_shares(StepContext& ctx, const Damping& damping, std::vector<StepSums>& scratch,
                                     const Marks& marks = Marks{}) {
  ForceShares& shares = ctx.neighbors.force_shares();
  ParticleState& s = ctx.state;
  const int team = shares.team;
  scratch.assign(static_cast<std::size_t>(team), StepSums{});
  bool whole_team = true;
#pragma omp parallel num_threads(team)
  {
#ifdef _OPENMP
    if (omp_get_num_threads() == team) {
      const int t = omp_get_thread_num();
      marks(t, StepMark::entered);
      detail::export_halo(s, shares, t);
      marks(t, StepMark::exported);
      detail::half_share(ctx, shares, t, [&marks, t] {
        marks(t, StepMark::interior);
#pragma omp barrier
        marks(t, StepMark::released);
      });
      marks(t, StepMark::boundary);
      scratch[static_cast<std::size_t>(t)] = detail::integrate_share(s, ctx.box, damping, ctx.dt, shares, t);
      marks(t, StepMark::updated);
    } else if (omp_get_thread_num() == 0) {
      whole_team = false;  // a smaller team came: the separate passes below
    }
#else
    whole_team = false;
#endif
  }
  if (!whole_team) {
    compute_forces(ctx, NoShear{});
    return integrate<false>(ctx, damping, scratch);
  }
  StepSums all;
  for (const StepSums& p : scratch) all += p;
  return all;
}

}  // namespace vem::dem
