#include "two_copies.hpp"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <limits>
#include <memory>
#include <stdexcept>

namespace vem::bench {

TwoCopies time_two_copies(const vem::dem::EngineConfig& config, const vem::dem::ParticleState& state,
                          std::uint64_t warmup, std::uint64_t steps, int repeats) {
  if (steps == 0 || repeats < 1) throw std::invalid_argument("time_two_copies: steps and repeats must be positive");
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double alone[2] = {kInf, kInf}, together[2] = {kInf, kInf};
  std::uint64_t first_end = 0;
  bool have_end = false, same = true, whole_team = true;
  const double particle_steps = static_cast<double>(steps) * static_cast<double>(state.size());
  for (int r = 0; r < repeats && whole_team; ++r) {
#pragma omp parallel num_threads(2)
    {
      if (omp_get_num_threads() != 2) {
#pragma omp single
        whole_team = false;
      } else {
        const int t = omp_get_thread_num();
        omp_set_num_threads(1);  // every kernel of this thread's copy runs on it alone
        // A fresh copy, its arrays first touched by this thread, stepped to the timed start.
        auto fresh = [&] {
          auto sys = std::make_unique<vem::dem::System>(config, state);
          sys->advance(warmup);
          return sys;
        };
        auto timed = [&](vem::dem::System& sys, double& best) {
          const auto a = std::chrono::steady_clock::now();
          sys.advance(steps);
          const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - a).count();
          best = std::min(best, ns / particle_steps);
          const auto end = std::bit_cast<std::uint64_t>(sys.kinetic_energy());
#pragma omp critical(vem_two_copies)
          {
            if (!have_end) first_end = end, have_end = true;
            same = same && end == first_end;
          }
        };
        for (int who = 0; who < 2; ++who) {  // each copy alone, the other thread waiting
          std::unique_ptr<vem::dem::System> sys = who == t ? fresh() : nullptr;
#pragma omp barrier
          if (sys) timed(*sys, alone[t]);
#pragma omp barrier
        }
        auto sys = fresh();
#pragma omp barrier
        timed(*sys, together[t]);
      }
    }
  }
  if (!whole_team) throw std::runtime_error("time_two_copies: two threads could not run at once (a team of one came)");
  TwoCopies out;
  out.alone_ns = 0.5 * (alone[0] + alone[1]);
  out.together_ns = std::max(together[0], together[1]);
  out.same_end = same;
  out.end_kinetic_energy = std::bit_cast<double>(first_end);
  return out;
}

}  // namespace vem::bench
