#include "stepper.hpp"

#include <cmath>
#include <sstream>

#include "errors.hpp"
#include "fire.hpp"
#include "force_kernel.hpp"
#include "integrator.hpp"
#include "rebuild_schedule.hpp"
#include "shares_step.hpp"

namespace vem::dem {

std::string to_string(DampingKind kind) {
  switch (kind) {
    case DampingKind::none: return "none";
    case DampingKind::local: return "local";
    case DampingKind::viscous: return "viscous";
    case DampingKind::fire: return "fire";
  }
  return "?";
}

void throw_blow_up(double kinetic_energy, double bound) {
  std::ostringstream msg;
  msg << "numerical blow-up: kinetic energy " << kinetic_energy << " J "
      << (std::isfinite(kinetic_energy) ? "exceeds the bound " : "is not finite (bound ") << bound
      << (std::isfinite(kinetic_energy) ? " J" : " J)")
      << "; lower the time-step safety factor or check the stiffnesses";
  throw NumericalBlowUp(msg.str());
}

namespace {

// Shear springs of a frictional scene, one per neighbour-list entry, carried over rebuilds.
class SpringStore {
 public:
  std::vector<Vec3> springs;

  std::vector<SpringRecord> records(const NeighborList& list) const {
    std::vector<SpringRecord> out;
    for (std::size_t i = 0; i < list.particle_count(); ++i)
      for (std::uint32_t k = list.offsets()[i]; k < list.offsets()[i + 1]; ++k)
        if (dot(springs[k], springs[k]) > 0.0)
          out.push_back({static_cast<std::uint32_t>(i), list.indices()[k], springs[k]});
    return out;
  }

  // Sets the springs of `list` from records sorted by (i, j); pairs not found start at zero.
  void assign(const NeighborList& list, const std::vector<SpringRecord>& recs) {
    springs.assign(list.entries(), Vec3{});
    std::size_t r = 0;
    for (std::size_t i = 0; i < list.particle_count(); ++i) {
      while (r < recs.size() && recs[r].i < i) ++r;
      std::size_t row_end = r;
      while (row_end < recs.size() && recs[row_end].i == i) ++row_end;
      for (std::uint32_t k = list.offsets()[i]; k < list.offsets()[i + 1]; ++k)
        for (std::size_t q = r; q < row_end; ++q)
          if (recs[q].j == list.indices()[k]) springs[k] = recs[q].force;
      r = row_end;
    }
  }
};

template <class Shear, class Damping>
class StepperImpl final : public Stepper {
 public:
  explicit StepperImpl(Damping damping) : damping_(damping) {}

  double advance(StepContext& ctx, std::uint64_t steps, double max_kinetic_energy,
                 std::uint64_t& done) override {
    double ke = 0.0;
    done = 0;
    bool due = schedule_.start(ctx) || stale_;  // rebuild_schedule.hpp: the list's rule, bounded
    for (std::uint64_t n = 0; n < steps; ++n, ++done) {
      if (due) {
        rebuild(ctx);
        schedule_.rebuilt(ctx);
      }
      // The kinetic energy at the last step (what the caller reads) and at every kEnergyEvery-th
      // of the call: the blow-up check. It feeds nothing back, so the trajectory is the same.
      const bool energy = n + 1 == steps || (n + 1) % kEnergyEvery == 0;
      StepSums sums;
      if (!Shear::kHasState && !energy && shares_step_applies(ctx)) {
        sums = forces_and_update_in_shares(ctx, damping_, scratch_);  // one region: shares_step.hpp
      } else {
        if constexpr (Shear::kHasState) compute_forces(ctx, Shear{}, store_.springs);
        else compute_forces(ctx, Shear{});
        sums = energy ? integrate<true>(ctx, damping_, scratch_) : integrate<false>(ctx, damping_, scratch_);
      }
      due = schedule_.after_step(ctx, sums.speed_squared, ctx.dt);
      if (!energy) continue;
      ke = sums.kinetic_energy;
      if (!(ke <= max_kinetic_energy)) {  // also catches NaN
        ++done;
        elapsed_ = static_cast<double>(done) * ctx.dt;
        throw_blow_up(ke, max_kinetic_energy);
      }
    }
    elapsed_ = static_cast<double>(steps) * ctx.dt;  // a fixed step: no sum in the loop
    return ke;
  }

  std::string name() const override {
    return std::string(Shear::kHasState ? "frictional" : "frictionless") + "+" + Damping::kName;
  }
  std::size_t tangential_state_size() const override { return store_.springs.size(); }
  std::size_t memory_bytes() const override {
    return store_.springs.capacity() * sizeof(Vec3) + scratch_.capacity() * sizeof(StepSums) +
           pending_.capacity() * sizeof(SpringRecord);
  }

  std::vector<SpringRecord> export_springs(const NeighborList& list) const override {
    if constexpr (Shear::kHasState) return store_.records(list);
    return {};
  }
  void import_springs(const NeighborList& list, const std::vector<SpringRecord>& recs) override {
    if constexpr (Shear::kHasState) {
      pending_ = recs;
      have_pending_ = true;
      (void)list;
    }
  }

 private:
  void rebuild(StepContext& ctx) {
    if constexpr (Shear::kHasState) {
      std::vector<SpringRecord> carried =
          have_pending_ ? std::move(pending_) : store_.records(ctx.neighbors);
      have_pending_ = false;
      ctx.neighbors.build(ctx.state, ctx.box);
      store_.assign(ctx.neighbors, carried);
    } else {
      ctx.neighbors.build(ctx.state, ctx.box);
    }
    stale_ = false;
  }

  Damping damping_;
  RebuildSchedule schedule_;
  SpringStore store_;
  std::vector<SpringRecord> pending_;
  bool have_pending_ = false;
  std::vector<StepSums> scratch_;
};

template <class Shear>
std::unique_ptr<Stepper> with_damping(const DampingSpec& d) {
  return with_damping_policy<std::unique_ptr<Stepper>>(d, [](auto policy) -> std::unique_ptr<Stepper> {
    return std::make_unique<StepperImpl<Shear, decltype(policy)>>(policy);
  });
}

}  // namespace

std::unique_ptr<Stepper> make_stepper(bool frictional, const DampingSpec& damping) {
  if (damping.kind == DampingKind::viscous && !(damping.t0 > 0.0))
    throw EngineError("viscous damping needs t0 > 0");
  if (damping.kind == DampingKind::fire) {
    if (frictional) throw EngineError("FIRE relaxes frictionless scenes only (mu = 0 for every species)");
    return make_fire_stepper(damping.fire);
  }
  return frictional ? with_damping<IncrementalShear>(damping) : with_damping<NoShear>(damping);
}

}  // namespace vem::dem
