#include "neighbor_list.hpp"

#include "parallel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace vem::dem {

namespace {

int thread_count() {
#ifdef _OPENMP
  return std::min(omp_get_max_threads(), 256);  // row_thread_ holds a byte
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
  // Rounding a coordinate in [0, l) to float moves it by at most l 2^-24, so a separation's
  // length by at most sqrt(3) l 2^-23 and a radius sum by at most l 2^-24: l 2^-21 covers both.
  margin_ = std::ldexp(std::max({edges[0], edges[1], edges[2]}), -21);
  std::size_t first = 0;
  for (auto& g : grids_) {
    g.first = first;
    first += g.count;
    if (g.count == 0) continue;
    const double one_per_cell = std::cbrt(box.volume() / static_cast<double>(g.count));
    const double target = std::max(2.0 * g.r_max + skin_, one_per_cell);
    for (int d = 0; d < 3; ++d) {
      g.n[d] = std::max(1, static_cast<int>(edges[d] / target));
      g.cell[d] = edges[d] / g.n[d];
    }
    g.start.assign(static_cast<std::size_t>(g.n[0]) * g.n[1] * g.n[2] + 1, 0);
    g.packed.resize(g.count);
  }
  // Counting sort by cell; indices ascend within a cell because i ascends.
  // row_start_ serves as scratch for each particle's cell until build() fills it.
  std::vector<std::uint32_t>& cell_of = row_start_;
  cell_of.resize(state.size());
  for (std::size_t i = 0; i < state.size(); ++i) {
    Grid& g = grids_[state.species[i]];
    const int c = g.cell_of(state.position[i]);
    cell_of[i] = static_cast<std::uint32_t>(c);
    ++g.start[static_cast<std::size_t>(c) + 1];
  }
  for (auto& g : grids_)
    for (std::size_t c = 1; c < g.start.size(); ++c) g.start[c] += g.start[c - 1];
  visit_.resize(state.size());
  for (std::size_t i = 0; i < state.size(); ++i) {
    Grid& g = grids_[state.species[i]];
    // start[c] is the next free slot of cell c during the fill, and start[c + 1] after it.
    const std::uint32_t slot = g.start[cell_of[i]]++;
    visit_[g.first + slot] = static_cast<std::uint32_t>(i);
    const Vec3& x = state.position[i];
    g.packed[slot] = {static_cast<float>(x.x), static_cast<float>(x.y), static_cast<float>(x.z),
                      static_cast<float>(state.radius[i])};
  }
  for (auto& g : grids_) {
    if (g.count == 0) continue;
    for (std::size_t c = g.start.size() - 1; c > 0; --c) g.start[c] = g.start[c - 1];
    g.start[0] = 0;
  }
}

// Which pairs row i keeps from grid b (species of i: a):
// - full list: every j != i, over the whole stencil;
// - half list, b < a: none (row j of species b keeps the pair);
// - half list, b > a: every candidate, over the whole stencil;
// - half list, b == a: the forward half of the stencil (offsets (dz, dy, dx) after (0, 0, 0) in
//   that order) plus the home cell's j > i. Each pair is then found once, from one side. When
//   the stencil wraps onto itself in some dimension the offsets are not unique, and the rule is
//   j > i over the whole (wrapped) stencil instead.
std::size_t NeighborList::scan_row(std::size_t i, const ParticleState& state, const PeriodicBox& box,
                                   std::vector<std::uint32_t>& out, std::size_t pos) const {
  const Vec3 xi = state.position[i];
  // The candidates' positions and radii are floats (Grid::Entry): row i's own are rounded the
  // same way, so both rows of a pair see the same separation, and the cut is widened by margin_,
  // which bounds the rounding: every pair closer than r_i + r_j + skin is listed, and the few
  // listed beyond it are never in contact (the force kernel tests the exact separation).
  const Vec3 xi_f{static_cast<float>(xi.x), static_cast<float>(xi.y), static_cast<float>(xi.z)};
  const double ri = static_cast<float>(state.radius[i]);
  const std::uint8_t a = state.species[i];
  const double r_max_a = grids_[a].r_max;
  const std::uint32_t self = static_cast<std::uint32_t>(i);
  const double cut0 = ri + skin_ + margin_;
  constexpr std::uint32_t kNever = 0xffffffffu;
  // Appends the kept candidates of packed[begin, end): within the cut, and either at or after
  // `free_from` or allowed by index (j > i, or j < i when `keep_lower`). Branch-free: every
  // candidate is written, the cursor advances for those kept.
  auto scan_run = [&](const Grid& g, std::uint32_t begin, std::uint32_t end, std::uint32_t free_from,
                      bool keep_lower) {
    if (pos + (end - begin) > out.size()) out.resize(2 * (pos + (end - begin)) + 64);
    std::uint32_t* dst = out.data();
    const Grid::Entry* packed = g.packed.data();
    const std::uint32_t* who = visit_.data() + g.first;
    for (std::uint32_t k = begin; k < end; ++k) {
      const Vec3 d = box.min_image(xi_f - Vec3{packed[k].x, packed[k].y, packed[k].z});
      const double cut = cut0 + packed[k].radius;
      const std::uint32_t j = who[k];
      dst[pos] = j;
      pos += static_cast<std::size_t>((dot(d, d) < cut * cut) &
                                      ((k >= free_from) | (j > self) | (keep_lower & (j < self))));
    }
  };
  // One (y, z) row of cells, x from home_x + dx_lo to home_x + dx_hi (wrapped): one or two
  // contiguous runs, since a row's cells are adjacent in memory.
  // One (y, z) row of cells, x from x_lo over x_count cells (wrapped): one or two contiguous
  // runs, since a row's cells are adjacent in memory. `first_free` applies to the run that starts
  // at x_lo; the wrapped remainder is past the home cell, so it is all free unless nothing is.
  auto scan_x = [&](const Grid& g, std::size_t row, int x_lo, int x_count, std::uint32_t first_free,
                    bool keep_lower) {
    const int nx = g.n[0];
    const std::uint32_t rest_free = first_free == kNever ? kNever : 0u;
    auto at = [&](int c) { return g.start[row + static_cast<std::size_t>(c)]; };
    if (x_lo < 0) {
      scan_run(g, at(x_lo + nx), at(nx), rest_free, keep_lower);
      scan_run(g, at(0), at(x_lo + x_count), first_free, keep_lower);
    } else if (x_lo + x_count > nx) {
      scan_run(g, at(x_lo), at(nx), first_free, keep_lower);
      scan_run(g, at(0), at(x_lo + x_count - nx), rest_free, keep_lower);
    } else {
      scan_run(g, at(x_lo), at(x_lo + x_count), first_free, keep_lower);
    }
  };
  auto wrap = [](int c, int n) { return c < 0 ? c + n : (c >= n ? c - n : c); };
  for (std::size_t b = 0; b < grids_.size(); ++b) {
    const Grid& g = grids_[b];
    if (g.count == 0) continue;
    const bool full = kind_ == ListKind::full;
    if (!full && b < a) continue;
    const double reach = r_max_a + g.r_max + skin_;
    const int home[3] = {cell_index_1d(xi.x, g.cell[0], g.n[0]),
                         cell_index_1d(xi.y, g.cell[1], g.n[1]),
                         cell_index_1d(xi.z, g.cell[2], g.n[2])};
    // Cells to visit per dimension: the stencil, or the whole row when the stencil wraps onto itself.
    int w[3], lo[3], count[3];
    bool wraps = false;
    for (int d = 0; d < 3; ++d) {
      w[d] = static_cast<int>(std::ceil(reach / g.cell[d]));
      if (2 * w[d] + 1 >= g.n[d]) {
        lo[d] = 0;
        count[d] = g.n[d];
        wraps = true;
      } else {
        lo[d] = home[d] - w[d];
        count[d] = 2 * w[d] + 1;
      }
    }
    const std::size_t ny = static_cast<std::size_t>(g.n[1]), nx = static_cast<std::size_t>(g.n[0]);
    auto row_of = [&](int cz, int cy) { return (static_cast<std::size_t>(cz) * ny + static_cast<std::size_t>(cy)) * nx; };
    if (full || b > a || wraps) {
      // Whole stencil: full lists keep j != i; half lists keep every j of a later species, or
      // j > i of their own.
      const std::uint32_t free_from = (!full && b > a) ? 0u : kNever;
      for (int dz = 0; dz < count[2]; ++dz)
        for (int dy = 0; dy < count[1]; ++dy)
          scan_x(g, row_of(wrap(lo[2] + dz, g.n[2]), wrap(lo[1] + dy, g.n[1])), lo[0], count[0], free_from, full);
      continue;
    }
    // Half stencil of the particle's own grid.
    for (int dz = 0; dz <= w[2]; ++dz)
      for (int dy = dz == 0 ? 0 : -w[1]; dy <= w[1]; ++dy) {
        const std::size_t row = row_of(wrap(home[2] + dz, g.n[2]), wrap(home[1] + dy, g.n[1]));
        if (dz == 0 && dy == 0)  // home cell (j > i), then the cells after it (all)
          scan_x(g, row, home[0], w[0] + 1, g.start[row + static_cast<std::size_t>(home[0]) + 1], false);
        else
          scan_x(g, row, home[0] - w[0], 2 * w[0] + 1, 0u, false);
      }
  }
  return pos;
}

void NeighborList::build(const ParticleState& state, const PeriodicBox& box) {
  const std::size_t n = state.size();
  runs_ = Segments::of_species(state.species);
  bin(state, box);
  const int threads = n >= static_cast<std::size_t>(kParallelMin) ? thread_count() : 1;
  thread_rows_.resize(static_cast<std::size_t>(threads));
  row_start_.resize(n);
  row_thread_.resize(n);
  offsets_.resize(n + 1);
#pragma omp parallel num_threads(threads)
  {
    // The team may be smaller than asked (a build inside another parallel region runs on a team
    // of one): the rows are split among the threads that came.
#ifdef _OPENMP
    const int t = omp_get_thread_num();
    const int team = omp_get_num_threads();
#else
    const int t = 0;
    const int team = 1;
#endif
    // Rows are scanned cell by cell (consecutive rows share their candidates in cache) and
    // written to this thread's buffer; the list is then assembled in particle order. Each thread
    // takes the same share of every grid's cells: rows of one species cost about the same (an S
    // row tests about three times the candidates of a V row in the dense state), and the first
    // share of every grid's cells (z-major) is about the first share of every species' Morton
    // order, where the force passes put the same thread (Segments).
    auto& rows = thread_rows_[static_cast<std::size_t>(t)];
    std::size_t pos = 0;
    for (const Grid& g : grids_) {
      const std::size_t begin = g.first + g.count * static_cast<std::size_t>(t) / static_cast<std::size_t>(team);
      const std::size_t end = g.first + g.count * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(team);
      for (std::size_t v = begin; v < end; ++v) {
        const std::size_t i = visit_[v];
        row_start_[i] = static_cast<std::uint32_t>(pos);
        row_thread_[i] = static_cast<std::uint8_t>(t);
        pos = scan_row(i, state, box, rows, pos);
        offsets_[i + 1] = static_cast<std::uint32_t>(pos) - row_start_[i];
      }
    }
  }
  offsets_[0] = 0;
  for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] += offsets_[i];
  indices_.resize(offsets_[n]);
  owners_.resize(offsets_[n]);
  constexpr std::size_t kRows = 64;
  const std::size_t blocks = (n + kRows - 1) / kRows;
  parallel_for_blocks(
      blocks,
      [&](std::size_t b) {
        for (std::size_t i = b * kRows; i < std::min(n, (b + 1) * kRows); ++i) {
          const std::uint32_t* src = thread_rows_[row_thread_[i]].data() + row_start_[i];
          std::copy(src, src + (offsets_[i + 1] - offsets_[i]), indices_.begin() + offsets_[i]);
          std::fill(owners_.begin() + offsets_[i], owners_.begin() + offsets_[i + 1], static_cast<std::uint32_t>(i));
        }
      },
      [&](std::size_t b) { return static_cast<std::size_t>(offsets_[std::min(n, b * kRows)]) + b * kRows; },
      threads > 1 ? 1 : static_cast<long long>(blocks) + 1, runs_.in_blocks(kRows));
  if (kind_ == ListKind::half) build_partners();
  else {
    partner_offsets_.clear();
    partners_.clear();
  }
  reference_position_ = state.position;
  reference_radius_ = state.radius;
  ++builds_;
}

// Counting sort of the entries by partner; rows are visited in order, so each partner's owners
// ascend. Serial: it touches each entry twice, a small fraction of the scan that made them.
void NeighborList::build_partners() {
  const std::size_t n = offsets_.size() - 1;
  partner_offsets_.assign(n + 1, 0);
  for (std::uint32_t j : indices_) ++partner_offsets_[j + 1];
  for (std::size_t j = 0; j < n; ++j) partner_offsets_[j + 1] += partner_offsets_[j];
  partners_.resize(indices_.size());
  std::vector<std::uint32_t>& next = row_start_;  // scratch: free once the rows are assembled
  std::copy(partner_offsets_.begin(), partner_offsets_.end() - 1, next.begin());
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = offsets_[i]; k < offsets_[i + 1]; ++k)
      partners_[next[indices_[k]]++] = k;
}

std::size_t NeighborList::memory_bytes() const {
  std::size_t b = (offsets_.capacity() + indices_.capacity() + owners_.capacity() + row_start_.capacity() + visit_.capacity() +
                   partner_offsets_.capacity() + partners_.capacity()) *
                      sizeof(std::uint32_t) +
                  row_thread_.capacity() + reference_position_.capacity() * sizeof(Vec3) +
                  reference_radius_.capacity() * sizeof(double);
  for (const auto& rows : thread_rows_) b += rows.capacity() * sizeof(std::uint32_t);
  for (const auto& g : grids_) b += g.start.capacity() * sizeof(std::uint32_t) + g.packed.capacity() * sizeof(Grid::Entry);
  return b;
}

bool NeighborList::needs_rebuild(const ParticleState& state, const PeriodicBox& box) const {
  return displacement(state, box).worst >= skin_ / 2;
}

NeighborList::Displacement NeighborList::displacement(const ParticleState& state, const PeriodicBox& box) const {
  ++checks_;
  const std::size_t n = state.size();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (reference_position_.size() != n || reference_radius_.size() != n || offsets_.size() != n + 1)
    return {kInf, kInf, kInf};
  double worst = 0.0, moved = 0.0, grown = -kInf;
  const long long count = static_cast<long long>(n);
#pragma omp parallel for schedule(static) reduction(max : worst, moved, grown) if (count >= kParallelMin)
  for (long long k = 0; k < count; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const double d = norm(box.min_image(state.position[i] - reference_position_[i]));
    const double g = state.radius[i] - reference_radius_[i];
    worst = std::max(worst, d + g);
    moved = std::max(moved, d);
    grown = std::max(grown, g);
  }
  return {worst, moved, grown};
}

}  // namespace vem::dem
