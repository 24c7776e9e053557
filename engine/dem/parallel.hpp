#pragma once
// Loops over particles, threaded with OpenMP, and reductions whose result does not depend on the
// thread count: the range is cut into fixed blocks (independent of the number of threads), each
// block is reduced in index order, and the block results are combined serially in block order.
// A run is therefore bit-identical on 1 or 2 threads, which the resume test relies on.
#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace vem::dem {

inline constexpr std::size_t kReductionBlock = 1024;

// Below this many particles a loop runs on one thread: forking costs more than it saves, and
// spinning threads on a loaded machine turn microseconds into milliseconds.
inline constexpr long long kParallelMin = 4096;

// The team a parallel region opened here would get: one inside another region (no nesting).
inline int team_size_now() {
#ifdef _OPENMP
  return omp_in_parallel() ? 1 : omp_get_max_threads();
#else
  return 1;
#endif
}

// body(t) for every member t in [0, team) of a team split (ForceShares), each in a parallel
// region of `team` threads; a smaller team than asked (inside another parallel region) shares
// the members out, so every t runs exactly once whatever came.
template <class Body>
void for_each_member(int team, Body&& body) {
#pragma omp parallel num_threads(team)
  {
#ifdef _OPENMP
    const int first = omp_get_thread_num(), stride = omp_get_num_threads();
#else
    const int first = 0, stride = 1;
#endif
    for (int t = first; t < team; t += stride) body(t);
  }
}

// body(i) for i in [0, n), in parallel when n >= min_parallel (a loop over blocks of particles
// passes kParallelMin / block size).
template <class Body>
void parallel_for(std::size_t n, Body&& body, long long min_parallel = kParallelMin) {
  const long long count = static_cast<long long>(n);
#pragma omp parallel for schedule(static) if (count >= min_parallel)
  for (long long i = 0; i < count; ++i) body(static_cast<std::size_t>(i));
}

// Runs of particles that every loop splits alike among threads. The protocol stores particles
// species by species, each species in Morton order, so the first half of every species lies in
// about the same half of the box (the Morton curve's first half is z < l_z / 2). A loop that cut
// [0, n) in halves would give one thread most of the first species and the other the rest: with a
// half list every S-V pair sits in an S row and its reaction in a V row, so the two threads would
// trade those particles' cache lines at every pass. Taking the same share of every run keeps the
// particles a thread computes forces for, integrates and lists in its own cache.
struct Segments {
  static constexpr std::size_t kMax = 8;  // more runs than this: species mixed in memory, one run
  std::size_t bounds[kMax + 1] = {0, 0};  // run s is [bounds[s], bounds[s + 1])
  std::size_t count = 0;

  static Segments whole(std::size_t n) {
    Segments s;
    s.bounds[1] = n;
    s.count = n > 0 ? 1 : 0;
    return s;
  }
  // The runs of equal species ids.
  template <class Species>
  static Segments of_species(const Species& species) {
    Segments s;
    const std::size_t n = species.size();
    if (n == 0) return s;
    for (std::size_t i = 1; i < n; ++i)
      if (species[i] != species[i - 1]) {
        if (s.count + 1 == kMax) return whole(n);
        s.bounds[++s.count] = i;
      }
    s.bounds[++s.count] = n;
    return s;
  }
  // The same runs in blocks of `block` particles: a block belongs to the run holding its first
  // particle.
  Segments in_blocks(std::size_t block) const {
    Segments b;
    for (std::size_t k = 1; k <= count; ++k) {
      const std::size_t end = (bounds[k] + block - 1) / block;
      if (end > b.bounds[b.count]) b.bounds[++b.count] = end;
    }
    return b;
  }
};

// The split of parallel_for_blocks below: runs that do not cover every block (stale, or never
// set) would skip blocks, so those are split as one run.
inline const Segments& block_runs(const Segments& runs, std::size_t blocks, Segments& whole) {
  if (runs.count > 0 && runs.bounds[runs.count] >= blocks) return runs;
  whole = Segments::whole(blocks);
  return whole;
}

// Thread t's stretch [begin, end) of run r of `split` (in blocks) among `threads`: the blocks
// from the first whose cost-before reaches t / threads of the run's cost to the first that
// reaches (t + 1) / threads. `cost_before(b)` is the cost of blocks [0, b), non-decreasing.
template <class CostBefore>
std::pair<std::size_t, std::size_t> block_stretch(const Segments& split, std::size_t r, int t, int threads,
                                                  std::size_t blocks, CostBefore&& cost_before) {
  const std::size_t r_begin = split.bounds[r], r_end = std::min(split.bounds[r + 1], blocks);
  const double before = static_cast<double>(cost_before(r_begin));
  const double total = static_cast<double>(cost_before(r_end)) - before;
  auto first_at = [&](int share) {  // binary search
    const double target = before + total * share / threads;
    std::size_t lo = r_begin, hi = r_end;
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (static_cast<double>(cost_before(mid)) < target) lo = mid + 1;
      else hi = mid;
    }
    return lo;
  };
  return {t == 0 ? r_begin : first_at(t), t + 1 == threads ? r_end : first_at(t + 1)};
}

// body(b) for blocks b in [0, blocks) whose costs differ (a half list puts every S-V pair in the
// rows of one species): in every run of `runs` (in blocks), each thread takes one contiguous
// stretch of blocks holding an equal share of that run's cost (block_stretch). Each block
// writes only its own particles, so the result does not depend on the split.
template <class Body, class CostBefore>
void parallel_for_blocks(std::size_t blocks, Body&& body, CostBefore&& cost_before, long long min_parallel,
                         const Segments& runs) {
  const long long count = static_cast<long long>(blocks);
  if (count < min_parallel) {
    for (std::size_t b = 0; b < blocks; ++b) body(b);
    return;
  }
  Segments whole;
  const Segments& split = block_runs(runs, blocks, whole);
#pragma omp parallel
  {
    int t = 0, threads = 1;
#ifdef _OPENMP
    t = omp_get_thread_num();
    threads = omp_get_num_threads();
#endif
    for (std::size_t r = 0; r < split.count; ++r) {
      const auto [begin, end] = block_stretch(split, r, t, threads, blocks, cost_before);
      for (std::size_t b = begin; b < end; ++b) body(b);
    }
  }
}

template <class Body, class CostBefore>
void parallel_for_blocks(std::size_t blocks, Body&& body, CostBefore&& cost_before, long long min_parallel) {
  parallel_for_blocks(blocks, body, cost_before, min_parallel, Segments::whole(blocks));
}

// blocked_reduce's split (parallel_for_blocks): blocks of kReductionBlock particles of equal
// cost, threaded from kParallelMin particles on. Public so that a model of the split replays it.
inline std::size_t reduction_cost_before(std::size_t b) { return b; }
inline long long reduction_min_blocks(std::size_t n) {
  const std::size_t blocks = (n + kReductionBlock - 1) / kReductionBlock;
  return n >= static_cast<std::size_t>(kParallelMin) ? 1 : static_cast<long long>(blocks) + 1;
}

// Reduces block(begin, end) -> T over fixed blocks; T needs `T += T`. `partial` is scratch kept
// by the caller so that a per-step reduction allocates nothing once warm.
template <class T, class Block>
T blocked_reduce(std::size_t n, T zero, std::vector<T>& partial, const Segments& runs, Block&& block) {
  const std::size_t blocks = (n + kReductionBlock - 1) / kReductionBlock;
  if (blocks <= 1) return n == 0 ? zero : block(std::size_t{0}, n);
  partial.assign(blocks, zero);
  auto one = [&](std::size_t b) {
    const std::size_t begin = b * kReductionBlock;
    const std::size_t end = begin + kReductionBlock < n ? begin + kReductionBlock : n;
    partial[b] = block(begin, end);
  };
  // Every block costs the same; each thread takes its share of every run (Segments).
  parallel_for_blocks(blocks, one, reduction_cost_before, reduction_min_blocks(n), runs.in_blocks(kReductionBlock));
  T total = zero;
  for (const T& p : partial) total += p;
  return total;
}

template <class T, class Block>
T blocked_reduce(std::size_t n, T zero, std::vector<T>& partial, Block&& block) {
  return blocked_reduce(n, zero, partial, Segments::whole(n), block);
}

template <class T, class Block>
T blocked_reduce(std::size_t n, T zero, Block&& block) {
  std::vector<T> partial;
  return blocked_reduce(n, zero, partial, block);
}

}  // namespace vem::dem
