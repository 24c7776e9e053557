#pragma once
// An unchecked frictionless step on the force shares' team in one parallel region: each thread
// fills the others' halos, sums its interior entries, waits until the others' copies into its
// halo are written, adds the boundary entries that name its particles, and then updates those
// particles at once. No thread reads another's positions (the halo holds them), so a thread's
// update need not wait for the others' forces, and the step forks once instead of twice. The
// same kernels as the separate passes (half_share, then integrate's shares split): the same bits.
#include <atomic>
#include <cstddef>
#include <thread>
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

namespace detail {

// One thread's word "my copies into the others' halos are written", a cache line of its own.
struct alignas(64) HaloWritten {
  std::atomic<int> done{0};
};
inline constexpr int kMaxSignalled = 16;  // larger teams wait at a barrier instead

// Until every other thread of the team has set its word. A barrier here waited also for the
// slower thread's interior entries, which the copies do not need: the threads' imbalance
// before the wait and after it then added up (vem bench's step part by part); now only the
// region's end waits for the slower thread.
inline void wait_for_halo_copies(const HaloWritten* written, int team, int t) {
  for (int u = 0; u < team; ++u) {
    if (u == t) continue;
    for (int spins = 0; written[u].done.load(std::memory_order_acquire) == 0; ++spins) {
#if defined(__x86_64__) || defined(__i386__)
      if (spins < 4096) {
        __builtin_ia32_pause();
        continue;
      }
#endif
      std::this_thread::yield();  // the other thread may be waiting for a core
    }
  }
}

}  // namespace detail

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
  // This step's words, all 0 before the region opens (its fork orders these stores before any
  // thread's), each set once in it; the region's end orders every read of a halo in it before
  // the next step's copies.
  detail::HaloWritten written[detail::kMaxSignalled];
  const bool signalled = team <= detail::kMaxSignalled;
#pragma omp parallel num_threads(team)
  {
#ifdef _OPENMP
    if (omp_get_num_threads() == team) {
      const int t = omp_get_thread_num();
      marks(t, StepMark::entered);
      detail::export_halo(s, shares, t);
      if (signalled) written[t].done.store(1, std::memory_order_release);
      marks(t, StepMark::exported);
      detail::half_share(ctx, shares, t, [&marks, &written, signalled, team, t] {
        marks(t, StepMark::interior);
        if (signalled) {
          detail::wait_for_halo_copies(written, team, t);
        } else {
#pragma omp barrier
        }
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
