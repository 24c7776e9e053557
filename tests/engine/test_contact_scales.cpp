// The force pass's divider loop (contact_scales.hpp) at every vector width this CPU runs, against
// the law's formula one contact at a time: the same bits for every count (the vector widths'
// tails), for overlaps from 1e-300 to the whole reach, stiffnesses from 1e-8 to 1e12 N/m, and
// with the entries past `count` left as they were (the AVX-512 tail is a masked store).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "dem/contact_laws.hpp"
#include "dem/contact_scales.hpp"
#include "dem/rng.hpp"

namespace vem::dem {
namespace {

struct Contacts {
  std::vector<double> r2, reach, k_n;
  explicit Contacts(std::size_t n, std::uint64_t seed) : r2(n), reach(n), k_n(n) {
    Random rng(seed);
    for (std::size_t m = 0; m < n; ++m) {
      reach[m] = std::ldexp(0.5 + rng.uniform(), static_cast<int>(rng.uniform() * 40) - 20);  // m
      // Overlap reach - r from a whole reach down to 1e-300 m, and now and then none at all.
      const double overlap = reach[m] * std::pow(10.0, -300.0 * rng.uniform() * rng.uniform());
      const double r = m % 17 == 3 ? reach[m] : reach[m] - overlap;
      r2[m] = r * r;
      k_n[m] = std::pow(10.0, -8.0 + 20.0 * rng.uniform());  // N/m
    }
  }
};

std::vector<VectorWidth> widths_here() {
  std::vector<VectorWidth> out;
  for (VectorWidth w : {VectorWidth::scalar, VectorWidth::sse2, VectorWidth::avx2, VectorWidth::avx512})
    if (runs_here(w)) out.push_back(w);
  return out;
}

TEST(ContactScales, EveryWidthGivesTheLawsBitsForEveryCount) {
  const Contacts c(300, 5);
  for (VectorWidth w : widths_here()) {
    for (std::size_t count : {0u, 1u, 2u, 3u, 4u, 5u, 7u, 8u, 9u, 15u, 16u, 17u, 31u, 255u, 256u, 300u}) {
      constexpr double kUntouched = -12345.0;
      std::vector<double> scale(c.r2.size() + 1, kUntouched);
      contact_scales(w, c.r2.data(), c.reach.data(), c.k_n.data(), scale.data(), count);
      for (std::size_t m = 0; m < count; ++m) {
        const double r = std::sqrt(c.r2[m]);
        const double want = LinearNormal::force(c.k_n[m], c.reach[m] - r) / r;
        ASSERT_EQ(std::bit_cast<std::uint64_t>(scale[m]), std::bit_cast<std::uint64_t>(want))
            << to_string(w) << ", count " << count << ", contact " << m << ": " << scale[m] << " against " << want;
      }
      for (std::size_t m = count; m < scale.size(); ++m)
        ASSERT_EQ(scale[m], kUntouched) << to_string(w) << ", count " << count << ": entry " << m << " written";
    }
  }
}

TEST(ContactScales, UnalignedArraysGiveTheSameBits) {
  const Contacts c(64, 9);
  for (VectorWidth w : widths_here()) {
    std::vector<double> aligned(64), shifted(65);
    contact_scales(w, c.r2.data(), c.reach.data(), c.k_n.data(), aligned.data(), 64);
    // The inputs one double on, the output one double on: every load and store misaligned.
    std::vector<double> r2(65), reach(65), k_n(65);
    for (std::size_t m = 0; m < 64; ++m) r2[m + 1] = c.r2[m], reach[m + 1] = c.reach[m], k_n[m + 1] = c.k_n[m];
    contact_scales(w, r2.data() + 1, reach.data() + 1, k_n.data() + 1, shifted.data() + 1, 64);
    for (std::size_t m = 0; m < 64; ++m)
      ASSERT_EQ(std::bit_cast<std::uint64_t>(shifted[m + 1]), std::bit_cast<std::uint64_t>(aligned[m]))
          << to_string(w) << ", contact " << m;
  }
}

TEST(ContactScales, TheWidestIsOneThatRunsAndAtLeastSse2OnX86) {
  const VectorWidth w = widest_here();
  EXPECT_TRUE(runs_here(w));
  EXPECT_TRUE(runs_here(VectorWidth::scalar));
#if defined(__x86_64__)
  EXPECT_NE(w, VectorWidth::scalar);
#endif
  for (VectorWidth v : widths_here()) EXPECT_LE(static_cast<int>(v), static_cast<int>(w)) << to_string(v);
}

}  // namespace
}  // namespace vem::dem
