#pragma once
// Spatial order of particles: a permutation that lists them along a Morton (Z-order) curve of
// the box, so that particles close in space are close in memory. A neighbour-list row then reads
// nearby memory instead of random addresses: at 1e5 particles and more (beyond the L2 cache) the
// force kernel runs about 1.7 times faster on a sorted packing (results/bench/micro.json).
#include <cstdint>
#include <span>
#include <vector>

#include "box.hpp"
#include "vec3.hpp"

namespace vem::dem {

// The Morton code of a position on a 1024^3 lattice of the box (30 bits: x in bit 3k, y in
// 3k + 1, z in 3k + 2 of lattice bit k).
std::uint32_t morton_code(const Vec3& p, const PeriodicBox& box);

// Indices 0 .. n-1 ordered by the Morton code of each position on a 1024^3 lattice of the box,
// ties by index: deterministic, and the same on every machine.
std::vector<std::uint32_t> morton_order(std::span<const Vec3> positions, const PeriodicBox& box);

// Reorders `values` by `order`: values'[k] = values[order[k]].
template <class T>
void apply_order(std::vector<T>& values, const std::vector<std::uint32_t>& order) {
  std::vector<T> out;
  out.reserve(order.size());
  for (std::uint32_t i : order) out.push_back(values[i]);
  values = std::move(out);
}

}  // namespace vem::dem
