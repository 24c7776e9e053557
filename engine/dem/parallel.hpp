#pragma once
// Loops over particles, threaded with OpenMP, and reductions whose result does not depend on the
// thread count: the range is cut into fixed blocks (independent of the number of threads), each
// block is reduced in index order, and the block results are combined serially in block order.
// A run is therefore bit-identical on 1 or 2 threads, which the resume test relies on.
#include <cstddef>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace vem::dem {

inline constexpr std::size_t kReductionBlock = 1024;

// Below this many particles a loop runs on one thread: forking costs more than it saves, and
// spinning threads on a loaded machine turn microseconds into milliseconds.
inline constexpr long long kParallelMin = 4096;

// body(i) for i in [0, n), in parallel when n >= min_parallel (a loop over blocks of particles
// passes kParallelMin / block size).
template <class Body>
void parallel_for(std::size_t n, Body&& body, long long min_parallel = kParallelMin) {
  const long long count = static_cast<long long>(n);
#pragma omp parallel for schedule(static) if (count >= min_parallel)
  for (long long i = 0; i < count; ++i) body(static_cast<std::size_t>(i));
}

// body(b) for blocks b in [0, blocks) whose costs differ (a half list puts every S-V pair in the
// rows of one species and their reactions in the other's): each thread takes one contiguous run
// of blocks holding an equal share of the cost, so the particles a thread touches stay in its
// cache from pass to pass. `cost_before(b)` is the cost of blocks [0, b), non-decreasing.
// Each block writes only its own particles, so the result does not depend on the split.
template <class Body, class CostBefore>
void parallel_for_blocks(std::size_t blocks, Body&& body, CostBefore&& cost_before, long long min_parallel) {
  const long long count = static_cast<long long>(blocks);
  if (count < min_parallel) {
    for (std::size_t b = 0; b < blocks; ++b) body(b);
    return;
  }
#pragma omp parallel
  {
    int t = 0, threads = 1;
#ifdef _OPENMP
    t = omp_get_thread_num();
    threads = omp_get_num_threads();
#endif
    const double total = static_cast<double>(cost_before(blocks));
    // First block whose cost-before reaches share * total (binary search).
    auto first_at = [&](int share) {
      const double target = total * share / threads;
      std::size_t lo = 0, hi = blocks;
      while (lo < hi) {
        const std::size_t mid = lo + (hi - lo) / 2;
        if (static_cast<double>(cost_before(mid)) < target) lo = mid + 1;
        else hi = mid;
      }
      return lo;
    };
    const std::size_t begin = t == 0 ? 0 : first_at(t);
    const std::size_t end = t + 1 == threads ? blocks : first_at(t + 1);
    for (std::size_t b = begin; b < end; ++b) body(b);
  }
}

// Reduces block(begin, end) -> T over fixed blocks; T needs `T += T`. `partial` is scratch kept
// by the caller so that a per-step reduction allocates nothing once warm.
template <class T, class Block>
T blocked_reduce(std::size_t n, T zero, std::vector<T>& partial, Block&& block) {
  const std::size_t blocks = (n + kReductionBlock - 1) / kReductionBlock;
  if (blocks <= 1) return n == 0 ? zero : block(std::size_t{0}, n);
  partial.assign(blocks, zero);
  const long long count = static_cast<long long>(blocks);
#pragma omp parallel for schedule(static) if (n >= static_cast<std::size_t>(kParallelMin))
  for (long long b = 0; b < count; ++b) {
    const std::size_t begin = static_cast<std::size_t>(b) * kReductionBlock;
    const std::size_t end = begin + kReductionBlock < n ? begin + kReductionBlock : n;
    partial[static_cast<std::size_t>(b)] = block(begin, end);
  }
  T total = zero;
  for (const T& p : partial) total += p;
  return total;
}

template <class T, class Block>
T blocked_reduce(std::size_t n, T zero, Block&& block) {
  std::vector<T> partial;
  return blocked_reduce(n, zero, partial, block);
}

}  // namespace vem::dem
