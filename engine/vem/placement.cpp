#include "placement.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "dem/spatial_order.hpp"
#include "json_reader.hpp"

namespace vem::protocol {

using vem::dem::Vec3;

namespace {

// A hash grid over the spheres placed so far; cells of edge >= the largest diameter (but no
// more cells than particles), so a new sphere checks the 27 cells around it.
class Grid {
 public:
  Grid(const vem::dem::PeriodicBox& box, double cell_target) : box_(box) {
    const Vec3 l = box.edges();
    const double e[3] = {l.x, l.y, l.z};
    for (int d = 0; d < 3; ++d) {
      n_[d] = std::max(1, static_cast<int>(e[d] / cell_target));
      cell_[d] = e[d] / n_[d];
    }
    cells_.resize(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]);
  }
  void insert(std::uint32_t i, const Vec3& p) { cells_[index(p)].push_back(i); }
  template <class F>
  bool any_near(const Vec3& p, F&& hit) const {
    int c[3] = {coord(p.x, 0), coord(p.y, 1), coord(p.z, 2)};
    const int span[3] = {std::min(3, n_[0]), std::min(3, n_[1]), std::min(3, n_[2])};
    for (int dz = 0; dz < span[2]; ++dz)
      for (int dy = 0; dy < span[1]; ++dy)
        for (int dx = 0; dx < span[0]; ++dx) {
          const int x = span[0] == 3 ? (c[0] + dx - 1 + n_[0]) % n_[0] : dx;
          const int y = span[1] == 3 ? (c[1] + dy - 1 + n_[1]) % n_[1] : dy;
          const int z = span[2] == 3 ? (c[2] + dz - 1 + n_[2]) % n_[2] : dz;
          for (std::uint32_t j : cells_[(static_cast<std::size_t>(z) * n_[1] + y) * n_[0] + x])
            if (hit(j)) return true;
        }
    return false;
  }

 private:
  int coord(double x, int d) const {
    const int c = static_cast<int>(x / cell_[d]);
    return c < 0 ? 0 : (c >= n_[d] ? n_[d] - 1 : c);
  }
  std::size_t index(const Vec3& p) const {
    return (static_cast<std::size_t>(coord(p.z, 2)) * n_[1] + coord(p.y, 1)) * n_[0] + coord(p.x, 0);
  }
  const vem::dem::PeriodicBox& box_;
  int n_[3];
  double cell_[3];
  std::vector<std::vector<std::uint32_t>> cells_;
};

}  // namespace

void place_without_overlap(const vem::dem::PeriodicBox& box, vem::dem::Random& rng,
                           const PlacementRequest& request, std::vector<Vec3>& centres,
                           std::vector<double>& radii, const char* what) {
  const std::size_t total = centres.size() + static_cast<std::size_t>(request.count);
  double r_max = request.radius;
  for (double r : radii) r_max = std::max(r_max, r);
  const double target = std::max(2.0 * r_max, std::cbrt(box.volume() / static_cast<double>(std::max<std::size_t>(total, 1))));
  Grid grid(box, target);
  for (std::size_t i = 0; i < centres.size(); ++i) grid.insert(static_cast<std::uint32_t>(i), centres[i]);
  const Vec3 l = box.edges();
  for (std::int64_t k = 0; k < request.count; ++k) {
    bool placed = false;
    for (int t = 0; t < request.tries && !placed; ++t) {
      const Vec3 p{rng.uniform() * l.x, rng.uniform() * l.y, rng.uniform() * l.z};
      const bool blocked = grid.any_near(p, [&](std::uint32_t j) {
        const Vec3 d = box.min_image(p - centres[j]);
        const double reach = request.radius + radii[j];
        return dot(d, d) < reach * reach;
      });
      if (blocked) continue;
      grid.insert(static_cast<std::uint32_t>(centres.size()), p);
      centres.push_back(p);
      radii.push_back(request.radius);
      placed = true;
    }
    if (!placed) {
      std::ostringstream m;
      m << "placement failed: " << what << " particle " << k + 1 << " of " << request.count
        << " found no free position in " << request.tries
        << " tries (/placement_tries); the box is too full at this radius: lower the volume "
           "fraction or the number of particles, or raise /placement_tries";
      throw InputError(m.str());
    }
  }
}

void order_spatially(const vem::dem::PeriodicBox& box, std::vector<vem::dem::Vec3>& centres, std::vector<double>& radii,
                     std::size_t first, std::size_t last) {
  if (last <= first + 1) return;
  std::vector<vem::dem::Vec3> c(centres.begin() + static_cast<std::ptrdiff_t>(first), centres.begin() + static_cast<std::ptrdiff_t>(last));
  std::vector<double> r(radii.begin() + static_cast<std::ptrdiff_t>(first), radii.begin() + static_cast<std::ptrdiff_t>(last));
  const auto order = vem::dem::morton_order(c, box);
  vem::dem::apply_order(c, order);
  vem::dem::apply_order(r, order);
  std::copy(c.begin(), c.end(), centres.begin() + static_cast<std::ptrdiff_t>(first));
  std::copy(r.begin(), r.end(), radii.begin() + static_cast<std::ptrdiff_t>(first));
}

}  // namespace vem::protocol
