#include "spatial_order.hpp"

#include <algorithm>
#include <numeric>

namespace vem::dem {

namespace {

// Spreads the low 10 bits of v so that bit k lands on bit 3k.
std::uint32_t spread3(std::uint32_t v) {
  v &= 0x3ffu;
  v = (v | (v << 16)) & 0x030000ffu;
  v = (v | (v << 8)) & 0x0300f00fu;
  v = (v | (v << 4)) & 0x030c30c3u;
  v = (v | (v << 2)) & 0x09249249u;
  return v;
}

std::uint32_t lattice(double x, double edge) {
  const double u = x / edge * 1024.0;
  return u <= 0.0 ? 0u : (u >= 1023.0 ? 1023u : static_cast<std::uint32_t>(u));
}

}  // namespace

std::uint32_t morton_code(const Vec3& p, const PeriodicBox& box) {
  const Vec3 l = box.edges();
  return spread3(lattice(p.x, l.x)) | (spread3(lattice(p.y, l.y)) << 1) | (spread3(lattice(p.z, l.z)) << 2);
}

std::vector<std::uint32_t> morton_order(std::span<const Vec3> positions, const PeriodicBox& box) {
  std::vector<std::uint64_t> key(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const std::uint64_t code = morton_code(positions[i], box);
    key[i] = (code << 32) | static_cast<std::uint64_t>(i);  // ties by index
  }
  std::sort(key.begin(), key.end());
  std::vector<std::uint32_t> order(positions.size());
  for (std::size_t k = 0; k < key.size(); ++k) order[k] = static_cast<std::uint32_t>(key[k] & 0xffffffffu);
  return order;
}

}  // namespace vem::dem
