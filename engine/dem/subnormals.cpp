#include "subnormals.hpp"

#if defined(__SSE2__)
#include <xmmintrin.h>
#define VEM_HAVE_MXCSR 1
#endif

#ifdef _OPENMP
#include <omp.h>
#endif

namespace vem::dem {

namespace {

#ifdef VEM_HAVE_MXCSR
constexpr unsigned kFlushBits = 0x8040u;  // FTZ (bit 15) | DAZ (bit 6)
unsigned enter() {
  const unsigned old = _mm_getcsr();
  _mm_setcsr(old | kFlushBits);
  return old;
}
void leave(unsigned old) { _mm_setcsr(old); }
#else
unsigned enter() { return 0; }
void leave(unsigned) {}
#endif

}  // namespace

FlushSubnormals::FlushSubnormals(bool threaded) : threaded_(threaded) {
#ifdef _OPENMP
  // The team first: a thread the runtime starts here copies the caller's mode, which must
  // still be the caller's own, or restoring it would leave that thread flushing.
  if (threaded_) {
    team_.assign(static_cast<std::size_t>(omp_get_max_threads()), 0u);
#pragma omp parallel
    {
      const int t = omp_get_thread_num();
      if (t != 0 && static_cast<std::size_t>(t) < team_.size()) team_[static_cast<std::size_t>(t)] = enter();
    }
  }
#endif
  caller_ = enter();
}

FlushSubnormals::~FlushSubnormals() {
#ifdef _OPENMP
  if (threaded_) {
#pragma omp parallel
    {
      const int t = omp_get_thread_num();
      if (t != 0 && static_cast<std::size_t>(t) < team_.size()) leave(team_[static_cast<std::size_t>(t)]);
    }
  }
#endif
  leave(caller_);
}

bool FlushSubnormals::active_here() {
#ifdef VEM_HAVE_MXCSR
  return (_mm_getcsr() & kFlushBits) == kFlushBits;
#else
  return false;
#endif
}

}  // namespace vem::dem
