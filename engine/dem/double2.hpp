#pragma once
// Two doubles in one SSE2 register, and the few operations the update needs, each also defined
// for a plain double. Every operation is the IEEE operation of the scalar form lane by lane
// (no fused multiply-add, no reordering), so a formula written once as a template over the
// number type gives the same bits in either form. The particle arrays are arrays of Vec3, and
// the update's formulas act on each component alike: read as a flat array of doubles, two
// particles are three registers (integrator.hpp).
#include <bit>
#include <cmath>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#define VEM_HAVE_DOUBLE2 1
#endif

namespace vem::dem {

// |x|, x with the sign of s, and x where v != 0 but +0 where v is +-0, for a plain double.
inline double magnitude(double x) { return std::fabs(x); }
inline double with_sign_of(double x, double s) { return std::copysign(x, s); }
inline double zero_where_zero(double x, double v) {
  const std::uint64_t keep = 0 - static_cast<std::uint64_t>(v != 0.0);  // all ones, or none
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(x) & keep);
}

#if defined(VEM_HAVE_DOUBLE2)

struct Double2 {
  __m128d v;
  Double2() = default;
  explicit Double2(__m128d x) : v(x) {}
  explicit Double2(double x) : v(_mm_set1_pd(x)) {}
  // Lane 0 from a, lane 1 from b.
  Double2(double a, double b) : v(_mm_set_pd(b, a)) {}
  static Double2 load(const double* p) { return Double2(_mm_loadu_pd(p)); }
  void store(double* p) const { _mm_storeu_pd(p, v); }
  double lane0() const { return _mm_cvtsd_f64(v); }
  double lane1() const { return _mm_cvtsd_f64(_mm_unpackhi_pd(v, v)); }
};

inline Double2 operator+(Double2 a, Double2 b) { return Double2(_mm_add_pd(a.v, b.v)); }
inline Double2 operator-(Double2 a, Double2 b) { return Double2(_mm_sub_pd(a.v, b.v)); }
inline Double2 operator*(Double2 a, Double2 b) { return Double2(_mm_mul_pd(a.v, b.v)); }
inline Double2 operator/(Double2 a, Double2 b) { return Double2(_mm_div_pd(a.v, b.v)); }

inline Double2 magnitude(Double2 x) { return Double2(_mm_andnot_pd(_mm_set1_pd(-0.0), x.v)); }
inline Double2 with_sign_of(Double2 x, Double2 s) {
  const __m128d sign = _mm_set1_pd(-0.0);
  return Double2(_mm_or_pd(_mm_andnot_pd(sign, x.v), _mm_and_pd(sign, s.v)));
}
inline Double2 zero_where_zero(Double2 x, Double2 v) {
  return Double2(_mm_and_pd(x.v, _mm_cmpneq_pd(v.v, _mm_setzero_pd())));
}

#endif

}  // namespace vem::dem
