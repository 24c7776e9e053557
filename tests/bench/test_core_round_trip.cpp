// The core round trip that `vem bench` writes beside every two-thread timing.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "core_round_trip.hpp"

namespace {

TEST(CoreRoundTrip, IsAPlausibleTimeWithTwoHardwareThreadsAndNaNWithOne) {
  const double ns = vem::bench::cache_line_round_trip_ns(3, 200);
  if (std::thread::hardware_concurrency() < 2) {
    EXPECT_TRUE(std::isnan(ns));
    return;
  }
  // A cache line cannot go to another core and back in under a nanosecond, and a trip of a
  // millisecond would mean the two threads took turns on one core.
  EXPECT_GT(ns, 1.0);
  EXPECT_LT(ns, 1e6);
  EXPECT_TRUE(std::isnan(vem::bench::cache_line_round_trip_ns(0, 200)));
}

}  // namespace
