#pragma once
// Which vector width a kernel may use on this CPU, chosen at run time. The release build targets
// generic x86-64 (SSE2); a kernel whose every operation is correctly rounded lane by lane
// (addition, subtraction, multiplication, division, square root: no sum reordered, no product
// fused, which -ffp-contract=off guarantees) gives the same bits at any width, so it may also be
// compiled for AVX2 or AVX-512 (a target attribute) and pick the widest the CPU runs. Results,
// and the cached cases, then stay those of the generic build on every machine.
#include <string_view>

#if defined(__GNUC__) && defined(__x86_64__)
#define VEM_HAVE_X86_WIDTHS 1
#endif

namespace vem::dem {

enum class VectorWidth : unsigned char {
  scalar,  // one double at a time (any CPU)
  sse2,    // two (x86-64)
  avx2,    // four (x86 with AVX2, the OS saving its registers)
  avx512,  // eight, and masked 256-bit operations (AVX-512F and VL, likewise)
};

std::string_view to_string(VectorWidth w);
bool runs_here(VectorWidth w);  // this CPU and OS can run it
VectorWidth widest_here();      // the widest one that does

}  // namespace vem::dem
