#include "step_parts.hpp"

#include <omp.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "dem/force_kernel.hpp"
#include "dem/integrator.hpp"
#include "dem/rebuild_schedule.hpp"
#include "dem/shares_step.hpp"
#include "dem/subnormals.hpp"

#include "core_round_trip.hpp"

namespace vem::bench {

namespace {

using Clock = std::chrono::steady_clock;
using vem::dem::StepMark;

constexpr std::size_t kMarks = 6;  // StepMark's moments, in their order

// One thread's moments of the current step, a cache line of its own (the marks are written
// while the other threads run).
struct alignas(64) Moments {
  std::array<Clock::time_point, kMarks> at;
};

struct ClockMarks {
  Moments* moments;
  void operator()(int t, StepMark m) const { moments[t].at[static_cast<std::size_t>(m)] = Clock::now(); }
};

double ns(Clock::duration d) { return std::chrono::duration<double, std::nano>(d).count(); }

// `steps` steps of the system's state into `st` on a half list rebuilt by the stepper's rule
// (RebuildSchedule), `step(ctx)` taking each and returning its sums; returns the builds.
template <class Step>
std::uint64_t run_steps(const vem::dem::System& sys, std::uint64_t steps, vem::dem::ParticleState& st, Step&& step) {
  using namespace vem::dem;
  st = sys.state();
  NeighborList list(sys.config().skin, ListKind::half);
  StepContext ctx{st, sys.box(), sys.pairs(), list, sys.dt()};
  RebuildSchedule schedule;
  bool due = schedule.start(ctx);
  std::uint64_t builds = 0;
  for (std::uint64_t k = 0; k < steps; ++k) {
    if (due) {
      list.build(st, sys.box());
      schedule.rebuilt(ctx);
      ++builds;
    }
    const StepSums sums = step(ctx);
    due = schedule.after_step(ctx, sums.speed_squared, ctx.dt);
  }
  return builds;
}

// The team's run: every step through forces_and_update_in_shares with the clock's marks.
template <class Damping>
StepParts team_run(const vem::dem::System& sys, const Damping& damping, std::uint64_t steps, vem::dem::ParticleState& st) {
  using namespace vem::dem;
  const int team = omp_get_max_threads();
  std::vector<Moments> moments(static_cast<std::size_t>(team));
  std::vector<StepSums> scratch;
  StepParts p;
  p.shares.resize(static_cast<std::size_t>(team));
  p.steps = steps;
  Clock::duration whole{};
  p.builds = run_steps(sys, steps, st, [&](StepContext& ctx) {
    if (!shares_step_applies(ctx) || ctx.neighbors.force_shares().team != team)
      throw std::invalid_argument("time_step_parts: the half list does not split on this team of " + std::to_string(team) +
                                  " threads (too few particles, or a team of one)");
    const auto t0 = Clock::now();
    const StepSums sums = forces_and_update_in_shares(ctx, damping, scratch, ClockMarks{moments.data()});
    const auto t1 = Clock::now();
    whole += t1 - t0;
    for (std::size_t t = 0; t < p.shares.size(); ++t) {
      const auto& m = moments[t].at;
      StepParts::Share& s = p.shares[t];
      s.start_ns += ns(m[0] - t0);
      s.export_ns += ns(m[1] - m[0]);
      s.interior_ns += ns(m[2] - m[1]);
      s.wait_ns += ns(m[3] - m[2]);
      s.boundary_ns += ns(m[4] - m[3]);
      s.update_ns += ns(m[5] - m[4]);
      s.end_ns += ns(t1 - m[5]);
    }
    // Each thread's entries in the list of this step (after the run: of its last build).
    const ForceShares& shares = ctx.neighbors.force_shares();
    for (std::size_t t = 0; t < p.shares.size(); ++t) {
      StepParts::Share& s = p.shares[t];
      s.interior_entries = 0;
      for (const ForceShares::Rows& r : shares.rows[t])
        s.interior_entries += ctx.neighbors.offsets()[r.end] - ctx.neighbors.offsets()[r.begin];
      s.boundary_entries = shares.boundary[t].size();
    }
    return sums;
  });
  const double per = static_cast<double>(steps) * static_cast<double>(st.size());
  for (StepParts::Share& s : p.shares)
    for (double* v : {&s.start_ns, &s.export_ns, &s.interior_ns, &s.wait_ns, &s.boundary_ns, &s.update_ns, &s.end_ns})
      *v /= per;
  p.team_step_ns = ns(whole) / per;
  return p;
}

// The one-thread run over the same steps: the separate passes the stepper takes on one thread.
template <class Damping>
void one_thread_run(const vem::dem::System& sys, const Damping& damping, std::uint64_t steps, vem::dem::ParticleState& st,
                    double& forces_ns, double& update_ns, std::uint64_t& builds) {
  using namespace vem::dem;
  std::vector<StepSums> scratch;
  Clock::duration forces{}, update{};
  builds = run_steps(sys, steps, st, [&](StepContext& ctx) {
    const auto t0 = Clock::now();
    compute_forces(ctx, NoShear{});
    const auto t1 = Clock::now();
    const StepSums sums = integrate<false>(ctx, damping, scratch);
    const auto t2 = Clock::now();
    forces += t1 - t0;
    update += t2 - t1;
    return sums;
  });
  const double per = static_cast<double>(steps) * static_cast<double>(st.size());
  forces_ns = ns(forces) / per;
  update_ns = ns(update) / per;
}

bool same_positions(const vem::dem::ParticleState& a, const vem::dem::ParticleState& b) {
  return a.size() == b.size() &&
         std::memcmp(a.position.data(), b.position.data(), a.size() * sizeof(vem::dem::Vec3)) == 0;
}

}  // namespace

StepParts time_step_parts(const vem::dem::System& sys, std::uint64_t steps, int repeats) {
  using namespace vem::dem;
  if (sys.frictional()) throw std::invalid_argument("time_step_parts: needs a frictionless system (half list)");
  if (steps < 1 || repeats < 1) throw std::invalid_argument("time_step_parts: steps and repeats must be at least 1");
  if (sys.config().damping.kind == DampingKind::fire)
    throw std::invalid_argument("time_step_parts: damping must be none, local or viscous");
  const int team = omp_get_max_threads();
  if (team < 2) throw std::invalid_argument("time_step_parts: needs a team of at least two threads");
  const double trip = cache_line_round_trip_ns();
  // As System::advance steps (subnormals.hpp): on the calling thread and the team's.
  const FlushSubnormals flush(true);
  return with_damping_policy<StepParts>(sys.config().damping, [&](const auto& damping) {
    StepParts best;
    ParticleState team_end, one_end;
    double forces = 0.0, update = 0.0;
    std::uint64_t one_builds = 0;
    bool same = true;
    for (int r = 0; r < repeats; ++r) {
      omp_set_num_threads(1);
      one_thread_run(sys, damping, steps, one_end, forces, update, one_builds);
      omp_set_num_threads(team);
      if (r == 0 || forces + update < best.one_step_ns()) best.one_forces_ns = forces, best.one_update_ns = update;
      StepParts p = team_run(sys, damping, steps, team_end);
      same = same && same_positions(team_end, one_end) && p.builds == one_builds;
      if (r == 0 || p.team_step_ns < best.team_step_ns) {
        p.one_forces_ns = best.one_forces_ns, p.one_update_ns = best.one_update_ns;
        best = p;
      }
    }
    best.same_end = same;
    best.round_trip_ns = trip;
    return best;
  });
}

std::string step_parts_table(const std::vector<std::pair<std::string, StepParts>>& runs) {
  std::string out;
  char line[512];
  for (const auto& [state, p] : runs)
    for (std::size_t t = 0; t < p.shares.size(); ++t) {
      const StepParts::Share& s = p.shares[t];
      std::snprintf(line, sizeof line,
                    "| %s | %.0f | %zu of %zu | %zu | %zu | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | "
                    "%.2f | %.2fx | %s |\n",
                    state.c_str(), p.round_trip_ns, t + 1, p.shares.size(), s.interior_entries, s.boundary_entries, s.start_ns, s.export_ns,
                    s.interior_ns, s.wait_ns, s.boundary_ns, s.update_ns, s.end_ns, p.team_step_ns, p.one_forces_ns, p.one_update_ns,
                    p.one_step_ns() / static_cast<double>(p.shares.size()), p.one_step_ns() / p.team_step_ns,
                    p.same_end ? "yes" : "NO");
      out += line;
    }
  if (out.empty()) return out;
  return "| state | core round trip, ns | thread | interior entries | boundary entries | region start | halo copies | interior | wait for the "
         "copies | boundary | update | wait at the end | the team's step | one thread: forces | one thread: update | its share per thread | "
         "the team's gain | the same end |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n" +
         out;
}

}  // namespace vem::bench
