#pragma once
// Verlet neighbour list built from one cell grid per species.
//
// Two kinds:
// - full: pair (i, j) appears in row i and in row j. Each particle sums its own force with no
//   atomics and in a fixed order. The frictional kernel needs it: each row keeps its own springs.
// - half: pair (i, j) appears once, in one of the two rows (the half stencil: see scan_row). The
//   frictionless kernel evaluates each pair once and adds it to both particles, each thread only
//   to its own (ForceShares below), again with no atomics and in a fixed order.
// Either way forces do not depend on the thread count.
//
// The scan reads a float copy of each position (x0, the reference) and takes every particle of
// species b as large as the largest, R_b (the paper's species are monodisperse: then this is
// every particle's radius). Pair (i, j) is listed when |x0_i - x0_j| < R_a + R_b + skin, and
// may be up to margin() beyond (rounding). A pair not listed can touch only once
//   w_i + w_j >= skin,  w_i = |x_i - x0_i| + (r_i - R_a),
// so the list stays valid while the two largest w_i sum to less than the skin (growth counts
// like displacement). The usual rule, max_i w_i < skin / 2, is the same bound taken as if the
// fastest particle had a twin: it rebuilds whenever this one does, and earlier. The reference costs no memory of its own: it is the grids'
// packed copy, which the rule reads back.
//
// Radius ratios from 1:200 (voids start at 0.005 r_S) to 3:1 are handled without cells of the
// largest size: species b is binned on its own grid, whose cell edge is
//   max(2 R_b + skin, (V / N_b)^(1/3))
// (about one particle per cell at least), and particle i of species a scans the cells of grid b
// within ceil((R_a + R_b + skin) / cell edge) in each direction: a wider stencil where
// large particles meet small cells.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "box.hpp"
#include "parallel.hpp"
#include "particles.hpp"

namespace vem::dem {

enum class ListKind : std::uint8_t { full, half };

// The cell of coordinate x (m) on a grid of n cells of edge `cell` (inv_cell = 1 / cell): x / cell
// truncated and clamped to [0, n), found with a product (neighbor_list.cpp says why it is the same).
int cell_index_1d(double x, double cell, double inv_cell, int n);

// How the frictionless force pass (force_kernel.hpp) splits a half list among a team of threads.
// Rows go in blocks of kForceRows. From kForceMinBlocks blocks on (a size, not a team), the
// particles fall into kForceDomains domains: in every species run, domain d takes one contiguous
// stretch of blocks holding an equal share of the run's cost, a row's entries plus one
// (force_cost_before, `first` a row's first entry, n + 1 of them). The list holds its entries in
// two parts: first the interior entries (both particles in one domain), rows ascending, then the
// boundary entries (particles in two domains), rows ascending; that is the force pass's order
// (each particle's sum runs in it), on any team. A team takes whole domains (thread t those d
// with d * team / kForceDomains == t): each thread adds every force on its own particles, those
// of its rows' interior entries, which name only its particles, and those of the boundary
// entries that name one of them (boundary[t], in entry order). A boundary entry across two
// threads is evaluated by both from the same operands (by the partner's thread with the two
// swapped, which negates the term exactly: Boundary), so each particle's sum is that of one
// thread, term for term. remote[t] names the other threads' particles it reads; their owners
// copy those positions into t's halo, contiguous, at the start of each force pass, and t reads
// them there (the halo holds the very values: the same operands, the same bits).
inline constexpr std::size_t kForceRows = 64;
inline constexpr long long kForceMinBlocks = kParallelMin / static_cast<long long>(kForceRows);
inline constexpr int kForceDomains = 8;
inline auto force_cost_before(const std::vector<std::uint32_t>& first, std::size_t n) {
  return [&first, n](std::size_t b) {
    const std::size_t i = std::min(n, b * kForceRows);
    return static_cast<std::size_t>(first[i]) + i;
  };
}

struct ForceShares {
  struct Rows {
    std::uint32_t begin, end;  // particles [begin, end)
  };
  int team = 1;
  std::vector<std::uint16_t> thread_of_block;          // per block of kForceRows rows
  std::vector<std::vector<Rows>> rows;                 // per thread: its stretches, ascending
  // per thread: the other threads' particles whose positions its force pass reads (the boundary
  // entries' other particles), ascending: its halo's slots, in that order.
  std::vector<std::vector<std::uint32_t>> remote;
  // The halo: thread t reads remote[t][s]'s position at halo[t][s]. Scattered through their
  // owners' arrays, those positions were lines the other core had just written, met one by one;
  // copied by their owners into one contiguous array (`exports`), they arrive as a stream.
  struct Export {
    std::uint32_t particle;  // the exporting thread's particle
    std::uint32_t slot;      // its place in the reader's halo
    std::uint32_t reader;    // the thread whose halo it is
  };
  // A boundary entry that names one of t's particles, that particle first: i is t's (the
  // entry's row, or its partner where the row is another thread's: swapped), j the other, and
  // place_j where j's position is read (j itself when t's, n + its halo slot when not). The
  // force kernel evaluates a swapped entry from x_j - x_i: the minimum image of -d is exactly -d
  // (box.hpp), so the term is exactly the row's negated, and i's sum takes the same bits. With
  // t's particle first the walk reads one position through a place, not two, and adds one term
  // that may be elsewhere; and an entry takes 12 bytes, not 16.
  struct Boundary {
    std::uint32_t i, j, place_j;
  };
  std::vector<std::vector<Boundary>> boundary;  // per thread, in entry order
  std::vector<std::vector<Export>> exports;     // per exporting thread, by reader then slot
  std::vector<std::vector<Vec3>> halo;          // per reader; written each force pass
  bool mine(std::size_t particle, int t) const { return thread_of_block[particle / kForceRows] == t; }
  // A team of more than one, the team a parallel region opened now gets, and shares covering all
  // n particles: the force pass splits by these shares (and the unchecked update follows them);
  // otherwise one thread does it all.
  bool split_now(std::size_t n) const {
    return team > 1 && team == team_size_now() && covers(n);
  }
  bool covers(std::size_t n) const { return thread_of_block.size() * kForceRows >= n; }
  std::size_t memory_bytes() const;
};

// The places on the Morton curve of blocks [b_begin, b_end) of kForceRows particles at
// `positions` in `box`, into keys[b]: the median Morton code of every fourth particle of block b
// in the high half, b in the low half (the median: a particle that has moved away from its
// block-mates does not move the block).
void block_keys(std::span<const Vec3> positions, const PeriodicBox& box, std::size_t b_begin, std::size_t b_end,
                std::uint64_t* keys);

// The domain of each block of a list of n rows (offsets: each row's first entry, n + 1 of them,
// rows contiguous) split by `runs`, the blocks' places `keys` (block_keys, one a block):
// kForceDomains domains from kForceMinBlocks blocks on, else one (all 0).
void force_domains(const std::vector<std::uint32_t>& offsets, const Segments& runs, std::span<const std::uint64_t> keys,
                   std::vector<std::uint8_t>& out);

// The shares among `team` threads of a list whose interior entries end at `interior_end` (the
// boundary entries after it; owners and indices, one per entry), its blocks' domains
// `domain_of_block`: a team of one when the list has a single domain.
void share_force_rows(std::size_t n, std::size_t interior_end, const std::vector<std::uint32_t>& indices,
                      const std::vector<std::uint32_t>& owners, const std::vector<std::uint8_t>& domain_of_block,
                      int team, ForceShares& out);

class NeighborList {
 public:
  explicit NeighborList(double skin = 0.0, ListKind kind = ListKind::full) : skin_(skin), kind_(kind) {}

  double skin() const { return skin_; }
  // Pairs are listed when closer than R_a + R_b + skin + margin() in the float copy the scan reads
  // (m, l_max 2^-21 for the box's longest edge l_max): every pair within R_a + R_b + skin is. It
  // also bounds |x - x0| right after a build (the float copy's rounding).
  double margin() const { return margin_; }
  ListKind kind() const { return kind_; }
  void set_skin(double skin) { skin_ = skin; }

  void build(const ParticleState& state, const PeriodicBox& box);

  // True when two particles together moved plus grew by skin or more since the last build (or
  // never built): only then can a pair the list does not hold touch.
  bool needs_rebuild(const ParticleState& state, const PeriodicBox& box) const;
  // The rebuild rule's measure since the last build (m), with w_i = |x_i - x0_i| + (r_i - R_a):
  // `pair` is the sum of the two largest w_i, which needs_rebuild compares with the skin;
  // `worst` is max_i w_i (at least 0); `moved` is max_i |x_i - x0_i| and `grown` max_i (r_i - R_a),
  // with x0 the float reference and R_a the largest radius of i's species at the build. All
  // infinite when the list was not built for these particles.
  struct Displacement {
    double worst, pair, moved, grown;
  };
  Displacement displacement(const ParticleState& state, const PeriodicBox& box) const;
  std::size_t displacement_checks() const { return checks_; }  // calls of displacement()

  std::size_t particle_count() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  // Row i's entries: its interior part, then its boundary part (half lists of several domains;
  // otherwise the second part is empty). Which part an entry is in says nothing of the pair.
  std::array<std::span<const std::uint32_t>, 2> row_parts(std::size_t i) const {
    return {std::span<const std::uint32_t>{indices_.data() + offsets_[i], indices_.data() + offsets_[i + 1]},
            std::span<const std::uint32_t>{indices_.data() + boundary_offsets_[i], indices_.data() + boundary_offsets_[i + 1]}};
  }
  std::size_t row_size(std::size_t i) const {
    return (offsets_[i + 1] - offsets_[i]) + (boundary_offsets_[i + 1] - boundary_offsets_[i]);
  }
  // Row i's interior entries are [offsets()[i], offsets()[i + 1]), its boundary entries
  // [boundary_offsets()[i], boundary_offsets()[i + 1]); boundary_offsets()[0] == offsets()[n].
  const std::vector<std::uint32_t>& offsets() const { return offsets_; }
  const std::vector<std::uint32_t>& boundary_offsets() const { return boundary_offsets_; }
  const std::vector<std::uint32_t>& indices() const { return indices_; }
  // The row of each entry: lets a kernel walk the entries as one flat loop, in the force pass's
  // order.
  const std::vector<std::uint32_t>& owners() const { return owners_; }
  // The force pass's domains, one per block of kForceRows rows (ForceShares above).
  const std::vector<std::uint8_t>& domain_of_block() const { return domain_of_block_; }
  // Half lists: the force pass's split for the team the last build saw (omp_get_max_threads(); a
  // team of one for full lists).
  const ForceShares& force_shares() const { return shares_; }
  ForceShares& force_shares() { return shares_; }  // the force pass writes the halos
  std::size_t entries() const { return indices_.size(); }
  // The runs of one species in particle order at the last build: every threaded loop over
  // particles splits them alike (parallel.hpp).
  const Segments& runs() const { return runs_; }
  std::size_t builds() const { return builds_; }
  std::size_t memory_bytes() const;  // heap held by the list and its grids

 private:
  struct Grid {
    int n[3] = {1, 1, 1};      // cells per dimension
    double cell[3] = {1, 1, 1};  // cell edge per dimension, m
    double inv_cell[3] = {1, 1, 1};  // 1 / cell, 1/m
    double r_max = 0.0;          // m, R_b: the largest radius of the species at the build
    std::vector<std::uint32_t> start;  // size cells + 1, into `packed`
    // Members cell by cell, ascending index in a cell: a cell's candidates are read from
    // contiguous memory. Floats (16 bytes, not 28): the scan widens its cut by margin_ to cover
    // the rounding, and the rebuild rule measures from these very values.
    struct Entry {
      float x, y, z;
      std::uint32_t index;  // the particle
    };
    std::vector<Entry> packed;
    std::size_t count = 0;
    int cell_of(const Vec3& p) const;
  };

  // What row i of species a scans in grid b, set by bin(): stencils_[a * grids + b].
  struct Stencil {
    int w[3] = {0, 0, 0};                   // cells each way: ceil((R_a + R_b + skin) / cell)
    bool wraps[3] = {false, false, false};  // 2 w + 1 cells reach round the box: the whole row
    double cut2 = 0.0;                      // m^2, the exact test's cut
    float cut2_float = 0.0f;                // m^2, the float prefilter's (wider)
    bool use_float = false;                 // the prefilter's floats and lanes hold this scene
  };

  void bin(const ParticleState& state, const PeriodicBox& box);
  // bin's counting sort of the particles into the grids' cells (start, packed), on `threads`.
  void sort_into_cells(const ParticleState& state, int threads);
  static Grid::Entry packed_entry(const Vec3& x, std::size_t i) {
    return {static_cast<float>(x.x), static_cast<float>(x.y), static_cast<float>(x.z), static_cast<std::uint32_t>(i)};
  }
  // Appends row i to out at pos (growing out as needed); returns the new end.
  std::size_t scan_row(std::size_t i, const ParticleState& state, const PeriodicBox& box,
                       std::vector<std::uint32_t>& out, std::size_t pos) const;
  // Rows of the runs' share `t` of `team`, in particle order, appended to out from 0; sets
  // offsets_[i + 1] to row i's length (or to its end in out when `absolute`). Returns the end.
  std::size_t scan_share(int t, int team, const ParticleState& state, const PeriodicBox& box,
                         std::vector<std::uint32_t>& out, bool absolute);

  // The build's split of each row into its two parts (half lists of several domains), from the
  // rows' starts in offsets_. On several threads: the interior entries of each row of thread t's
  // share (its rows in `rows`, `used` entries, as scan_share wrote them) into
  // boundary_offsets_[i + 1], with `marks` as scratch; offsets_ and boundary_offsets_ from the rows' starts and their interior
  // lengths to the parts' starts; t's rows from `rows` into their parts of indices_ and owners_
  // (marks, as count_interior left it, again as scratch). On one thread, the rows written in
  // place in indices_ split where they are. fill_owners: owners_ over rows [begin, end).
  // for_each_block_of_share: chunk(i0, i1, p) for t's rows by blocks of kForceRows (rows
  // [i0, i1), their first entry at p in t's buffer), returning the chunk's end.
  template <class Chunk>
  void for_each_block_of_share(int t, int team, Chunk&& chunk) const;
  void count_interior(int t, int team, const std::uint32_t* rows, std::size_t used, std::vector<std::uint32_t>& marks);
  void split_offsets(std::size_t n);
  void place_share(int t, int team, const std::uint32_t* rows, std::vector<std::uint32_t>& marks);
  void place_rows_in_place(std::size_t n);
  void fill_owners(std::size_t begin, std::size_t end);

  double skin_;
  double margin_ = 0.0;  // m, bound on the float rounding of a separation plus a radius sum
  ListKind kind_;
  std::vector<Grid> grids_;
  std::vector<Stencil> stencils_;
  std::vector<std::vector<std::uint32_t>> thread_rows_;  // builds on several threads: each one's rows
  std::size_t packed_count_ = 0;                         // particles binned at the last build
  std::vector<std::uint32_t> offsets_;
  std::vector<std::uint32_t> boundary_offsets_;
  std::vector<std::uint8_t> domain_of_block_;
  std::vector<std::uint64_t> block_keys_;  // half lists of several domains: block_keys at the build
  std::vector<std::uint32_t> indices_;
  std::vector<std::uint32_t> owners_;
  ForceShares shares_;
  Segments runs_;
  std::size_t builds_ = 0;
  mutable std::size_t checks_ = 0;
};

}  // namespace vem::dem
