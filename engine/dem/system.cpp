#include "system.hpp"

#include <algorithm>
#include <sstream>

#include "errors.hpp"
#include "parallel.hpp"
#include "subnormals.hpp"

namespace vem::dem {

System::System(EngineConfig config, ParticleState initial)
    : config_(std::move(config)), pairs_(config_.species), state_(std::move(initial)),
      // Frictional rows keep their own springs (full list); frictionless pairs are evaluated once.
      neighbors_(config_.skin, pairs_.frictional() ? ListKind::full : ListKind::half) {
  const std::size_t n = state_.position.size();
  if (state_.radius.size() != n || state_.species.size() != n)
    throw EngineError("System: position, radius and species arrays differ in length");
  if (config_.species.size() > 255) throw EngineError("System: at most 255 species");
  for (auto s : state_.species)
    if (s >= config_.species.size()) throw EngineError("System: particle species id out of range");
  if (!(config_.skin >= 0.0)) throw EngineError("System: skin must be >= 0");
  const bool rotation = pairs_.frictional();
  std::vector<Vec3> velocity = std::move(state_.velocity);
  std::vector<Vec3> omega = std::move(state_.angular_velocity);
  state_.resize(n, rotation);
  if (velocity.size() == n) state_.velocity = std::move(velocity);
  if (rotation && omega.size() == n) state_.angular_velocity = std::move(omega);
  for (auto& p : state_.position) p = config_.box.wrap_any(p);
  stepper_ = make_stepper(rotation, config_.damping);
  refresh_derived();
}

double System::max_radius() const {
  double r = 0.0;
  for (double x : state_.radius) r = std::max(r, x);
  return r;
}

std::size_t System::memory_bytes() const {
  const auto& s = state_;
  return (s.position.capacity() + s.velocity.capacity() + s.force.capacity() + s.angular_velocity.capacity() +
          s.torque.capacity()) * sizeof(Vec3) +
         (s.radius.capacity() + s.inv_mass.capacity() + s.inv_inertia.capacity()) * sizeof(double) +
         s.species.capacity() + neighbors_.memory_bytes() + stepper_->memory_bytes();
}

void System::refresh_derived() {
  config_.box.check_minimum_image(max_radius(), config_.skin);
  assign_masses(state_, config_.species, config_.inertia);
  dt_ = critical_time_step(state_, pairs_, config_.time_step);
  stepper_->invalidate_neighbors();
  stepper_->restart();
}

void System::set_species_radius(std::uint8_t species, double radius) {
  if (species >= config_.species.size()) throw EngineError("set_species_radius: unknown species");
  if (!(radius > 0.0)) throw EngineError("set_species_radius: radius must be > 0");
  double r_max = radius;
  for (std::size_t i = 0; i < state_.size(); ++i)
    if (state_.species[i] != species) r_max = std::max(r_max, state_.radius[i]);
  config_.box.check_minimum_image(r_max, config_.skin);  // throws before anything changes
  for (std::size_t i = 0; i < state_.size(); ++i)
    if (state_.species[i] == species) state_.radius[i] = radius;
  refresh_derived();
}

void System::state_changed() {
  for (auto& p : state_.position) p = config_.box.wrap_any(p);
  refresh_derived();
}

void System::advance(std::uint64_t steps) {
  if (steps == 0) return;
  StepContext ctx{state_, config_.box, pairs_, neighbors_, dt_};
  // Below kParallelMin particles every kernel runs on the calling thread (parallel.hpp).
  const FlushSubnormals flush(state_.size() >= static_cast<std::size_t>(kParallelMin));
  std::uint64_t done = 0;
  try {
    kinetic_energy_ = stepper_->advance(ctx, steps, config_.max_kinetic_energy, done);
  } catch (...) {
    // The clock stays with the state: the steps taken, including the one that blew up, count.
    steps_ += done;
    time_ += stepper_->elapsed();
    throw;
  }
  steps_ += steps;
  time_ += stepper_->elapsed();
}

void System::restore_clock(double time, std::uint64_t steps, double kinetic_energy) {
  time_ = time;
  steps_ = steps;
  kinetic_energy_ = kinetic_energy;
}

}  // namespace vem::dem
