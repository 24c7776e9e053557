#include "observables.hpp"

#include <algorithm>
#include <cmath>

#include "contact_laws.hpp"
#include "errors.hpp"

namespace vem::dem {

namespace {
// Volume of the lens shared by spheres of radii a, b at centre distance d < a + b (m^3).
double lens_volume(double a, double b, double d) {
  if (d <= std::abs(a - b)) {  // one sphere inside the other
    const double r = std::min(a, b);
    return 4.0 / 3.0 * 3.14159265358979323846 * r * r * r;
  }
  const double h = a + b - d;
  return 3.14159265358979323846 * h * h * (d * d + 2 * d * (a + b) - 3 * (a - b) * (a - b)) / (12 * d);
}


// The system's own list when it is current (and full, if `need_full`), else a fresh one
// (skin 0, full) in `fallback`.
const NeighborList& contact_list(const System& system, NeighborList& fallback, bool need_full = false) {
  if (system.neighbors_current() && !(need_full && system.neighbors().kind() != ListKind::full))
    return system.neighbors();
  fallback.build(system.state(), system.box());
  return fallback;
}

// Calls on(i, j, d, r, overlap, k_n) for every ordered pair (i, j) in contact: rows in order, and
// with a half list each pair's reverse (j, i, -d) right after it.
template <class OnContact>
void walk_contacts(const System& system, const NeighborList& list, OnContact&& on) {
  const ParticleState& s = system.state();
  const PeriodicBox& box = system.box();
  const PairTable& pairs = system.pairs();
  const bool half = list.kind() == ListKind::half;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (const auto part : list.row_parts(i))
      for (std::uint32_t j : part) {
        const Vec3 d = box.min_image(s.position[i] - s.position[j]);
        const double r = norm(d);
        const double overlap = s.radius[i] + s.radius[j] - r;
        if (!(overlap > 0.0) || r == 0.0) continue;
        const double k = pairs.k_n(s.species[i], s.species[j]);
        on(i, j, d, r, overlap, k);
        if (half) on(j, i, d * -1.0, r, overlap, k);
      }
}

}  // namespace

RelaxationMetrics relaxation_metrics(const System& system) {
  NeighborList fallback(0.0);
  const NeighborList& list = contact_list(system, fallback);
  RelaxationMetrics out;
  const std::size_t n = system.state().size();
  double sum_force = 0.0;
  std::vector<Vec3> net(n);
  std::vector<char> touched(n, 0);
  walk_contacts(system, list, [&](std::size_t i, std::uint32_t j, const Vec3& d, double r, double overlap, double k) {
    const double fn = LinearNormal::force(k, overlap);
    net[i] += d * (fn / r);
    touched[i] = 1;
    if (j < i) return;
    ++out.contacts;
    out.max_overlap = std::max(out.max_overlap, overlap);
    out.strain_energy += LinearNormal::energy(k, overlap);
    sum_force += fn;
  });
  double sum_net = 0.0;
  std::size_t with_contacts = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (touched[i]) {
      ++with_contacts;
      sum_net += norm(net[i]);
    }
  if (out.contacts > 0 && sum_force > 0.0)
    out.unbalanced_force_ratio = (sum_net / static_cast<double>(with_contacts)) /
                                 (sum_force / static_cast<double>(out.contacts));
  return out;
}

ContactSummary summarize_contacts(const System& system) {
  const ParticleState& s = system.state();
  const PeriodicBox& box = system.box();
  const std::size_t n = s.size();
  const std::size_t ns = system.pairs().species_count();
  NeighborList fallback(0.0);
  const NeighborList& list = contact_list(system, fallback, /*need_full=*/true);  // the rattler peel walks rows

  ContactSummary out;
  out.contacts_per_pair.assign(ns * ns, 0);
  out.max_overlap_per_pair.assign(ns * ns, 0.0);
  std::vector<Vec3> net(n);
  std::vector<std::uint32_t> degree(n, 0);
  std::vector<double> stiffness_load(n, 0.0);  // sum_j k_ij (1/m_i + 1/sqrt(m_i m_j)), 1/s^2
  double sum_force = 0.0, virial = 0.0;
  walk_contacts(system, list, [&](std::size_t i, std::uint32_t j, const Vec3& d, double r, double overlap, double k) {
    const double fn = LinearNormal::force(k, overlap);
    net[i] += d * (fn / r);
    ++degree[i];
    stiffness_load[i] += k * (s.inv_mass[i] + std::sqrt(s.inv_mass[i] * s.inv_mass[j]));
    if (j < i) return;  // the pair quantities once
    const std::size_t a = s.species[i], b = s.species[j];
    ++out.contacts;
    const std::size_t pair = std::min(a, b) * ns + std::max(a, b);
    ++out.contacts_per_pair[pair];
    out.max_overlap_per_pair[pair] = std::max(out.max_overlap_per_pair[pair], overlap);
    out.strain_energy += LinearNormal::energy(k, overlap);
    out.max_overlap = std::max(out.max_overlap, overlap);
    out.overlap_volume += lens_volume(s.radius[i], s.radius[j], r);
    sum_force += fn;
    virial += fn * r;
  });
  double sum_net = 0.0;
  const double dt2 = system.dt() * system.dt();
  for (std::size_t i = 0; i < n; ++i) {
    if (degree[i] > 0) {
      ++out.particles_with_contacts;
      sum_net += norm(net[i]);
    }
    if (dt2 * stiffness_load[i] > 4.0) ++out.stiffness_flags;
  }
  if (out.contacts > 0 && sum_force > 0.0)
    out.unbalanced_force_ratio = (sum_net / static_cast<double>(out.particles_with_contacts)) /
                                 (sum_force / static_cast<double>(out.contacts));
  out.virial_pressure = virial / (3.0 * box.volume());

  // Rattler removal: peel particles with fewer than 4 contacts until none is left to peel.
  std::vector<char> removed(n, 0);
  std::vector<std::uint32_t> queue;
  for (std::size_t i = 0; i < n; ++i)
    if (degree[i] < 4) {
      removed[i] = 1;
      queue.push_back(static_cast<std::uint32_t>(i));
    }
  while (!queue.empty()) {
    const std::uint32_t i = queue.back();
    queue.pop_back();
    for (const auto part : list.row_parts(i))
      for (std::uint32_t j : part) {
        if (removed[j]) continue;
        // The same contact test as the degree count above (overlap > 0, r > 0), so that only
        // counted contacts are taken away (a coincident pair, r = 0, is no contact).
        const double r = norm(box.min_image(s.position[i] - s.position[j]));
        if (!(s.radius[i] + s.radius[j] - r > 0.0) || r == 0.0) continue;
        if (--degree[j] < 4) {
          removed[j] = 1;
          queue.push_back(j);
        }
      }
  }
  std::size_t backbone_contacts = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (!removed[i]) {
      ++out.non_rattlers;
      backbone_contacts += degree[i];
    }
  out.mechanical_coordination =
      out.non_rattlers ? static_cast<double>(backbone_contacts) / static_cast<double>(out.non_rattlers) : 0.0;
  return out;
}

std::vector<std::size_t> neighbor_counts(const std::vector<Vec3>& position,
                                         const std::vector<std::uint8_t>& species,
                                         const PeriodicBox& box, std::uint8_t a, double distance) {
  if (position.size() != species.size()) throw EngineError("neighbor_counts: array sizes differ");
  if (!(distance > 0.0) || distance >= box.min_edge() / 2)
    throw EngineError("neighbor_counts: distance must be in (0, l/2)");
  // Cells of edge >= distance; the 27-cell stencil (whole rows when a dimension is short).
  const Vec3 l = box.edges();
  const double edges[3] = {l.x, l.y, l.z};
  int nc[3];
  for (int d = 0; d < 3; ++d) nc[d] = std::max(1, static_cast<int>(edges[d] / distance));
  auto cell1 = [&](double x, int d) {
    int c = static_cast<int>(x / (edges[d] / nc[d]));
    return c < 0 ? 0 : (c >= nc[d] ? nc[d] - 1 : c);
  };
  const std::size_t cells = static_cast<std::size_t>(nc[0]) * nc[1] * nc[2];
  std::vector<std::uint32_t> start(cells + 1, 0), members;
  std::vector<std::uint32_t> cell_of(position.size(), 0);
  for (std::size_t i = 0; i < position.size(); ++i) {
    if (species[i] != a) continue;
    const Vec3 p = box.wrap_any(position[i]);
    cell_of[i] = static_cast<std::uint32_t>((cell1(p.z, 2) * nc[1] + cell1(p.y, 1)) * nc[0] + cell1(p.x, 0));
    ++start[cell_of[i] + 1];
  }
  for (std::size_t c = 1; c <= cells; ++c) start[c] += start[c - 1];
  members.resize(start[cells]);
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < position.size(); ++i)
    if (species[i] == a) members[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);

  std::vector<std::size_t> count(position.size(), 0);
  const double d2 = distance * distance;
  for (std::size_t i = 0; i < position.size(); ++i) {
    if (species[i] != a) continue;
    const Vec3 p = box.wrap_any(position[i]);
    const int home[3] = {cell1(p.x, 0), cell1(p.y, 1), cell1(p.z, 2)};
    int lo[3], span[3];
    for (int d = 0; d < 3; ++d) {
      if (nc[d] < 3) { lo[d] = 0; span[d] = nc[d]; }
      else { lo[d] = home[d] - 1; span[d] = 3; }
    }
    for (int dz = 0; dz < span[2]; ++dz)
      for (int dy = 0; dy < span[1]; ++dy)
        for (int dx = 0; dx < span[0]; ++dx) {
          const int cx = (lo[0] + dx + nc[0]) % nc[0];
          const int cy = (lo[1] + dy + nc[1]) % nc[1];
          const int cz = (lo[2] + dz + nc[2]) % nc[2];
          const std::size_t c = (static_cast<std::size_t>(cz) * nc[1] + cy) * nc[0] + cx;
          for (std::uint32_t k = start[c]; k < start[c + 1]; ++k) {
            const std::uint32_t j = members[k];
            if (j == i) continue;
            const Vec3 d = box.min_image(p - box.wrap_any(position[j]));
            if (dot(d, d) < d2) ++count[i];
          }
        }
  }
  return count;
}

double coordination_number(const std::vector<Vec3>& position, const std::vector<std::uint8_t>& species,
                           const PeriodicBox& box, std::uint8_t a, double distance) {
  const auto count = neighbor_counts(position, species, box, a, distance);
  std::size_t members = 0, total = 0;
  for (std::size_t i = 0; i < species.size(); ++i)
    if (species[i] == a) {
      ++members;
      total += count[i];
    }
  return members ? static_cast<double>(total) / static_cast<double>(members) : 0.0;
}

}  // namespace vem::dem
