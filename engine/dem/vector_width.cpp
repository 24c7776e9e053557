#include "vector_width.hpp"

namespace vem::dem {

std::string_view to_string(VectorWidth w) {
  switch (w) {
    case VectorWidth::scalar: return "scalar";
    case VectorWidth::sse2: return "sse2";
    case VectorWidth::avx2: return "avx2";
    case VectorWidth::avx512: return "avx512";
  }
  return "?";
}

bool runs_here(VectorWidth w) {
  switch (w) {
    case VectorWidth::scalar: return true;
#if defined(VEM_HAVE_X86_WIDTHS)
    // GCC's checks read CPUID and, for AVX and AVX-512, whether the OS saves those registers.
    case VectorWidth::sse2: return true;
    case VectorWidth::avx2: return __builtin_cpu_supports("avx2");
    case VectorWidth::avx512: return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
#else
    default: return false;
#endif
  }
  return false;
}

VectorWidth widest_here() {
  for (VectorWidth w : {VectorWidth::avx512, VectorWidth::avx2, VectorWidth::sse2})
    if (runs_here(w)) return w;
  return VectorWidth::scalar;
}

}  // namespace vem::dem
