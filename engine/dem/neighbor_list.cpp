#include "neighbor_list.hpp"

#include "parallel.hpp"
#include "spatial_order.hpp"
#include "tight_resize.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>

#ifdef _OPENMP
#include <omp.h>
#endif

// The scan's per-run lambdas are called about 14 times a row with a few candidates each: inlined,
// their set-up is not paid per call.
#if defined(__GNUC__)
#define VEM_INLINE __attribute__((always_inline))
#else
#define VEM_INLINE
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

// Share t of `team` of run r: every threaded pass over rows takes the same share of every run.
std::pair<std::size_t, std::size_t> share_of(const Segments& runs, std::size_t r, int t, int team) {
  const std::size_t first = runs.bounds[r], len = runs.bounds[r + 1] - first;
  return {first + len * static_cast<std::size_t>(t) / static_cast<std::size_t>(team),
          first + len * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(team)};
}

// For the 4-bit mask of a scan's taken lanes: those lanes in order, packed to the front (the
// rest 0), and how many (neighbor_list.cpp's prefilter appends them with one store).
struct alignas(16) TakenLanes {
  std::int32_t lane[4];
};
constexpr TakenLanes kTakenLanes[16] = {{{0, 0, 0, 0}}, {{0, 0, 0, 0}}, {{1, 0, 0, 0}}, {{0, 1, 0, 0}},
                                        {{2, 0, 0, 0}}, {{0, 2, 0, 0}}, {{1, 2, 0, 0}}, {{0, 1, 2, 0}},
                                        {{3, 0, 0, 0}}, {{0, 3, 0, 0}}, {{1, 3, 0, 0}}, {{0, 1, 3, 0}},
                                        {{2, 3, 0, 0}}, {{0, 2, 3, 0}}, {{1, 2, 3, 0}}, {{0, 1, 2, 3}}};
constexpr std::uint8_t kTakenCount[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};

// x rounded to float and back. GCC 12's SLP vectorizer dropped the round trip of three such
// conversions in a row (-O2 and above; -fno-tree-slp-vectorize kept it), so that row i tested
// its candidates from its exact position instead of its float copy: the float must be a value
// the optimiser produces (an empty asm on an SSE register; elsewhere a volatile).
double round_to_float(double x) {
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  float f = static_cast<float>(x);
  asm("" : "+x"(f));
#else
  volatile float f = static_cast<float>(x);
#endif
  return static_cast<double>(f);
}

}  // namespace

// x / cell truncated, clamped to [0, n): the cell the division gives, found with a product (12
// divisions a particle a build, in the binning and the rows' home cells). x (1 / cell) and
// x / cell differ by at most 4e-16 of themselves, so their truncations can differ only where
// the quotient is that close to an integer: there, and wherever the product is within 1e-6 of
// one (quotients below 2^31: the int's range), the division decides. Every particle lands in the
// cell the division puts it in: the same grid, the same list.
int cell_index_1d(double x, double cell, double inv_cell, int n) {
  const double q = x * inv_cell;
  int c = static_cast<int>(q);
  const double frac = q - static_cast<double>(c);
  if (!(frac > 1e-6 && frac < 1.0 - 1e-6)) c = static_cast<int>(x / cell);
  return c < 0 ? 0 : (c >= n ? n - 1 : c);
}

int NeighborList::Grid::cell_of(const Vec3& p) const {
  const int cx = cell_index_1d(p.x, cell[0], inv_cell[0], n[0]);
  const int cy = cell_index_1d(p.y, cell[1], inv_cell[1], n[1]);
  const int cz = cell_index_1d(p.z, cell[2], inv_cell[2], n[2]);
  return (cz * n[1] + cy) * n[0] + cx;
}

void NeighborList::bin(const ParticleState& state, const PeriodicBox& box) {
  // Each grid's count and largest radius run by run where every run of runs_ holds one species
  // (a run's radii in one flat loop); particle by particle otherwise. The loop over particles
  // carried a grid's count and radius through memory, a store-to-load round trip a particle, in
  // the build's serial part. A largest radius is the same in any order.
  const std::uint8_t* species = state.species.data();
  const double* radius = state.radius.data();
  bool pure = true;
  std::size_t species_count = 0;
  for (std::size_t r = 0; r < runs_.count; ++r) {
    const std::size_t begin = runs_.bounds[r], end = runs_.bounds[r + 1];
    const std::uint8_t first = species[begin];
    std::uint8_t other = 0;
    for (std::size_t i = begin; i < end; ++i) other |= static_cast<std::uint8_t>(species[i] ^ first);
    pure = pure && other == 0;
    species_count = std::max<std::size_t>(species_count, first + 1u);
  }
  if (!pure)
    for (std::size_t i = 0; i < state.size(); ++i) species_count = std::max<std::size_t>(species_count, species[i] + 1u);
  grids_.resize(species_count);
  for (auto& g : grids_) {
    g.count = 0;
    g.r_max = 0.0;
  }
  if (pure) {
    for (std::size_t r = 0; r < runs_.count; ++r) {
      const std::size_t begin = runs_.bounds[r], end = runs_.bounds[r + 1];
      Grid& g = grids_[species[begin]];
      double r_max = g.r_max;
      for (std::size_t i = begin; i < end; ++i) r_max = std::max(r_max, radius[i]);
      g.count += end - begin;
      g.r_max = r_max;
    }
  } else {
    for (std::size_t i = 0; i < state.size(); ++i) {
      Grid& g = grids_[species[i]];
      ++g.count;
      g.r_max = std::max(g.r_max, radius[i]);
    }
  }
  const double edges[3] = {box.edges().x, box.edges().y, box.edges().z};
  // Rounding a coordinate in [0, l) to float moves it by at most l 2^-24, so a separation's
  // length by at most sqrt(3) l 2^-23 and a radius sum by at most l 2^-24: l 2^-21 covers both.
  margin_ = std::ldexp(std::max({edges[0], edges[1], edges[2]}), -21);
  for (auto& g : grids_) {
    if (g.count == 0) continue;
    const double one_per_cell = std::cbrt(box.volume() / static_cast<double>(g.count));
    const double target = std::max(2.0 * g.r_max + skin_, one_per_cell);
    for (int d = 0; d < 3; ++d) {
      g.n[d] = std::max(1, static_cast<int>(edges[d] / target));
      g.cell[d] = edges[d] / g.n[d];
      g.inv_cell[d] = 1.0 / g.cell[d];
    }
    g.start.assign(static_cast<std::size_t>(g.n[0]) * g.n[1] * g.n[2] + 1, 0);
    g.packed.resize(g.count + 3);  // the scan reads four entries at a time
  }
  sort_into_cells(state, state.size() >= static_cast<std::size_t>(kParallelMin) ? thread_count() : 1);
  packed_count_ = state.size();
  // Each pair of grids' stencil (w cells each way, or the whole row where that wraps onto
  // itself) and cut: R_a and R_b as floats (the rounding margin_ covers), plus the skin.
  const std::size_t grids = grids_.size();
  const double l_max = std::max({edges[0], edges[1], edges[2]});
  stencils_.assign(grids * grids, Stencil{});
  for (std::size_t a = 0; a < grids; ++a)
    for (std::size_t b = 0; b < grids; ++b) {
      Stencil& st = stencils_[a * grids + b];
      const Grid& g = grids_[b];
      const double reach = grids_[a].r_max + g.r_max + skin_;
      for (int d = 0; d < 3; ++d) {
        st.w[d] = static_cast<int>(std::ceil(reach / g.cell[d]));
        st.wraps[d] = 2 * st.w[d] + 1 >= g.n[d];
      }
      const double cut = static_cast<double>(static_cast<float>(grids_[a].r_max)) + skin_ + margin_ +
                         static_cast<double>(static_cast<float>(g.r_max));
      st.cut2 = cut * cut;
      // The float test (scan_row) errs on |d| by at most about 5 l 2^-24 and on d.d by 4 2^-24 of
      // itself: a cut of cut + l 2^-18 covers both while the cut is under 28 l. Floats hold these
      // squares for lengths from 1e-17 m to 1e18 m, and its lanes compare indices as signed
      // 32-bit integers; other scenes test every candidate exactly.
      const double wide = cut + std::ldexp(l_max, -18);
      st.cut2_float = std::nextafter(static_cast<float>(wide * wide), std::numeric_limits<float>::infinity());
      st.use_float = l_max < 1e18 && cut > 1e-17 && cut < 28 * l_max && state.size() < 0x7fffffffu;
    }
}

// Counting sort by cell; indices ascend within a cell because i ascends. Each particle's cell is
// found once, into scratch for this sort alone (4 bytes a particle; a list kept between builds
// holds none of it), and read back by the count and the placement.
//
// On a team each thread finds the cells of one stretch of particles, then counts and places,
// over all particles in ascending order, only those in its own share of every grid's cells: a
// cell takes its members in ascending order, as on one thread, and each thread writes only its
// cells' slots. Every thread reads every particle's cell twice (5 bytes a particle). On two
// threads the sort is no faster than on one (nor was 715d61e's, each thread placing its own
// stretch of particles): its stores go to lines that the last build's scan read on both cores.
void NeighborList::sort_into_cells(const ParticleState& state, int threads) {
  const std::size_t n = state.size();
  const std::size_t grid_count = grids_.size();
  std::vector<std::uint32_t> cell(n);               // each particle's cell in its grid
  std::vector<std::vector<std::uint32_t>> next(grid_count);  // each cell's next free slot
  for (std::size_t k = 0; k < grid_count; ++k) next[k].resize(grids_[k].start.size() - 1);
  std::vector<std::uint32_t> members(grid_count * static_cast<std::size_t>(std::max(threads, 1)));
  const std::uint8_t* species = state.species.data();
  const Vec3* position = state.position.data();
  const auto body = [&](int t, int team, auto&& barrier) {
    const auto share = [&](std::size_t size, int u) {
      return size * static_cast<std::size_t>(u) / static_cast<std::size_t>(team);
    };
    for (std::size_t i = share(n, t), end = share(n, t + 1); i < end; ++i)
      cell[i] = static_cast<std::uint32_t>(grids_[species[i]].cell_of(position[i]));
    barrier();
    // Thread t's cells of grid k: [first[k], last[k]); counts in start[c + 1].
    std::uint32_t first[256], last[256];
    for (std::size_t k = 0; k < grid_count; ++k) {
      const std::size_t cells = grids_[k].start.size() - 1;
      first[k] = static_cast<std::uint32_t>(share(cells, t));
      last[k] = static_cast<std::uint32_t>(share(cells, t + 1));
    }
    const auto mine = [&](std::uint8_t k, std::uint32_t c) { return c - first[k] < last[k] - first[k]; };
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint8_t k = species[i];
      const std::uint32_t c = cell[i];
      if (mine(k, c)) ++grids_[k].start[c + 1];
    }
    for (std::size_t k = 0; k < grid_count; ++k) {
      std::uint32_t* start = grids_[k].start.data();
      std::uint32_t sum = 0;
      for (std::uint32_t c = first[k]; c < last[k]; ++c) start[c + 1] = sum += start[c + 1];
      members[k * static_cast<std::size_t>(team) + static_cast<std::size_t>(t)] = sum;
    }
    barrier();
    for (std::size_t k = 0; k < grid_count; ++k) {
      std::uint32_t before = 0;  // the members of the cells before thread t's
      for (int u = 0; u < t; ++u) before += members[k * static_cast<std::size_t>(team) + static_cast<std::size_t>(u)];
      std::uint32_t* start = grids_[k].start.data();
      std::uint32_t* slot = next[k].data();
      if (first[k] < last[k]) slot[first[k]] = before;
      for (std::uint32_t c = first[k]; c < last[k]; ++c) {
        start[c + 1] += before;
        if (c + 1 < last[k]) slot[c + 1] = start[c + 1];
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint8_t k = species[i];
      const std::uint32_t c = cell[i];
      if (mine(k, c)) grids_[k].packed[next[k][c]++] = packed_entry(position[i], i);
    }
  };
  // start[0] is 0 (bin() zeroed the counts); the cells' ends start[c + 1] come from the sums.
  if (threads <= 1) {
    body(0, 1, [] {});
    return;
  }
#pragma omp parallel num_threads(threads)
  {
#ifdef _OPENMP
    const int t = omp_get_thread_num();
    const int team = omp_get_num_threads();  // fewer than asked inside another region
#else
    const int t = 0;
    const int team = 1;
#endif
    body(t, team, [] {
#pragma omp barrier
    });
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
  // The candidates' positions are floats (Grid::Entry): row i's own is rounded the same way, so
  // both rows of a pair see the same separation, and the cut is widened by margin_, which bounds
  // the rounding of it and of the radii: every pair closer than R_a + R_b + skin is listed, and
  // the few listed beyond it are never in contact (the force kernel tests the exact separation).
  const Vec3 xi_f{round_to_float(xi.x), round_to_float(xi.y), round_to_float(xi.z)};
  const std::uint8_t a = state.species[i];
  const std::uint32_t self = static_cast<std::uint32_t>(i);
  constexpr std::uint32_t kNever = 0xffffffffu;
  // Two stages. The first passes on the slots of the candidates that the index allows (j > i,
  // j < i when `keep_lower`, or any at or after `free_from`) and that a float test, four at a
  // time, puts within a cut widened well past its rounding (Stencil::cut2_float); the second
  // tests those few exactly, as the list always did, and appends the kept ones in their order.
  // In the dense state a row has about 36 candidates and keeps 3.5: the float test spares most
  // of them the exact one, and every candidate the exact test keeps passes it, so the list is
  // the same, entry for entry. Without SSE2 the first stage passes on every candidate.
  constexpr std::size_t kNear = 256;
  std::uint32_t near[kNear];  // slots into the current grid's packed array
  std::size_t near_count = 0;
  const Grid* near_grid = nullptr;
  double cut2 = 0.0;  // m^2, the exact test's cut for near_grid
  auto confirm = [&] {
    grow_for(out, pos + near_count);
    std::uint32_t* dst = out.data();
    const Grid::Entry* packed = near_grid->packed.data();
    for (std::size_t m = 0; m < near_count; ++m) {
      const Grid::Entry& e = packed[near[m]];
      const Vec3 d = box.min_image(xi_f - Vec3{e.x, e.y, e.z});
      dst[pos] = e.index;
      pos += static_cast<std::size_t>(dot(d, d) < cut2);
    }
    near_count = 0;
  };
  struct Image {
    int x, y, z;
  };
#if defined(VEM_HAVE_DOUBLE2)
  const Vec3& l = box.edges();
  // Four candidates at a time, in float (the cut's slack: Stencil::cut2_float). A fold taken in
  // one precision and not the other happens only where a component is half an edge, and both
  // images are then half an edge long.
  const __m128 x_f = _mm_set1_ps(static_cast<float>(xi.x)), y_f = _mm_set1_ps(static_cast<float>(xi.y)),
               z_f = _mm_set1_ps(static_cast<float>(xi.z));
  const __m128 lx = _mm_set1_ps(static_cast<float>(l.x)), ly = _mm_set1_ps(static_cast<float>(l.y)),
               lz = _mm_set1_ps(static_cast<float>(l.z));
  const __m128 hx = _mm_set1_ps(static_cast<float>(box.halves().x)),
               hy = _mm_set1_ps(static_cast<float>(box.halves().y)),
               hz = _mm_set1_ps(static_cast<float>(box.halves().z));
  const __m128 sign = _mm_set1_ps(-0.0f);
  auto fold4 = [sign](__m128 d, __m128 l4, __m128 h4) {
    const __m128 up = _mm_and_ps(_mm_cmpgt_ps(d, h4), l4);
    const __m128 down = _mm_and_ps(_mm_cmplt_ps(d, _mm_xor_ps(h4, sign)), _mm_xor_ps(l4, sign));
    return _mm_sub_ps(d, _mm_or_ps(up, down));
  };
  // Row i's float position moved by -l, 0 and +l along each axis (Image): where no fold is
  // taken, one more rounding of about l 2^-24, inside the cut's slack (Stencil::cut2_float).
  const __m128 x_img[3] = {_mm_sub_ps(x_f, lx), x_f, _mm_add_ps(x_f, lx)};
  const __m128 y_img[3] = {_mm_sub_ps(y_f, ly), y_f, _mm_add_ps(y_f, ly)};
  const __m128 z_img[3] = {_mm_sub_ps(z_f, lz), z_f, _mm_add_ps(z_f, lz)};
  __m128 cut2_f = _mm_setzero_ps();
  bool use_float = false;
#endif
  auto start_grid = [&](const Grid& g, const Stencil& st) {
    near_grid = &g;
    cut2 = st.cut2;
#if defined(VEM_HAVE_DOUBLE2)
    use_float = st.use_float;
    cut2_f = _mm_set1_ps(st.cut2_float);
#endif
  };
  // `image`: what brings this run's cells next to row i, added to its position in edges (+-1
  // where the stencil crossed the box's face, else 0): the run's separations are then plain
  // differences, each the minimum image, since a stencil that does not wrap onto itself spans at
  // most half an edge each way (2 w + 2 <= n). One that wraps (`fold`) has no one image per
  // cell, and folds each separation.
  auto scan_run = [&](const Grid& g, std::uint32_t begin, std::uint32_t end, std::uint32_t free_from,
                      bool keep_lower, Image image, bool fold) VEM_INLINE {
    const Grid::Entry* packed = g.packed.data();
#if defined(VEM_HAVE_DOUBLE2)
    if (use_float) {
      // Lanes as signed 32-bit integers: slots and indices stay below 2^31 (use_float).
      const __m128i lanes = _mm_set_epi32(3, 2, 1, 0);
      const __m128i self_v = _mm_set1_epi32(static_cast<int>(self));
      const __m128i end_v = _mm_set1_epi32(static_cast<int>(end));
      const __m128i free_v = _mm_set1_epi32(static_cast<int>(std::min(free_from, end)) - 1);
      const __m128i lower_v = _mm_set1_epi32(keep_lower ? -1 : 0);
      const Image at = fold ? Image{0, 0, 0} : image;
      const __m128 ix = x_img[at.x + 1], iy = y_img[at.y + 1], iz = z_img[at.z + 1];
      auto candidates = [&](auto folded) VEM_INLINE {
        for (std::uint32_t k = begin; k < end; k += 4) {
          if (near_count + 4 > kNear) confirm();
          // Four entries (x, y, z, index) as the columns of a 4 x 4 transpose: the grid's packed
          // array holds three more entries than members, so k + 3 can be read.
          const float* e = reinterpret_cast<const float*>(packed + k);
          __m128 cx = _mm_loadu_ps(e), cy = _mm_loadu_ps(e + 4), cz = _mm_loadu_ps(e + 8), cj = _mm_loadu_ps(e + 12);
          _MM_TRANSPOSE4_PS(cx, cy, cz, cj);
          __m128 dx = _mm_sub_ps(ix, cx), dy = _mm_sub_ps(iy, cy), dz = _mm_sub_ps(iz, cz);
          if constexpr (decltype(folded)::value) dx = fold4(dx, lx, hx), dy = fold4(dy, ly, hy), dz = fold4(dz, lz, hz);
          const __m128 r2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
          const __m128i kk = _mm_add_epi32(_mm_set1_epi32(static_cast<int>(k)), lanes);
          const __m128i j = _mm_castps_si128(cj);
          const __m128i by_index = _mm_or_si128(_mm_or_si128(_mm_cmpgt_epi32(kk, free_v), _mm_cmpgt_epi32(j, self_v)),
                                                _mm_and_si128(lower_v, _mm_cmplt_epi32(j, self_v)));
          const __m128i take = _mm_and_si128(_mm_and_si128(by_index, _mm_cmpgt_epi32(end_v, kk)),
                                             _mm_castps_si128(_mm_cmplt_ps(r2, cut2_f)));
          // The taken slots, packed to the front of one store (near has room for four more).
          const unsigned bits = static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(take)));
          const __m128i packed_lanes = _mm_load_si128(reinterpret_cast<const __m128i*>(kTakenLanes[bits].lane));
          _mm_storeu_si128(reinterpret_cast<__m128i*>(near + near_count), _mm_add_epi32(_mm_set1_epi32(static_cast<int>(k)), packed_lanes));
          near_count += kTakenCount[bits];
        }
      };
      if (fold)
        candidates(std::true_type{});
      else
        candidates(std::false_type{});
      return;
    }
#endif
    (void)image;
    (void)fold;
    for (std::uint32_t k = begin; k < end; ++k) {
      if (near_count == kNear) confirm();
      const std::uint32_t j = packed[k].index;
      near[near_count] = k;
      near_count += static_cast<std::size_t>((k >= free_from) | (j > self) | (keep_lower & (j < self)));
    }
  };
  // One (y, z) row of cells, x from x_lo over x_count cells (wrapped): one or two contiguous
  // runs, since a row's cells are adjacent in memory. `first_free` applies to the run that starts
  // at x_lo; the wrapped remainder is past the home cell, so it is all free unless nothing is.
  // `image` holds the row's y and z images; each run gets its x one.
  auto scan_x = [&](const Grid& g, std::size_t row, int x_lo, int x_count, std::uint32_t first_free,
                    bool keep_lower, Image image, bool fold) VEM_INLINE {
    const int nx = g.n[0];
    const std::uint32_t rest_free = first_free == kNever ? kNever : 0u;
    auto at = [&](int c) { return g.start[row + static_cast<std::size_t>(c)]; };
    const Image up{1, image.y, image.z}, down{-1, image.y, image.z};
    if (x_lo < 0) {
      scan_run(g, at(x_lo + nx), at(nx), rest_free, keep_lower, up, fold);
      scan_run(g, at(0), at(x_lo + x_count), first_free, keep_lower, image, fold);
    } else if (x_lo + x_count > nx) {
      scan_run(g, at(x_lo), at(nx), first_free, keep_lower, image, fold);
      scan_run(g, at(0), at(x_lo + x_count - nx), rest_free, keep_lower, down, fold);
    } else {
      scan_run(g, at(x_lo), at(x_lo + x_count), first_free, keep_lower, image, fold);
    }
  };
  // A cell c of a row of n, reached from the home cell's neighbourhood (c may be outside
  // [0, n)): its image along that axis, +l below the face at 0, -l past the one at n.
  auto image_of = [](int c, int n) { return c < 0 ? 1 : (c >= n ? -1 : 0); };
  auto wrap = [](int c, int n) { return c < 0 ? c + n : (c >= n ? c - n : c); };
  for (std::size_t b = 0; b < grids_.size(); ++b) {
    const Grid& g = grids_[b];
    if (g.count == 0) continue;
    const bool full = kind_ == ListKind::full;
    if (!full && b < a) continue;
    const Stencil& st = stencils_[a * grids_.size() + b];
    start_grid(g, st);
    const int home[3] = {cell_index_1d(xi.x, g.cell[0], g.inv_cell[0], g.n[0]),
                         cell_index_1d(xi.y, g.cell[1], g.inv_cell[1], g.n[1]),
                         cell_index_1d(xi.z, g.cell[2], g.inv_cell[2], g.n[2])};
    const int* w = st.w;
    const bool wraps = st.wraps[0] || st.wraps[1] || st.wraps[2];
    int lo[3], count[3];
    for (int d = 0; d < 3; ++d) {
      lo[d] = st.wraps[d] ? 0 : home[d] - w[d];
      count[d] = st.wraps[d] ? g.n[d] : 2 * w[d] + 1;
    }
    const std::size_t ny = static_cast<std::size_t>(g.n[1]), nx = static_cast<std::size_t>(g.n[0]);
    auto row_of = [&](int cz, int cy) { return (static_cast<std::size_t>(cz) * ny + static_cast<std::size_t>(cy)) * nx; };
    if (full || b > a || wraps) {
      // Whole stencil: full lists keep j != i; half lists keep every j of a later species, or
      // j > i of their own.
      const std::uint32_t free_from = (!full && b > a) ? 0u : kNever;
      for (int dz = 0; dz < count[2]; ++dz)
        for (int dy = 0; dy < count[1]; ++dy) {
          const int cz = lo[2] + dz, cy = lo[1] + dy;
          scan_x(g, row_of(wrap(cz, g.n[2]), wrap(cy, g.n[1])), lo[0], count[0], free_from, full,
                 Image{0, image_of(cy, g.n[1]), image_of(cz, g.n[2])}, wraps);
        }
      confirm();
      continue;
    }
    // Half stencil of the particle's own grid.
    for (int dz = 0; dz <= w[2]; ++dz)
      for (int dy = dz == 0 ? 0 : -w[1]; dy <= w[1]; ++dy) {
        const int cz = home[2] + dz, cy = home[1] + dy;
        const std::size_t row = row_of(wrap(cz, g.n[2]), wrap(cy, g.n[1]));
        const Image image{0, image_of(cy, g.n[1]), image_of(cz, g.n[2])};
        if (dz == 0 && dy == 0)  // home cell (j > i), then the cells after it (all)
          scan_x(g, row, home[0], w[0] + 1, g.start[row + static_cast<std::size_t>(home[0]) + 1], false, image, false);
        else
          scan_x(g, row, home[0] - w[0], 2 * w[0] + 1, 0u, false, image, false);
      }
    confirm();
  }
  return pos;
}

std::size_t NeighborList::scan_share(int t, int team, const ParticleState& state, const PeriodicBox& box,
                                     std::vector<std::uint32_t>& out, bool absolute) {
  std::size_t pos = 0;
  for (std::size_t r = 0; r < runs_.count; ++r) {
    const auto [begin, end] = share_of(runs_, r, t, team);
    for (std::size_t i = begin; i < end; ++i) {
      const std::size_t row = pos;
      pos = scan_row(i, state, box, out, pos);
      offsets_[i + 1] = static_cast<std::uint32_t>(absolute ? pos : pos - row);
    }
  }
  return pos;
}

void NeighborList::build(const ParticleState& state, const PeriodicBox& box) {
  const std::size_t n = state.size();
  runs_ = Segments::of_species(state.species);
  bin(state, box);
  const int threads = n >= static_cast<std::size_t>(kParallelMin) ? thread_count() : 1;
  offsets_.resize(n + 1);
  offsets_[0] = 0;
  boundary_offsets_.resize(n + 1);
  // Half lists of several domains split each row into its two parts once every row's length is
  // known (the domains balance the rows' costs); the others hold one part.
  const std::size_t blocks = (n + kForceRows - 1) / kForceRows;
  const bool split = kind_ == ListKind::half && static_cast<long long>(blocks) >= kForceMinBlocks;
  if (split) resize_tight(block_keys_, blocks);
  else domain_of_block_.assign(blocks, 0);
  // Rows are scanned in particle order (Morton order within a species: consecutive rows share
  // their candidates in cache). On one thread they are written in place; on several, each
  // thread takes the same share of every species' run, as the force passes do (Segments), into
  // a buffer of its own, and the buffers are then copied into place by the same threads, each
  // row's interior entries to the first part and its boundary entries to the second.
  bool in_place = false;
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
    if (team == 1) {
      indices_.resize(indices_.capacity());
      indices_.resize(scan_share(0, 1, state, box, indices_, true));
      in_place = true;
    } else {
#pragma omp single
      thread_rows_.resize(static_cast<std::size_t>(team));
      auto& rows = thread_rows_[static_cast<std::size_t>(t)];
      rows.resize(rows.capacity());
      const std::size_t used = scan_share(t, team, state, box, rows, false);
      // The blocks' places, each thread a stretch (a serial pass of the build before).
      if (split)
        block_keys(state.position, box, blocks * static_cast<std::size_t>(t) / static_cast<std::size_t>(team),
                   blocks * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(team), block_keys_.data());
#pragma omp barrier
#pragma omp single
      {
        std::uint32_t end = 0;
        for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] = end += offsets_[i + 1];
        if (split) force_domains(offsets_, runs_, block_keys_, domain_of_block_);
      }
      if (split) {
        // Each row's interior length, in boundary_offsets_[i + 1] until split_offsets.
        std::vector<std::uint32_t> marks;  // scratch, an entry of t's rows each (+ 1)
        count_interior(t, team, rows.data(), used, marks);
#pragma omp barrier
#pragma omp single
        {
          split_offsets(n);
          resize_tight(indices_, boundary_offsets_[n]);
          resize_tight(owners_, boundary_offsets_[n]);
        }
        place_share(t, team, rows.data(), marks);
      } else {
#pragma omp single
        {
          resize_tight(indices_, offsets_[n]);
          resize_tight(owners_, offsets_[n]);
          std::fill(boundary_offsets_.begin(), boundary_offsets_.end(), offsets_[n]);
        }
        std::size_t pos = 0;
        for (std::size_t r = 0; r < runs_.count; ++r) {
          const auto [begin, end] = share_of(runs_, r, t, team);
          const std::size_t count = offsets_[end] - offsets_[begin];
          std::copy(rows.begin() + static_cast<std::ptrdiff_t>(pos),
                    rows.begin() + static_cast<std::ptrdiff_t>(pos + count), indices_.begin() + offsets_[begin]);
          pos += count;
          fill_owners(begin, end);
        }
      }
    }
  }
  if (in_place) {
    resize_tight(owners_, indices_.size());
    if (split) {
      block_keys(state.position, box, 0, blocks, block_keys_.data());
      force_domains(offsets_, runs_, block_keys_, domain_of_block_);
      place_rows_in_place(n);
    } else {
      std::fill(boundary_offsets_.begin(), boundary_offsets_.end(), offsets_[n]);
      fill_owners(0, n);
    }
  }
  share_force_rows(n, offsets_[n], indices_, owners_, domain_of_block_, kind_ == ListKind::half ? team_size_now() : 1,
                   shares_);
  ++builds_;
}

// Both passes walk a thread's rows block by block, each block's entries in one flat loop: a
// block's rows are in one domain, so an entry's part needs only its partner's domain, and a
// loop per row paid a mispredicted exit per row of 2 - 7 entries (by hand, on two threads the
// count and the placement took nearly twice as long so). `rows` holds t's rows as scan_share
// wrote them.
template <class Chunk>
void NeighborList::for_each_block_of_share(int t, int team, Chunk&& chunk) const {
  std::size_t p = 0;  // the chunk's first entry in t's buffer
  for (std::size_t r = 0; r < runs_.count; ++r) {
    const auto [begin, end] = share_of(runs_, r, t, team);
    for (std::size_t i0 = begin; i0 < end;) {
      const std::size_t i1 = std::min(end, (i0 / kForceRows + 1) * kForceRows);
      p = chunk(i0, i1, p);
      i0 = i1;
    }
  }
}

void NeighborList::count_interior(int t, int team, const std::uint32_t* rows, std::size_t used,
                                  std::vector<std::uint32_t>& marks) {
  // marks[m]: the interior entries before entry m of the buffer (the last, after its end); a
  // row's count is the difference at its two ends. offsets_ holds the rows' starts.
  const std::uint8_t* domain = domain_of_block_.data();
  marks.resize(used + 1);
  std::uint32_t* q = marks.data();
  std::uint32_t in = 0;
  for_each_block_of_share(t, team, [&](std::size_t i0, std::size_t i1, std::size_t p) {
    const std::uint8_t d = domain[i0 / kForceRows];
    const std::size_t end = p + (offsets_[i1] - offsets_[i0]);
    for (std::size_t m = p; m < end; ++m) {
      q[m] = in;
      in += domain[rows[m] / kForceRows] == d;
    }
    return end;
  });
  q[used] = in;
  std::uint32_t* interior = boundary_offsets_.data();
  for_each_block_of_share(t, team, [&](std::size_t i0, std::size_t i1, std::size_t p) {
    for (std::size_t i = i0; i < i1; ++i) {
      const std::size_t next = p + (offsets_[i + 1] - offsets_[i]);
      interior[i + 1] = q[next] - q[p];
      p = next;
    }
    return p;
  });
}

void NeighborList::place_share(int t, int team, const std::uint32_t* rows, std::vector<std::uint32_t>& marks) {
  // A block's rows' interior parts are contiguous, and so are their boundary parts: two cursors.
  // Each entry's row from marks: a one at each row's first entry (an empty row's on the next
  // row's, or on the entry after the block, which the next block clears), summed along the block.
  const std::uint8_t* domain = domain_of_block_.data();
  std::uint32_t* out = indices_.data();
  std::uint32_t* own = owners_.data();
  std::uint32_t* q = marks.data();
  const std::uint32_t* interior = offsets_.data();
  const std::uint32_t* boundary = boundary_offsets_.data();
  const auto length = [&](std::size_t i) { return (interior[i + 1] - interior[i]) + (boundary[i + 1] - boundary[i]); };
  for_each_block_of_share(t, team, [&](std::size_t i0, std::size_t i1, std::size_t p) {
    const std::uint8_t d = domain[i0 / kForceRows];
    std::size_t end = p;
    for (std::size_t i = i0; i < i1; ++i) end += length(i);
    std::fill(q + p, q + end + 1, 0u);
    for (std::size_t i = i0, at = p; i < i1; ++i) {
      ++q[at];
      at += length(i);
    }
    std::uint32_t a = interior[i0], b = boundary[i0];
    auto row_id = static_cast<std::uint32_t>(i0) - 1u;
    // No branch: which part an entry goes to is as unpredictable as the pairs are.
    for (std::size_t m = p; m < end; ++m) {
      row_id += q[m];
      const std::uint32_t j = rows[m];
      const std::uint32_t in = domain[j / kForceRows] == d;
      const std::uint32_t at = in ? a : b;
      out[at] = j;
      own[at] = row_id;
      a += in;
      b += 1 - in;
    }
    return end;
  });
}

void NeighborList::split_offsets(std::size_t n) {
  // offsets_ from the rows' starts to their interior parts' starts; boundary_offsets_ from the
  // interior lengths to the boundary parts' starts, after the last interior entry. The sums run
  // in registers (read back from the arrays, each was a store-to-load round trip a row, in the
  // build's serial part), the boundary part's from 0, then moved past the interior part.
  std::uint32_t* first = offsets_.data();
  std::uint32_t* boundary = boundary_offsets_.data();
  std::uint32_t row_start = 0, interior = 0, outside = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t next = first[i + 1], in = boundary[i + 1];
    interior += in;
    outside += (next - row_start) - in;
    first[i + 1] = interior;
    boundary[i + 1] = outside;
    row_start = next;
  }
  boundary[0] = 0;
  for (std::size_t i = 0; i <= n; ++i) boundary[i] += interior;
}

void NeighborList::place_rows_in_place(std::size_t n) {
  // One pass: each row's interior entries move down to the interior part as it grows (never past
  // an entry not yet read), with their owners; its boundary entries go, in order, to the end of
  // owners_ (entry m of the boundary part at owners_[e - 1 - m]), which the interior part's owners
  // never reach: they end at a, and a + (boundary entries so far) is the entries read so far.
  // Then the boundary part follows the interior one, and gets its owners.
  const std::uint8_t* domain = domain_of_block_.data();
  std::uint32_t* x = indices_.data();
  std::uint32_t* own = owners_.data();
  const auto e = static_cast<std::uint32_t>(indices_.size());
  std::uint32_t a = 0, b = 0, start = 0, last_row = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t end = offsets_[i + 1];
    const std::uint8_t d = domain[i / kForceRows];
    const auto row_id = static_cast<std::uint32_t>(i);
    if (end > start) last_row = row_id;
    // No branch: which part an entry goes to is as unpredictable as the pairs are. Every store
    // is made, the owner's before the boundary copy's; one not counted is overwritten later.
    for (std::uint32_t k = start; k < end; ++k) {
      const std::uint32_t j = x[k];
      const std::uint32_t in = domain[j / kForceRows] == d;
      x[a] = j;
      own[a] = row_id;
      own[e - 1 - b] = j;
      a += in;
      b += 1 - in;
    }
    offsets_[i + 1] = a;
    boundary_offsets_[i + 1] = b;
    start = end;
  }
  // The last entry's two stores meet (a + b = e - 1 there): an interior one lost its owner, the
  // last row's.
  if (offsets_[last_row] < offsets_[last_row + 1]) own[a - 1] = last_row;
  boundary_offsets_[0] = a;
  for (std::size_t i = 1; i <= n; ++i) boundary_offsets_[i] += a;
  std::reverse_copy(own + a, own + e, x + a);
  for (std::size_t i = 0; i < n; ++i)
    std::fill(own + boundary_offsets_[i], own + boundary_offsets_[i + 1], static_cast<std::uint32_t>(i));
}

void NeighborList::fill_owners(std::size_t begin, std::size_t end) {
  std::uint32_t* own = owners_.data();
  for (std::size_t i = begin; i < end; ++i) {
    const auto row_id = static_cast<std::uint32_t>(i);
    for (std::uint32_t k = offsets_[i]; k < offsets_[i + 1]; ++k) own[k] = row_id;
    for (std::uint32_t k = boundary_offsets_[i]; k < boundary_offsets_[i + 1]; ++k) own[k] = row_id;
  }
}

void block_keys(std::span<const Vec3> positions, const PeriodicBox& box, std::size_t b_begin, std::size_t b_end,
                std::uint64_t* keys) {
  // A quarter of a block's particles place it as well as all of them, at a quarter of the cost.
  constexpr std::size_t kEvery = 4;
  const std::size_t n = positions.size();
  std::uint32_t codes[kForceRows / kEvery];
  for (std::size_t b = b_begin; b < b_end; ++b) {
    const std::size_t first = b * kForceRows, end = std::min(n, first + kForceRows);
    std::size_t count = 0;
    for (std::size_t i = first; i < end; i += kEvery) codes[count++] = morton_code(positions[i], box);
    std::nth_element(codes, codes + count / 2, codes + count);
    keys[b] = (static_cast<std::uint64_t>(codes[count / 2]) << 32) | b;
  }
}

void force_domains(const std::vector<std::uint32_t>& offsets, const Segments& runs, std::span<const std::uint64_t> keys,
                   std::vector<std::uint8_t>& out) {
  const std::size_t n = offsets.size() - 1;
  const std::size_t blocks = (n + kForceRows - 1) / kForceRows;
  out.assign(blocks, 0);
  if (static_cast<long long>(blocks) < kForceMinBlocks) return;
  const Segments in_blocks = runs.in_blocks(kForceRows);
  Segments whole;
  const Segments& split = block_runs(in_blocks, blocks, whole);
  const auto cost_before = force_cost_before(offsets, n);
  // The domains are places in the box, the same for every species: cut separately, by each
  // run's own cost, a structural domain and the void domain of the same number ended at
  // different places along the curve, and the pairs across that gap were boundary entries. So
  // the blocks of all runs, in the order of their places on the Morton curve (block_keys), are
  // cut into kForceDomains stretches of equal cost, and in each run domain d takes as many
  // blocks as the run has below cut d (contiguous, ascending; the stretches themselves where
  // the run's particles are in Morton order).
  const std::span<const std::uint64_t> key = keys.first(blocks);
  std::vector<std::uint64_t> along(key.begin(), key.end());
  std::sort(along.begin(), along.end());
  const auto cost_of = [&](std::size_t b) { return static_cast<double>(cost_before(b + 1) - cost_before(b)); };
  const double total = static_cast<double>(cost_before(blocks));
  std::uint64_t cut[kForceDomains] = {};  // blocks with keys below cut[d] are in domains below d
  double before = 0.0;
  int d = 1;
  for (std::size_t m = 0; m < blocks && d < kForceDomains; ++m) {
    while (d < kForceDomains && before >= total * d / kForceDomains) cut[d++] = along[m];
    before += cost_of(static_cast<std::size_t>(along[m] & 0xffffffffu));
  }
  while (d < kForceDomains) cut[d++] = ~std::uint64_t{0};
  for (std::size_t r = 0; r < split.count; ++r) {
    const std::size_t r_begin = split.bounds[r], r_end = std::min(split.bounds[r + 1], blocks);
    // Domain d's blocks in run r: from the count of the run's keys below cut[d].
    std::size_t first = r_begin;
    for (int e = 0; e < kForceDomains; ++e) {
      std::size_t last = r_end;
      if (e + 1 < kForceDomains) {
        last = r_begin;
        for (std::size_t b = r_begin; b < r_end; ++b) last += key[b] < cut[e + 1];
      }
      std::fill(out.begin() + static_cast<std::ptrdiff_t>(first), out.begin() + static_cast<std::ptrdiff_t>(last),
                static_cast<std::uint8_t>(e));
      first = std::max(first, last);
    }
  }
}

void share_force_rows(std::size_t n, std::size_t interior_end, const std::vector<std::uint32_t>& indices,
                      const std::vector<std::uint32_t>& owners, const std::vector<std::uint8_t>& domain_of_block,
                      int team, ForceShares& out) {
  const std::size_t blocks = (n + kForceRows - 1) / kForceRows;
  const bool several = std::any_of(domain_of_block.begin(), domain_of_block.end(), [](std::uint8_t d) { return d != 0; });
  if (!several || team < 1) team = 1;
  out.team = team;
  const auto t_count = static_cast<std::size_t>(team);
  // Whole domains: thread t takes those d with d * team / kForceDomains == t.
  out.thread_of_block.resize(blocks);
  for (std::size_t b = 0; b < blocks; ++b)
    out.thread_of_block[b] = static_cast<std::uint16_t>(static_cast<int>(domain_of_block[b]) * team / kForceDomains);
  out.rows.resize(t_count);
  for (auto& r : out.rows) r.clear();
  for (std::size_t b = 0; b < blocks;) {
    std::size_t e = b + 1;
    while (e < blocks && out.thread_of_block[e] == out.thread_of_block[b]) ++e;
    out.rows[out.thread_of_block[b]].push_back(
        {static_cast<std::uint32_t>(b * kForceRows), static_cast<std::uint32_t>(std::min(n, e * kForceRows))});
    b = e;
  }
  if (team == 1) {
    out.remote.assign(1, {});
    out.boundary.assign(1, {});
    out.exports.assign(1, {});
    out.halo.assign(1, {});
    return;
  }
  // Each thread gathers its own (its first touch puts them in its memory); a smaller team than
  // asked (inside another parallel region) shares the work out.
  const std::size_t entries = indices.size();
  out.remote.resize(t_count);
  out.boundary.resize(t_count);
  out.exports.resize(t_count);
  out.halo.resize(t_count);
  for_each_member(team, [&](int t) {
    const auto tu = static_cast<std::size_t>(t);
    // Without branches: whether an entry names one of t's particles, and which of its two, follows
    // no pattern (with branches on them these passes cost a two-thread build more than its
    // serial parts). Each pass writes every entry and keeps those counted.
    const std::uint16_t* thread_of = out.thread_of_block.data();
    const auto mine = [thread_of, t](std::uint32_t p) -> std::uint32_t { return thread_of[p / kForceRows] == t; };
    // The other threads' particles t reads: marked, then numbered in ascending order (slot + 1).
    std::vector<std::uint32_t> slot(n, 0);
    std::size_t touching = 0;
    for (std::size_t k = interior_end; k < entries; ++k) {
      const std::uint32_t i = owners[k], j = indices[k];
      const std::uint32_t mine_i = mine(i), mine_j = mine(j), touch = mine_i | mine_j;
      touching += touch;
      slot[i] |= touch & (mine_i ^ 1u);
      slot[j] |= touch & (mine_j ^ 1u);
    }
    // These lists are kept between builds: sized exactly (tight_resize.hpp), not doubled.
    auto& r = out.remote[tu];
    resize_tight(r, static_cast<std::size_t>(std::count(slot.begin(), slot.end(), 1u)) + 1);
    std::uint32_t s_next = 0;
    for (std::size_t p = 0; p < n; ++p) {
      const std::uint32_t marked = slot[p];
      r[s_next] = static_cast<std::uint32_t>(p);
      s_next += marked;
      slot[p] = marked * s_next;
    }
    r.pop_back();
    const auto place = [&](std::uint32_t p) {
      const std::uint32_t own = mine(p);
      return own * p + (own ^ 1u) * (static_cast<std::uint32_t>(n) + slot[p] - 1);
    };
    auto& bd = out.boundary[tu];
    resize_tight(bd, touching + 1);
    std::size_t m = 0;
    for (std::size_t k = interior_end; k < entries; ++k) {
      const std::uint32_t i = owners[k], j = indices[k];
      // t's particle first (ForceShares::Boundary), selected without a branch.
      const std::uint32_t swap = mine(i) ^ 1u, keep = swap ^ 1u;
      const std::uint32_t own = keep * i + swap * j, other = keep * j + swap * i;
      bd[m] = {own, other, place(other)};
      m += mine(i) | mine(j);
    }
    bd.pop_back();
    out.halo[tu].assign(r.size(), Vec3{});
  });
  // Each exporter lists the copies it makes, reader by reader in slot order.
  for_each_member(team, [&](int u) {
    auto& e = out.exports[static_cast<std::size_t>(u)];
    std::size_t count = 0;
    for (const auto& r : out.remote)
      count += static_cast<std::size_t>(std::count_if(r.begin(), r.end(), [&](std::uint32_t p) { return out.mine(p, u); }));
    resize_tight(e, count);
    std::size_t m = 0;
    for (int t = 0; t < team; ++t) {
      const auto& r = out.remote[static_cast<std::size_t>(t)];
      for (std::size_t s = 0; s < r.size(); ++s)
        if (out.mine(r[s], u)) e[m++] = {r[s], static_cast<std::uint32_t>(s), static_cast<std::uint32_t>(t)};
    }
  });
}

std::size_t ForceShares::memory_bytes() const {
  std::size_t b = thread_of_block.capacity() * sizeof(std::uint16_t) + rows.capacity() * sizeof(rows[0]);
  for (const auto& r : rows) b += r.capacity() * sizeof(Rows);
  b += remote.capacity() * sizeof(remote[0]);
  for (const auto& r : remote) b += r.capacity() * sizeof(std::uint32_t);
  b += boundary.capacity() * sizeof(boundary[0]);
  for (const auto& e : boundary) b += e.capacity() * sizeof(Boundary);
  b += exports.capacity() * sizeof(exports[0]) + halo.capacity() * sizeof(halo[0]);
  for (const auto& e : exports) b += e.capacity() * sizeof(Export);
  for (const auto& h : halo) b += h.capacity() * sizeof(Vec3);
  return b;
}

std::size_t NeighborList::memory_bytes() const {
  std::size_t b = (offsets_.capacity() + boundary_offsets_.capacity() + indices_.capacity() + owners_.capacity()) *
                      sizeof(std::uint32_t) +
                  domain_of_block_.capacity() + block_keys_.capacity() * sizeof(std::uint64_t) + shares_.memory_bytes();
  for (const auto& rows : thread_rows_) b += rows.capacity() * sizeof(std::uint32_t);
  for (const auto& g : grids_) b += g.start.capacity() * sizeof(std::uint32_t) + g.packed.capacity() * sizeof(Grid::Entry);
  b += stencils_.capacity() * sizeof(Stencil);
  return b;
}

bool NeighborList::needs_rebuild(const ParticleState& state, const PeriodicBox& box) const {
  return displacement(state, box).pair >= skin_;
}

namespace {

// The two largest of a stream of values (NaNs skipped, as std::max skips them).
struct TopTwo {
  double first = -std::numeric_limits<double>::infinity();
  double second = -std::numeric_limits<double>::infinity();
  void add(double w) {
    if (!(w > second)) return;
    if (w > first) {
      second = first;
      first = w;
    } else {
      second = w;
    }
  }
};

}  // namespace

NeighborList::Displacement NeighborList::displacement(const ParticleState& state, const PeriodicBox& box) const {
  ++checks_;
  const std::size_t n = state.size();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (packed_count_ != n || offsets_.size() != n + 1) return {kInf, kInf, kInf, kInf};
  TopTwo top;
  double moved = 0.0, grown = -kInf;
  // Slot by slot of the packed copy (cell order): its float positions are the reference.
  const int threads = n >= static_cast<std::size_t>(kParallelMin) ? thread_count() : 1;
#pragma omp parallel num_threads(threads)
  {
    TopTwo mine;
    double my_moved = 0.0, my_grown = -kInf;
    for (const Grid& g : grids_) {
      const Grid::Entry* packed = g.packed.data();
      const double r_max = g.r_max;
      const long long count = static_cast<long long>(g.count);
#pragma omp for schedule(static) nowait
      for (long long k = 0; k < count; ++k) {
        const Grid::Entry& e = packed[k];
        const double d = norm(box.min_image(state.position[e.index] - Vec3{e.x, e.y, e.z}));
        const double grew = state.radius[e.index] - r_max;
        mine.add(d + grew);
        my_moved = std::max(my_moved, d);
        my_grown = std::max(my_grown, grew);
      }
    }
#pragma omp critical(vem_displacement)
    {
      top.add(mine.first);
      top.add(mine.second);
      moved = std::max(moved, my_moved);
      grown = std::max(grown, my_grown);
    }
  }
  // One particle has no partner but its own images, which the list never holds: the old rule.
  const double worst = std::max(top.first, 0.0);
  const double pair = n >= 2 ? top.first + top.second : 2 * worst;
  return {worst, pair, moved, grown};
}

}  // namespace vem::dem
