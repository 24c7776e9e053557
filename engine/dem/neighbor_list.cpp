#include "neighbor_list.hpp"

#include "parallel.hpp"

#include <algorithm>
#include <cmath>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace vem::dem {

namespace {

int thread_count() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

int cell_index_1d(double x, double cell, int n) {
  int c = static_cast<int>(x / cell);
  return c < 0 ? 0 : (c >= n ? n - 1 : c);
}

}  // namespace

int NeighborList::Grid::cell_of(const Vec3& p) const {
  const int cx = cell_index_1d(p.x, cell[0], n[0]);
  const int cy = cell_index_1d(p.y, cell[1], n[1]);
  const int cz = cell_index_1d(p.z, cell[2], n[2]);
  return (cz * n[1] + cy) * n[0] + cx;
}

void NeighborList::bin(const ParticleState& state, const PeriodicBox& box) {
  std::size_t species_count = 0;
  for (auto s : state.species) species_count = std::max<std::size_t>(species_count, s + 1u);
  grids_.resize(species_count);
  for (auto& g : grids_) {
    g.count = 0;
    g.r_max = 0.0;
  }
  for (std::size_t i = 0; i < state.size(); ++i) {
    Grid& g = grids_[state.species[i]];
    ++g.count;
    g.r_max = std::max(g.r_max, state.radius[i]);
  }
  const double edges[3] = {box.edges().x, box.edges().y, box.edges().z};
  for (auto& g : grids_) {
    if (g.count == 0) continue;
    const double one_per_cell = std::cbrt(box.volume() / static_cast<double>(g.count));
    const double target = std::max(2.0 * g.r_max + skin_, one_per_cell);
    for (int d = 0; d < 3; ++d) {
      g.n[d] = std::max(1, static_cast<int>(edges[d] / target));
      g.cell[d] = edges[d] / g.n[d];
    }
    g.start.assign(static_cast<std::size_t>(g.n[0]) * g.n[1] * g.n[2] + 1, 0);
  }
  // Counting sort by cell; indices ascend within a cell because i ascends.
  for (std::size_t i = 0; i < state.size(); ++i) {
    Grid& g = grids_[state.species[i]];
    ++g.start[static_cast<std::size_t>(g.cell_of(state.position[i])) + 1];
  }
  for (auto& g : grids_) {
    if (g.count == 0) continue;
    for (std::size_t c = 1; c < g.start.size(); ++c) g.start[c] += g.start[c - 1];
    g.members.resize(g.count);
    g.packed.resize(g.count);
  }
  std::vector<std::vector<std::uint32_t>> fill(grids_.size());
  for (std::size_t b = 0; b < grids_.size(); ++b)
    if (grids_[b].count) fill[b].assign(grids_[b].start.begin(), grids_[b].start.end() - 1);
  for (std::size_t i = 0; i < state.size(); ++i) {
    const std::size_t b = state.species[i];
    Grid& g = grids_[b];
    const std::uint32_t slot = fill[b][static_cast<std::size_t>(g.cell_of(state.position[i]))]++;
    g.members[slot] = static_cast<std::uint32_t>(i);
    g.packed[slot] = {state.position[i], state.radius[i]};
  }
}

void NeighborList::scan_row(std::size_t i, const ParticleState& state, const PeriodicBox& box,
                            std::vector<std::uint32_t>& out) const {
  const Vec3 xi = state.position[i];
  const double ri = state.radius[i];
  const double r_max_a = grids_[state.species[i]].r_max;
  for (const Grid& g : grids_) {
    if (g.count == 0) continue;
    const double reach = r_max_a + g.r_max + skin_;
    const int home[3] = {cell_index_1d(xi.x, g.cell[0], g.n[0]),
                         cell_index_1d(xi.y, g.cell[1], g.n[1]),
                         cell_index_1d(xi.z, g.cell[2], g.n[2])};
    // Cells to visit per dimension: the stencil, or the whole row when the stencil wraps onto itself.
    int lo[3], count[3];
    for (int d = 0; d < 3; ++d) {
      const int w = static_cast<int>(std::ceil(reach / g.cell[d]));
      if (2 * w + 1 >= g.n[d]) {
        lo[d] = 0;
        count[d] = g.n[d];
      } else {
        lo[d] = home[d] - w;
        count[d] = 2 * w + 1;
      }
    }
    // lo >= -w and lo + count <= n + w when the stencil is narrower than the grid: one
    // conditional shift wraps an index (no modulo in the loop).
    auto wrap = [](int c, int n) { return c < 0 ? c + n : (c >= n ? c - n : c); };
    for (int dz = 0; dz < count[2]; ++dz) {
      const int cz = wrap(lo[2] + dz, g.n[2]);
      for (int dy = 0; dy < count[1]; ++dy) {
        const int cy = wrap(lo[1] + dy, g.n[1]);
        const std::size_t row = (static_cast<std::size_t>(cz) * g.n[1] + cy) * g.n[0];
        for (int dx = 0; dx < count[0]; ++dx) {
          const std::size_t c = row + static_cast<std::size_t>(wrap(lo[0] + dx, g.n[0]));
          const std::uint32_t end = g.start[c + 1];
          for (std::uint32_t k = g.start[c]; k < end; ++k) {
            const Grid::Entry& e = g.packed[k];
            const Vec3 d = box.min_image(xi - e.position);
            const double cut = ri + e.radius + skin_;
            if (dot(d, d) < cut * cut && g.members[k] != i) out.push_back(g.members[k]);
          }
        }
      }
    }
  }
}

void NeighborList::build(const ParticleState& state, const PeriodicBox& box) {
  const std::size_t n = state.size();
  bin(state, box);
  const int threads = n >= static_cast<std::size_t>(kParallelMin) ? thread_count() : 1;
  thread_rows_.resize(static_cast<std::size_t>(threads));
  counts_.resize(n);
#pragma omp parallel num_threads(threads)
  {
#ifdef _OPENMP
    const int t = omp_get_thread_num();
#else
    const int t = 0;
#endif
    // Contiguous chunks in thread order: the concatenation is the rows in particle order.
    const std::size_t begin = n * static_cast<std::size_t>(t) / static_cast<std::size_t>(threads);
    const std::size_t end = n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(threads);
    auto& rows = thread_rows_[static_cast<std::size_t>(t)];
    rows.clear();
    for (std::size_t i = begin; i < end; ++i) {
      const std::size_t before = rows.size();
      scan_row(i, state, box, rows);
      counts_[i] = static_cast<std::uint32_t>(rows.size() - before);
    }
  }
  offsets_.resize(n + 1);
  offsets_[0] = 0;
  for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] = offsets_[i] + counts_[i];
  indices_.resize(offsets_[n]);
  std::size_t at = 0;
  for (const auto& rows : thread_rows_) {
    std::copy(rows.begin(), rows.end(), indices_.begin() + static_cast<std::ptrdiff_t>(at));
    at += rows.size();
  }
  reference_position_ = state.position;
  reference_radius_ = state.radius;
  ++builds_;
}

std::size_t NeighborList::memory_bytes() const {
  std::size_t b = (counts_.capacity() + offsets_.capacity() + indices_.capacity()) * sizeof(std::uint32_t) +
                  reference_position_.capacity() * sizeof(Vec3) + reference_radius_.capacity() * sizeof(double);
  for (const auto& rows : thread_rows_) b += rows.capacity() * sizeof(std::uint32_t);
  for (const auto& g : grids_)
    b += (g.start.capacity() + g.members.capacity()) * sizeof(std::uint32_t) + g.packed.capacity() * sizeof(Grid::Entry);
  return b;
}

bool NeighborList::needs_rebuild(const ParticleState& state, const PeriodicBox& box) const {
  const std::size_t n = state.size();
  if (reference_position_.size() != n || offsets_.size() != n + 1) return true;
  const double limit = skin_ / 2;
  double worst = 0.0;
  const long long count = static_cast<long long>(n);
#pragma omp parallel for schedule(static) reduction(max : worst) if (count >= kParallelMin)
  for (long long k = 0; k < count; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const double moved = norm(box.min_image(state.position[i] - reference_position_[i]));
    worst = std::max(worst, moved + (state.radius[i] - reference_radius_[i]));
  }
  return worst >= limit;
}

}  // namespace vem::dem
