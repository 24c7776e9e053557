#pragma once
// What one time step reads and writes: views of the system's parts, handed to the kernels.
#include <cstdint>

#include "box.hpp"
#include "neighbor_list.hpp"
#include "particles.hpp"
#include "species.hpp"

namespace vem::dem {

struct StepContext {
  ParticleState& state;
  const PeriodicBox& box;
  const PairTable& pairs;
  NeighborList& neighbors;
  double dt;  // s
};

}  // namespace vem::dem
