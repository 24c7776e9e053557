#pragma once
// Random placement without overlap (PFC's `generate`): each particle is drawn uniformly in the
// box and redrawn while it overlaps one already placed, up to a bounded number of tries.
#include <cstdint>
#include <vector>

#include "dem/box.hpp"
#include "dem/rng.hpp"

namespace vem::protocol {

struct PlacementRequest {
  std::int64_t count = 0;
  double radius = 0.0;  // m
  int tries = 10000;    // per particle
};

// Appends `request.count` centres to `centres` (whose radii are in `radii`, also appended),
// avoiding every sphere already listed. Throws InputError when a particle finds no free spot.
void place_without_overlap(const vem::dem::PeriodicBox& box, vem::dem::Random& rng,
                           const PlacementRequest& request, std::vector<vem::dem::Vec3>& centres,
                           std::vector<double>& radii, const char* what);

// Relabels particles [first, last) of centres/radii along a Morton curve of the box (the same
// positions, listed so that neighbours are close in memory). The protocol orders each species on
// its own right after placing it; every code that reproduces its placement must do the same.
void order_spatially(const vem::dem::PeriodicBox& box, std::vector<vem::dem::Vec3>& centres,
                     std::vector<double>& radii, std::size_t first, std::size_t last);

}  // namespace vem::protocol
