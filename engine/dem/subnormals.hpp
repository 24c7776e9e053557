#pragma once
// Subnormal numbers (|x| < 2.2e-308) flushed to zero while the engine steps.
//
// Why: under viscous damping a particle without contacts loses a fixed fraction of its velocity
// every step, so within a few thousand steps its velocity, its square in the kinetic energy and
// v dt reach the subnormal range, where each operation costs about a hundred cycles instead of
// a few. `vem bench` measured the early state (few contacts) at 17.8 M particle-steps/s with
// viscous damping and 29.5 - 41 with subnormals flushed (docs/performance.md). Physically such a
// number is zero: a velocity of 1e-308 m/s moves a particle by one r_S in r_S 1e308 s/m, more than
// 1e290 s for any r_S above 1e-18 m.
//
// The scope sets flush-to-zero and denormals-are-zero (SSE's MXCSR) on the calling thread and,
// when `threaded`, on every thread of the OpenMP team the kernels use, and restores each
// thread's previous mode when it ends. Both sides of every pair see the same mode, so Newton's
// third law and the thread-count independence still hold to the last bit. Off x86 it does
// nothing (and the results there keep their subnormals).
#include <vector>

namespace vem::dem {

class FlushSubnormals {
 public:
  explicit FlushSubnormals(bool threaded);
  ~FlushSubnormals();
  FlushSubnormals(const FlushSubnormals&) = delete;
  FlushSubnormals& operator=(const FlushSubnormals&) = delete;

  // True when the calling thread flushes subnormals now.
  static bool active_here();

 private:
  bool threaded_;
  unsigned caller_ = 0;
  std::vector<unsigned> team_;  // previous mode of each team thread, by thread number
};

}  // namespace vem::dem
