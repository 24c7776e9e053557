#pragma once
// Four doubles in GCC's generic vector type, with the operations the update needs, each the IEEE
// operation of the scalar form lane by lane, as Double2's are (double2.hpp). Nothing here names
// an instruction set: inlined into a function compiled for AVX2 (integrator.hpp, chosen at run
// time: vector_width.hpp) each operation is one 256-bit instruction; elsewhere it would be two
// SSE2 ones. A damping policy's formula, a template over the number type, then gives the same
// bits in all three forms.
#include <cstdint>

#include "vector_width.hpp"

// GCC only: Clang rejects a 256-bit vector argument to a function not compiled for AVX even
// where it is inlined (the default-target helpers below, called from integrate_quads), so a
// Clang build (the scene parser's fuzzer) takes integrate_pairs: the same bits.
#if defined(VEM_HAVE_X86_WIDTHS) && !defined(__clang__)
#define VEM_HAVE_DOUBLE4 1

#include <immintrin.h>  // for the kernels that take Double4 (the permutations of integrate_quads)

// A 256-bit vector passed by value is passed in one way with AVX and in another without, and GCC
// warns at every such function compiled without it (-Wpsabi, silenced in CMakeLists.txt). Every
// function here is always inlined, and so are the damping policies' (damping.hpp): none is ever
// called across the two.

namespace vem::dem {

struct Double4 {
  typedef double V __attribute__((vector_size(32)));
  typedef std::int64_t M __attribute__((vector_size(32)));  // a lane mask: all ones or none
  V v;
  Double4() = default;
  [[gnu::always_inline]] explicit Double4(V x) : v(x) {}
  [[gnu::always_inline]] explicit Double4(double x) : v(V{x, x, x, x}) {}
  [[gnu::always_inline]] Double4(double a, double b, double c, double d) : v(V{a, b, c, d}) {}
  [[gnu::always_inline]] static Double4 load(const double* p) {
    V x;
    __builtin_memcpy(&x, p, sizeof x);
    return Double4(x);
  }
  [[gnu::always_inline]] void store(double* p) const { __builtin_memcpy(p, &v, sizeof v); }
  [[gnu::always_inline]] static M bits(V x) { return (M)x; }       // the same 256 bits, as lane masks
  [[gnu::always_inline]] static V from_bits(M m) { return (V)m; }
};

[[gnu::always_inline]] inline Double4 operator+(Double4 a, Double4 b) { return Double4(a.v + b.v); }
[[gnu::always_inline]] inline Double4 operator-(Double4 a, Double4 b) { return Double4(a.v - b.v); }
[[gnu::always_inline]] inline Double4 operator*(Double4 a, Double4 b) { return Double4(a.v * b.v); }
[[gnu::always_inline]] inline Double4 operator/(Double4 a, Double4 b) { return Double4(a.v / b.v); }

[[gnu::always_inline]] inline Double4 magnitude(Double4 x) {
  const Double4::M sign = Double4::bits(Double4::V{-0.0, -0.0, -0.0, -0.0});
  return Double4(Double4::from_bits(Double4::bits(x.v) & ~sign));
}
[[gnu::always_inline]] inline Double4 with_sign_of(Double4 x, Double4 s) {
  const Double4::M sign = Double4::bits(Double4::V{-0.0, -0.0, -0.0, -0.0});
  return Double4(Double4::from_bits((Double4::bits(x.v) & ~sign) | (Double4::bits(s.v) & sign)));
}
[[gnu::always_inline]] inline Double4 zero_where_zero(Double4 x, Double4 v) {
  return Double4(Double4::from_bits(Double4::bits(x.v) & (v.v != Double4::V{0.0, 0.0, 0.0, 0.0})));
}

// PeriodicBox::wrap_lanes, lane by lane, the same comparisons and the one subtraction (box.hpp).
[[gnu::always_inline]] inline Double4 wrap_lanes(Double4 x, Double4 l) {
  const Double4::V zero{0.0, 0.0, 0.0, 0.0};
  const Double4::M shift = ((x.v >= l.v) & Double4::bits(l.v)) | ((x.v < zero) & Double4::bits(-l.v));
  const Double4::V once = x.v - Double4::from_bits(shift);
  return Double4(Double4::from_bits(Double4::bits(once) & ~(once >= l.v)));
}

}  // namespace vem::dem

#endif
