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
// Rows go in blocks of kForceRows; in every species run each thread takes one contiguous stretch
// of blocks holding an equal share of the run's cost, a row's entries plus one (force_cost_before,
// `first` a row's first entry, n + 1 of them), threaded from kForceMinBlocks blocks on. Thread t
// adds every force on its own particles: those of the pairs its rows hold, and the reactions of
// foreign[t], the entries of other threads' rows whose partner is one of its particles. Such an
// entry is evaluated by both threads from the same operands, so each particle's sum is that of one
// thread, term for term, in entry order. remote[t] names the other threads' particles it reads;
// their owners copy those positions into t's halo, contiguous, at the start of each force pass,
// and t reads them there (the halo holds the very values: the same operands, the same bits).
inline constexpr std::size_t kForceRows = 64;
inline constexpr long long kForceMinBlocks = kParallelMin / static_cast<long long>(kForceRows);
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
  std::vector<std::vector<std::uint32_t>> foreign;     // per thread: entries, ascending
  // per thread: the other threads' particles whose positions its force pass reads (its rows'
  // partners, its foreign entries' rows), ascending: its halo's slots, in that order.
  std::vector<std::vector<std::uint32_t>> remote;
  // The halo: thread t reads remote[t][s]'s position at halo[t][s]. Scattered through their
  // owners' arrays, those positions were lines the other core had just written, met one by one;
  // copied by their owners into one contiguous array (`exports`), they arrive as a stream.
  // partner_place[t]: for each entry of t's rows (its stretches in order, entry by entry), where
  // the partner's position is read: j itself when it is t's, n + s when it is remote[t][s].
  // foreign_pairs[t][f]: foreign entry f's row and partner (owners[k], indices[k], k = foreign[t][f])
  // and the row's halo slot, side by side: the walk reads them in order, not at k.
  struct Export {
    std::uint32_t particle;  // the exporting thread's particle
    std::uint32_t slot;      // its place in the reader's halo
    std::uint32_t reader;    // the thread whose halo it is
  };
  std::vector<std::vector<std::uint32_t>> partner_place;
  struct ForeignPair {
    std::uint32_t row, partner, slot;
  };
  std::vector<std::vector<ForeignPair>> foreign_pairs;
  std::vector<std::vector<Export>> exports;  // per exporting thread, by reader then slot
  std::vector<std::vector<Vec3>> halo;       // per reader; written each force pass
  bool mine(std::size_t particle, int t) const { return thread_of_block[particle / kForceRows] == t; }
  // A team of more than one, the team a parallel region opened now gets, and shares covering all
  // n particles: the force pass splits by these shares (and the unchecked update follows them);
  // otherwise one thread does it all.
  bool split_now(std::size_t n) const {
    return team > 1 && team == team_size_now() && thread_of_block.size() * kForceRows >= n;
  }
  std::size_t memory_bytes() const;
};

// The shares of a list of n rows (offsets, n + 1 of them; indices and owners, one per entry) among
// `team` threads; a team of one when there are fewer than kForceMinBlocks blocks. The foreign
// entries are gathered on `team` threads.
void share_force_rows(const std::vector<std::uint32_t>& offsets, const std::vector<std::uint32_t>& indices,
                      const std::vector<std::uint32_t>& owners, const Segments& runs, int team, ForceShares& out);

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
  std::span<const std::uint32_t> neighbors(std::size_t i) const {
    return {indices_.data() + offsets_[i], indices_.data() + offsets_[i + 1]};
  }
  const std::vector<std::uint32_t>& offsets() const { return offsets_; }
  const std::vector<std::uint32_t>& indices() const { return indices_; }
  // The row of each entry: lets a kernel walk a block's entries as one flat loop.
  const std::vector<std::uint32_t>& owners() const { return owners_; }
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
  // Appends row i to out at pos (growing out as needed); returns the new end.
  std::size_t scan_row(std::size_t i, const ParticleState& state, const PeriodicBox& box,
                       std::vector<std::uint32_t>& out, std::size_t pos) const;
  // Rows of the runs' share `t` of `team`, in particle order, appended to out from 0; sets
  // offsets_[i + 1] to row i's length (or to its end in out when `absolute`). Returns the end.
  std::size_t scan_share(int t, int team, const ParticleState& state, const PeriodicBox& box,
                         std::vector<std::uint32_t>& out, bool absolute);

  double skin_;
  double margin_ = 0.0;  // m, bound on the float rounding of a separation plus a radius sum
  ListKind kind_;
  std::vector<Grid> grids_;
  std::vector<Stencil> stencils_;
  std::vector<std::vector<std::uint32_t>> thread_rows_;  // builds on several threads: each one's rows
  std::size_t packed_count_ = 0;                         // particles binned at the last build
  std::vector<std::uint32_t> offsets_;
  std::vector<std::uint32_t> indices_;
  std::vector<std::uint32_t> owners_;
  ForceShares shares_;
  Segments runs_;
  std::size_t builds_ = 0;
  mutable std::size_t checks_ = 0;
};

}  // namespace vem::dem
