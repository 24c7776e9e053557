#pragma once
// A DEM system: the particles, their species, the periodic box, the neighbour list and the
// stepper composed for this scene. It knows nothing of VEM: the protocol drives it between steps
// (set radii, advance, read observables).
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "box.hpp"
#include "inertia.hpp"
#include "neighbor_list.hpp"
#include "particles.hpp"
#include "species.hpp"
#include "stepper.hpp"

namespace vem::dem {

struct EngineConfig {
  std::vector<Species> species;
  PeriodicBox box;
  double skin = 0.0;  // m, Verlet skin
  DampingSpec damping;
  InertiaRule inertia;
  TimeStepRule time_step;
  double max_kinetic_energy = std::numeric_limits<double>::infinity();  // J, blow-up bound
};

class System {
 public:
  // `initial` needs position, radius and species; velocities default to zero when empty.
  System(EngineConfig config, ParticleState initial);

  // Sets the radius of every particle of `species` (m): checks minimum image first (throws with
  // the state unchanged), then masses, time step, and a neighbour rebuild at the next step.
  void set_species_radius(std::uint8_t species, double radius);

  void advance(std::uint64_t steps);

  // Resets positions/velocities/radii after the caller edited them (tests, checkpoint restore).
  void state_changed();

  const ParticleState& state() const { return state_; }
  ParticleState& mutable_state() { return state_; }  // call state_changed() after editing
  const PeriodicBox& box() const { return config_.box; }
  const PairTable& pairs() const { return pairs_; }
  const NeighborList& neighbors() const { return neighbors_; }
  // True when the Verlet list holds every pair in contact at the current positions (so
  // observables may use it instead of building their own).
  bool neighbors_current() const {
    return !stepper_->neighbors_stale() && !neighbors_.needs_rebuild(state_, config_.box);
  }
  const EngineConfig& config() const { return config_; }
  const std::vector<Species>& species() const { return config_.species; }

  double dt() const { return dt_; }                      // s, the rule's (FIRE adapts around it)
  double time() const { return time_; }                 // s
  std::uint64_t step_count() const { return steps_; }
  double kinetic_energy() const { return kinetic_energy_; }  // J, at the last step
  void restore_clock(double time, std::uint64_t steps, double kinetic_energy);

  std::string kernel_name() const { return stepper_->name(); }
  bool frictional() const { return pairs_.frictional(); }
  std::size_t tangential_state_size() const { return stepper_->tangential_state_size(); }
  std::vector<SpringRecord> export_springs() const { return stepper_->export_springs(neighbors_); }
  void import_springs(const std::vector<SpringRecord>& s) { stepper_->import_springs(neighbors_, s); }

  double max_radius() const;
  // Heap held by the particle arrays, the neighbour list and the stepper's state (bytes).
  std::size_t memory_bytes() const;

 private:
  void refresh_derived();

  EngineConfig config_;
  PairTable pairs_;
  ParticleState state_;
  NeighborList neighbors_;
  std::unique_ptr<Stepper> stepper_;
  double dt_ = 0.0;
  double time_ = 0.0;
  std::uint64_t steps_ = 0;
  double kinetic_energy_ = 0.0;
};

}  // namespace vem::dem
