#include "thread_traffic.hpp"

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "dem/neighbor_list.hpp"
#include "dem/parallel.hpp"

namespace vem::bench {

namespace {

using vem::dem::NeighborList;

// The thread each block of `block` particles gets from parallel_for_blocks with these costs and
// runs, on `threads` threads (the engine's split, replayed).
template <class CostBefore>
std::vector<int> block_threads(std::size_t n, std::size_t block, CostBefore&& cost_before, const vem::dem::Segments& runs,
                               long long min_parallel, int threads) {
  const std::size_t blocks = (n + block - 1) / block;
  std::vector<int> owner(blocks, 0);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  vem::dem::parallel_for_blocks(blocks, [&](std::size_t b) { owner[b] = omp_get_thread_num(); }, cost_before,
                                min_parallel, runs.in_blocks(block));
  omp_set_num_threads(saved);
  return owner;
}

// Per-line coherence state for up to 32 threads: the threads holding a valid copy (bits). A
// write leaves the writer the only holder.
class Lines {
 public:
  explicit Lines(std::size_t count) : valid_(count, 0) {}
  void read(std::size_t line, int t) {
    const std::uint32_t bit = 1u << t;
    if (!(valid_[line] & bit)) {
      if (valid_[line] != 0) ++moves_;  // another core holds it (written, or shared after a write)
      valid_[line] |= bit;
    }
  }
  void write(std::size_t line, int t) {
    const std::uint32_t bit = 1u << t;
    if (valid_[line] & ~bit) ++moves_;  // others hold it: it comes over, or theirs are invalidated
    valid_[line] = bit;
  }
  std::size_t moves() const { return moves_; }
  void reset_count() { moves_ = 0; }

 private:
  std::vector<std::uint32_t> valid_;
  std::size_t moves_ = 0;
};

constexpr std::size_t kLine = 64;  // bytes

}  // namespace

ThreadTraffic thread_traffic(const vem::dem::System& sys, int threads) {
  const NeighborList& list = sys.neighbors();
  if (list.kind() != vem::dem::ListKind::half) throw std::invalid_argument("thread_traffic: needs a half list (frictionless)");
  if (threads < 1 || threads > 32) throw std::invalid_argument("thread_traffic: threads must be 1 - 32");
  const std::size_t n = sys.state().size();
  if (list.particle_count() != n) throw std::invalid_argument("thread_traffic: the list was not built for these particles");
  // The engine's own split of each pass (neighbor_list.hpp's ForceShares, parallel.hpp).
  vem::dem::ForceShares shares;
  vem::dem::share_force_rows(n, list.offsets()[n], list.indices(), list.owners(), list.domain_of_block(), threads, shares);
  const std::vector<int> update = block_threads(n, vem::dem::kReductionBlock, vem::dem::reduction_cost_before, list.runs(),
                                                vem::dem::reduction_min_blocks(n), threads);
  auto fp = [&](std::size_t i) { return static_cast<int>(shares.thread_of_block[i / vem::dem::kForceRows]); };
  // The update of the steps that sum no kinetic energy (all but one in kEnergyEvery) follows the
  // force shares when they split (integrator.hpp); the others, the reduction's blocks.
  auto up = [&](std::size_t i) { return shares.team > 1 ? fp(i) : update[i / vem::dem::kReductionBlock]; };

  const std::size_t vec3 = sizeof(vem::dem::Vec3);
  Lines position((n * vec3 + kLine - 1) / kLine), force((n * vec3 + kLine - 1) / kLine);
  // Every line a Vec3 element covers (24 bytes can straddle two).
  auto each_line = [&](std::size_t i, auto&& f) {
    for (std::size_t l = i * vec3 / kLine; l <= (i * vec3 + vec3 - 1) / kLine; ++l) f(l);
  };
  // Each reader's halo (ForceShares::halo), an array of Vec3 of its own: a slot's lines as a
  // particle's are.
  std::vector<Lines> halo;
  for (const auto& r : shares.remote) halo.emplace_back((r.size() * vec3 + kLine - 1) / kLine);
  const auto& offsets = list.offsets();
  const auto& indices = list.indices();
  const auto& owners = list.owners();
  const auto n32 = static_cast<std::uint32_t>(n);
  for (int step = 0; step < 2; ++step) {
    if (step == 1) {
      position.reset_count();
      force.reset_count();
      for (Lines& h : halo) h.reset_count();
    }
    for (int t = 0; t < threads; ++t)  // update
      for (std::size_t i = 0; i < n; ++i)
        if (up(i) == t) {
          each_line(i, [&](std::size_t l) { force.read(l, t); });
          each_line(i, [&](std::size_t l) { position.write(l, t); });
        }
    const int team = shares.team;
    for (int u = 0; u < team && team > 1; ++u)  // the force pass's start: the owners fill the halos
      for (const auto& e : shares.exports[static_cast<std::size_t>(u)]) {
        each_line(e.particle, [&](std::size_t l) { position.read(l, u); });
        each_line(e.slot, [&](std::size_t l) { halo[e.reader].write(l, u); });
      }
    for (int t = 0; t < team; ++t) {  // forces: the other threads' positions from t's halo
      const auto tu = static_cast<std::size_t>(t);
      auto read_at = [&](std::uint32_t place) {
        if (place < n32) each_line(place, [&](std::size_t l) { position.read(l, t); });
        else each_line(place - n32, [&](std::size_t l) { halo[tu].read(l, t); });
      };
      auto add_to = [&](std::uint32_t j) { each_line(j, [&](std::size_t l) { force.read(l, t); force.write(l, t); }); };
      for (const auto& r : shares.rows[tu])  // its interior entries name only its particles
        for (std::size_t i = r.begin; i < r.end; ++i) {
          each_line(i, [&](std::size_t l) { force.write(l, t); });
          for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
            read_at(static_cast<std::uint32_t>(i));
            read_at(indices[k]);
            add_to(indices[k]);
          }
        }
      // The boundary entries that name one of its particles (all of them on one thread).
      if (team > 1) {
        for (const auto& e : shares.boundary[tu]) {  // e.i is t's
          read_at(e.i);
          read_at(e.place_j);
          add_to(e.i);
          if (e.place_j < n32) add_to(e.place_j);
        }
      } else {
        for (std::size_t k = offsets[n]; k < list.entries(); ++k) {
          read_at(owners[k]);
          read_at(indices[k]);
          add_to(owners[k]);
          add_to(indices[k]);
        }
      }
    }
  }
  ThreadTraffic out;
  out.threads = threads;
  out.particles = n;
  out.entries = list.entries();
  for (std::size_t k = 0; k < list.entries(); ++k) out.entries_across += fp(owners[k]) != up(indices[k]);
  // A boundary entry across two threads is in both threads' lists.
  for (const auto& bd : shares.boundary)
    for (const auto& e : bd) out.entries_twice += fp(e.i) != fp(e.j);
  out.entries_twice /= 2;
  out.position_lines = position.moves();
  out.force_lines = force.moves();
  for (const Lines& h : halo) out.halo_lines += h.moves();
  return out;
}

}  // namespace vem::bench
