#include "contact_scales.hpp"

#include <cmath>

#include "contact_laws.hpp"

#if defined(VEM_HAVE_X86_WIDTHS)
#include <immintrin.h>
#endif

namespace vem::dem {

namespace {

// The law's own formula (contact_laws.hpp); the vector forms do its operations lane by lane:
// (k_n * (reach - r)) / r.
void scales_scalar(const double* r2, const double* reach, const double* k_n, double* scale, std::size_t count) {
  for (std::size_t m = 0; m < count; ++m) {
    const double r = std::sqrt(r2[m]);
    scale[m] = LinearNormal::force(k_n[m], reach[m] - r) / r;
  }
}

#if defined(VEM_HAVE_X86_WIDTHS)
void scales_sse2(const double* r2, const double* reach, const double* k_n, double* scale, std::size_t count) {
  std::size_t m = 0;
  for (; m + 2 <= count; m += 2) {
    const __m128d r = _mm_sqrt_pd(_mm_loadu_pd(r2 + m));
    const __m128d f = _mm_mul_pd(_mm_loadu_pd(k_n + m), _mm_sub_pd(_mm_loadu_pd(reach + m), r));
    _mm_storeu_pd(scale + m, _mm_div_pd(f, r));
  }
  scales_scalar(r2 + m, reach + m, k_n + m, scale + m, count - m);
}

__attribute__((target("avx2"))) void scales_avx2(const double* r2, const double* reach, const double* k_n, double* scale,
                                               std::size_t count) {
  std::size_t m = 0;
  for (; m + 4 <= count; m += 4) {
    const __m256d r = _mm256_sqrt_pd(_mm256_loadu_pd(r2 + m));
    const __m256d f = _mm256_mul_pd(_mm256_loadu_pd(k_n + m), _mm256_sub_pd(_mm256_loadu_pd(reach + m), r));
    _mm256_storeu_pd(scale + m, _mm256_div_pd(f, r));
  }
  scales_sse2(r2 + m, reach + m, k_n + m, scale + m, count - m);
}

// The tail in masked lanes: a lane the mask leaves out is neither computed nor stored (no
// division by the zero it loads, no exception flag).
__attribute__((target("avx512f"))) void scales_avx512(const double* r2, const double* reach, const double* k_n,
                                                      double* scale, std::size_t count) {
  for (std::size_t m = 0; m < count; m += 8) {
    const std::size_t left = count - m;
    const __mmask8 on = left >= 8 ? __mmask8(0xff) : static_cast<__mmask8>((1u << left) - 1u);
    const __m512d r = _mm512_maskz_sqrt_pd(on, _mm512_maskz_loadu_pd(on, r2 + m));
    const __m512d f = _mm512_maskz_mul_pd(on, _mm512_maskz_loadu_pd(on, k_n + m),
                                          _mm512_maskz_sub_pd(on, _mm512_maskz_loadu_pd(on, reach + m), r));
    _mm512_mask_storeu_pd(scale + m, on, _mm512_maskz_div_pd(on, f, r));
  }
}
#endif

}  // namespace

void contact_scales(VectorWidth w, const double* r2, const double* reach, const double* k_n, double* scale,
                    std::size_t count) {
  switch (w) {
#if defined(VEM_HAVE_X86_WIDTHS)
    case VectorWidth::avx512: return scales_avx512(r2, reach, k_n, scale, count);
    case VectorWidth::avx2: return scales_avx2(r2, reach, k_n, scale, count);
    case VectorWidth::sse2: return scales_sse2(r2, reach, k_n, scale, count);
#endif
    default: return scales_scalar(r2, reach, k_n, scale, count);
  }
}

}  // namespace vem::dem
