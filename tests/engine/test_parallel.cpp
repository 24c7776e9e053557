// The thread split of parallel.hpp: species runs, every block once, each thread's share of each
// run contiguous and balanced by cost, reductions independent of the split.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "dem/parallel.hpp"
#include "dem/rng.hpp"

namespace vem::dem {
namespace {

TEST(Segments, RunsOfOneSpecies) {
  const std::vector<std::uint8_t> species = {0, 0, 0, 1, 1, 0, 2};
  const Segments s = Segments::of_species(species);
  ASSERT_EQ(s.count, 4u);
  const std::size_t want[] = {0, 3, 5, 6, 7};
  for (std::size_t k = 0; k <= s.count; ++k) EXPECT_EQ(s.bounds[k], want[k]) << k;
  // In blocks of 2 particles: a block belongs to the run of its first particle; empty runs go.
  const Segments b = s.in_blocks(2);
  ASSERT_EQ(b.count, 3u);
  const std::size_t want_b[] = {0, 2, 3, 4};
  for (std::size_t k = 0; k <= b.count; ++k) EXPECT_EQ(b.bounds[k], want_b[k]) << k;
}

TEST(Segments, MixedSpeciesAreOneRun) {
  std::vector<std::uint8_t> species;
  for (int i = 0; i < 100; ++i) species.push_back(static_cast<std::uint8_t>(i % 3 == 0));
  const Segments s = Segments::of_species(species);
  ASSERT_EQ(s.count, 1u);
  EXPECT_EQ(s.bounds[0], 0u);
  EXPECT_EQ(s.bounds[1], 100u);
  EXPECT_EQ(Segments::of_species(std::vector<std::uint8_t>{}).count, 0u);
}

#ifdef _OPENMP
TEST(ParallelForBlocks, EachThreadTakesItsShareOfEveryRun) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(2);
  // Two runs of 40 and 60 blocks; the second run's blocks cost three times the first's.
  const std::size_t blocks = 100;
  std::vector<std::size_t> cost_before(blocks + 1, 0);
  for (std::size_t b = 0; b < blocks; ++b) cost_before[b + 1] = cost_before[b] + (b < 40 ? 1 : 3);
  Segments runs;
  runs.count = 2;
  runs.bounds[0] = 0, runs.bounds[1] = 40, runs.bounds[2] = 100;
  std::vector<int> owner(blocks, -1), visits(blocks, 0);
  parallel_for_blocks(
      blocks,
      [&](std::size_t b) {
        owner[b] = omp_get_thread_num();
        ++visits[b];  // each block has one writer
      },
      [&](std::size_t b) { return cost_before[b]; }, 1, runs);
  omp_set_num_threads(saved);
  for (std::size_t b = 0; b < blocks; ++b) EXPECT_EQ(visits[b], 1) << b;
  // Thread 0 takes the first half of each run, thread 1 the second.
  for (std::size_t b = 0; b < 20; ++b) EXPECT_EQ(owner[b], 0) << b;
  for (std::size_t b = 20; b < 40; ++b) EXPECT_EQ(owner[b], 1) << b;
  for (std::size_t b = 40; b < 70; ++b) EXPECT_EQ(owner[b], 0) << b;
  for (std::size_t b = 70; b < 100; ++b) EXPECT_EQ(owner[b], 1) << b;
}
#endif

TEST(BlockedReduce, SumDoesNotDependOnTheRuns) {
  Random rng(5);
  std::vector<double> x(20000);
  for (double& v : x) v = rng.uniform(-1.0, 1.0) * 1e3;
  auto sum = [&](std::size_t b, std::size_t e) {
    double s = 0.0;
    for (std::size_t i = b; i < e; ++i) s += x[i];
    return s;
  };
  std::vector<double> scratch;
  const double whole = blocked_reduce(x.size(), 0.0, scratch, Segments::whole(x.size()), sum);
  Segments runs;
  runs.count = 3;
  runs.bounds[0] = 0, runs.bounds[1] = 7000, runs.bounds[2] = 12345, runs.bounds[3] = x.size();
  double split = 0.0;
  for (int threads : {1, 2}) {
#ifdef _OPENMP
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
#endif
    split = blocked_reduce(x.size(), 0.0, scratch, runs, sum);
#ifdef _OPENMP
    omp_set_num_threads(saved);
#endif
    EXPECT_EQ(std::memcmp(&whole, &split, sizeof(double)), 0) << threads << " threads";
  }
  // Runs that do not cover the range (never set, or from fewer particles) split it as one run:
  // no block is skipped.
  for (const Segments& stale : {Segments{}, Segments::whole(5000)}) {
#ifdef _OPENMP
    const int saved = omp_get_max_threads();
    omp_set_num_threads(2);
#endif
    const double s = blocked_reduce(x.size(), 0.0, scratch, stale, sum);
#ifdef _OPENMP
    omp_set_num_threads(saved);
#endif
    EXPECT_EQ(std::memcmp(&whole, &s, sizeof(double)), 0);
  }
  // The blocks are fixed: the serial sum of the per-block sums in block order.
  double expect = 0.0;
  for (std::size_t b = 0; b < x.size(); b += kReductionBlock) expect += sum(b, std::min(x.size(), b + kReductionBlock));
  EXPECT_EQ(std::memcmp(&whole, &expect, sizeof(double)), 0);
}

}  // namespace
}  // namespace vem::dem
