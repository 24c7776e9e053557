#pragma once
// The step pipeline, in one place:
//   1. rebuild the neighbour list when stale (two particles moved + grew >= skin), carrying shear springs over;
//   2. contact forces F(n) at x(n) (force_kernel.hpp);
//   3. leapfrog update to v(n+1/2), x(n+1) (integrator.hpp), kinetic energy at n;
//   4. blow-up check: kinetic energy finite and below its bound.
//
// The Stepper interface is the type-erasure boundary: a scene picks one registered combination of
// shear policy x damping policy once, and inside the loop everything is static dispatch.
// FIRE (fire.hpp) is the other relaxation scheme: a minimiser, not a damping of the dynamics.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "damping.hpp"
#include "errors.hpp"
#include "step_context.hpp"

namespace vem::dem {

enum class DampingKind { none, local, viscous, fire };
std::string to_string(DampingKind kind);

// FIRE's parameters (Bitzek et al., PRL 97, 170201, 2006; their recommended values), with the
// time step bounded by dt_max times the engine's rule (inertia.hpp) instead of their 10 dt_MD:
// the rule's dt is already near the stability limit of a dense packing, not an MD accuracy dt.
struct FireParams {
  int n_delay = 5;            // steps with F.v > 0 before dt may grow
  double f_inc = 1.1;         // dt growth factor
  double f_dec = 0.5;         // dt cut on F.v <= 0
  double alpha_start = 0.1;   // velocity mixing after a restart
  double f_alpha = 0.99;      // mixing decay
  double dt_max = 2.0;        // in units of the rule's dt
  double dt_min = 0.02;       // in units of the rule's dt
};

struct DampingSpec {
  DampingKind kind = DampingKind::local;
  double coefficient = 0.7;  // local: d; viscous: zeta (dimensionless); unused by fire
  double t0 = 1.0;           // s, time unit of the viscous rate 2 zeta / t0
  FireParams fire;
};

// One shear spring carried across a checkpoint: the force on i from its contact with j.
struct SpringRecord {
  std::uint32_t i, j;
  Vec3 force;
};

// The fixed-step steppers check the kinetic energy against the blow-up bound at every
// kEnergyEvery-th step of an advance() and at its last (FIRE, which needs it every step, at every
// step); a blow-up grows without bound, so it is caught at most kEnergyEvery - 1 steps after it
// passes the bound.
inline constexpr std::uint64_t kEnergyEvery = 64;

class Stepper {
 public:
  virtual ~Stepper() = default;
  // Runs `steps` steps; returns the kinetic energy of the last one (J). `done` counts the steps
  // completed, also when a blow-up is thrown (the step whose check caught it counts: its state is
  // in place).
  virtual double advance(StepContext& ctx, std::uint64_t steps, double max_kinetic_energy,
                         std::uint64_t& done) = 0;
  virtual std::string name() const = 0;
  virtual std::size_t tangential_state_size() const = 0;  // springs allocated (0 when frictionless)
  // Heap held between steps (bytes): springs, the half list's pair scales, reduction scratch.
  virtual std::size_t memory_bytes() const = 0;
  virtual std::vector<SpringRecord> export_springs(const NeighborList&) const { return {}; }
  virtual void import_springs(const NeighborList&, const std::vector<SpringRecord>&) {}
  // Forces the next step to rebuild the neighbour list (radii or particles changed).
  void invalidate_neighbors() { stale_ = true; }
  bool neighbors_stale() const { return stale_; }
  // The configuration changed (radii, masses, positions): a minimiser starts its search anew.
  virtual void restart() {}
  // Simulated time of the last advance() (s), also when it threw: steps x dt for a fixed step,
  // the sum of FIRE's adaptive steps for FIRE.
  double elapsed() const { return elapsed_; }

 protected:
  bool stale_ = true;
  double elapsed_ = 0.0;
};

std::unique_ptr<Stepper> make_stepper(bool frictional, const DampingSpec& damping);

// f(policy) for the update's damping policy the spec names: NoDamping, LocalDamping{d} or
// ViscousDamping{2 zeta / t0}, returned as R. The one place a spec becomes a policy (the stepper
// and vem bench's timing of the update). FIRE is no policy of the update: it throws, as do
// unknown kinds.
template <class R, class F>
R with_damping_policy(const DampingSpec& d, F&& f) {
  switch (d.kind) {
    case DampingKind::none: return f(NoDamping{});
    case DampingKind::local: return f(LocalDamping{d.coefficient});
    case DampingKind::viscous: return f(ViscousDamping{2.0 * d.coefficient / d.t0});
    case DampingKind::fire: break;
  }
  throw EngineError("with_damping_policy: damping must be none, local or viscous (got " + to_string(d.kind) + ")");
}

}  // namespace vem::dem
