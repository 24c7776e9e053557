#pragma once
// The force pass's divider loop: each contact's scale s = k_n (reach - r) / r, r = sqrt(r2), so
// that the term is d s (force_kernel.hpp). A square root and a division per contact share one
// divider unit, which on some CPUs takes as many doubles at once as the widest vector register
// holds: on the 2-core AMD EPYC here a 512-bit register's eight contacts cost what an SSE2
// register's two did (docs/performance.md). Square root, division, multiplication and
// subtraction are correctly rounded at any vector width and the loop has no sum to reorder and
// no product to fuse: every width gives the same bits (vector_width.hpp).
#include <cstddef>

#include "vector_width.hpp"

namespace vem::dem {

// scale[m] = k_n[m] (reach[m] - sqrt(r2[m])) / sqrt(r2[m]) for m < count, with `w` (which must run
// here). The arrays may be unaligned; scale may not overlap the others.
void contact_scales(VectorWidth w, const double* r2, const double* reach, const double* k_n, double* scale,
                    std::size_t count);

}  // namespace vem::dem
