#include "core_round_trip.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <limits>
#include <thread>
#include <vector>

namespace vem::bench {

double cache_line_round_trip_ns(int batches, int per_batch) {
  if (std::thread::hardware_concurrency() < 2 || batches < 1 || per_batch < 1)
    return std::numeric_limits<double>::quiet_NaN();
  // Odd values are this thread's serve, even ones the partner's return. Each on its own line.
  alignas(64) std::atomic<std::uint64_t> turn{0};
  alignas(64) std::atomic<bool> stop{false};
  std::thread partner([&] {
    std::uint64_t seen = 0;
    while (true) {
      const std::uint64_t t = turn.load(std::memory_order_acquire);
      if (t != seen && t % 2 == 1) {
        seen = t + 1;
        turn.store(seen, std::memory_order_release);
      } else if (stop.load(std::memory_order_relaxed)) {
        return;
      }
    }
  });
  std::vector<double> mean_ns;
  std::uint64_t t = 0;
  for (int b = 0; b < batches; ++b) {
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < per_batch; ++k) {
      turn.store(t + 1, std::memory_order_release);
      t += 2;
      while (turn.load(std::memory_order_acquire) != t) {
      }
    }
    mean_ns.push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count() /
                      per_batch);
  }
  stop.store(true, std::memory_order_relaxed);
  partner.join();
  std::nth_element(mean_ns.begin(), mean_ns.begin() + static_cast<long>(mean_ns.size() / 2), mean_ns.end());
  return mean_ns[mean_ns.size() / 2];
}

}  // namespace vem::bench
