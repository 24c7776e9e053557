#include "fire.hpp"

#include <algorithm>
#include <cmath>

#include "errors.hpp"
#include "force_kernel.hpp"
#include "integrator.hpp"
#include "parallel.hpp"
#include "rebuild_schedule.hpp"

namespace vem::dem {

namespace {

// Global sums of one pass: F.v, |v|^2 (mass-free, as Bitzek et al.) and |F|^2.
struct Powers {
  double fv = 0.0, vv = 0.0, ff = 0.0;
  Powers& operator+=(const Powers& o) {
    fv += o.fv;
    vv += o.vv;
    ff += o.ff;
    return *this;
  }
};

class FireStepper final : public Stepper {
 public:
  explicit FireStepper(const FireParams& p) : p_(p) {
    if (!(p.n_delay >= 0 && p.f_inc >= 1.0 && p.f_dec > 0.0 && p.f_dec < 1.0 && p.alpha_start >= 0.0 &&
          p.alpha_start < 1.0 && p.f_alpha > 0.0 && p.f_alpha <= 1.0 && p.dt_min > 0.0 && p.dt_min <= 1.0 &&
          p.dt_max >= 1.0))
      throw EngineError("FIRE parameters out of range (need n_delay >= 0, f_inc >= 1, 0 < f_dec < 1, "
                        "0 <= alpha_start < 1, 0 < f_alpha <= 1, 0 < dt_min <= 1 <= dt_max)");
    restart();
  }

  void restart() override {
    dt_scale_ = 1.0;
    alpha_ = p_.alpha_start;
    positive_ = 0;
  }

  double advance(StepContext& ctx, std::uint64_t steps, double max_kinetic_energy,
                 std::uint64_t& done) override {
    ParticleState& s = ctx.state;
    double ke = 0.0;
    done = 0;
    elapsed_ = 0.0;
    bool due = schedule_.start(ctx) || stale_;  // rebuild_schedule.hpp: the list's rule, bounded
    for (std::uint64_t n = 0; n < steps; ++n, ++done) {
      if (due) {
        ctx.neighbors.build(s, ctx.box);
        schedule_.rebuilt(ctx);
        stale_ = false;
      }
      compute_forces(ctx, NoShear{});
      const Powers pw = blocked_reduce(s.size(), Powers{}, powers_, [&](std::size_t b, std::size_t e) {
        Powers acc;
        for (std::size_t i = b; i < e; ++i) {
          acc.fv += dot(s.force[i], s.velocity[i]);
          acc.vv += dot(s.velocity[i], s.velocity[i]);
          acc.ff += dot(s.force[i], s.force[i]);
        }
        return acc;
      });
      bool stop = false;
      if (pw.fv > 0.0) {
        if (++positive_ > p_.n_delay) {
          dt_scale_ = std::min(dt_scale_ * p_.f_inc, p_.dt_max);
          alpha_ *= p_.f_alpha;
        }
      } else {
        stop = true;
        positive_ = 0;
        dt_scale_ = std::max(dt_scale_ * p_.f_dec, p_.dt_min);
        alpha_ = p_.alpha_start;
      }
      const double dt = dt_scale_ * ctx.dt;
      const double keep = stop ? 0.0 : 1.0 - alpha_;
      const double steer = stop || pw.ff == 0.0 ? 0.0 : alpha_ * std::sqrt(pw.vv / pw.ff);
      const StepSums sums = blocked_reduce(s.size(), StepSums{}, scratch_, [&](std::size_t b, std::size_t e) {
        double twice_ke = 0.0, speed_squared = 0.0;
        for (std::size_t i = b; i < e; ++i) {
          const Vec3 f = s.force[i];
          const Vec3 v = s.velocity[i] * keep + f * steer;
          const Vec3 vn = v + f * (dt * s.inv_mass[i]);
          const Vec3 mid = (v + vn) * 0.5;
          twice_ke += dot(mid, mid) / s.inv_mass[i];
          s.velocity[i] = vn;
          s.position[i] = ctx.box.wrap(s.position[i] + vn * dt);
          speed_squared = std::max(speed_squared, dot(vn, vn));
        }
        return StepSums{0.5 * twice_ke, speed_squared};
      });
      ke = sums.kinetic_energy;
      due = schedule_.after_step(ctx, sums.speed_squared, dt);
      elapsed_ += dt;
      if (!(ke <= max_kinetic_energy)) {  // also catches NaN
        ++done;
        throw_blow_up(ke, max_kinetic_energy);
      }
    }
    return ke;
  }

  std::string name() const override { return "frictionless+fire"; }
  std::size_t tangential_state_size() const override { return 0; }
  std::size_t memory_bytes() const override {
    return powers_.capacity() * sizeof(Powers) + scratch_.capacity() * sizeof(StepSums);
  }

 private:
  FireParams p_;
  double dt_scale_ = 1.0;  // dt / the rule's dt
  double alpha_ = 0.1;
  int positive_ = 0;
  std::vector<Powers> powers_;
  RebuildSchedule schedule_;
  std::vector<StepSums> scratch_;
};

}  // namespace

std::unique_ptr<Stepper> make_fire_stepper(const FireParams& params) {
  return std::make_unique<FireStepper>(params);
}

}  // namespace vem::dem
