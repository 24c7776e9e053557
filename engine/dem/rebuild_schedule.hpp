#pragma once
// When to rebuild the neighbour list: NeighborList::needs_rebuild's rule (two particles together
// moved plus grew by the skin since the build), without measuring the displacements at every step.
//
// Measuring streams the reference (the list's packed float copy) and takes a square root per
// particle (it held a third of the update's time). Between measurements the rule is bounded
// instead: each w_i = |x_i - x0_i| + (r_i - R_a) grows by at most max_i |v_i| dt a step (radii
// change only between advances), so the sum of the two largest stays under `pair_`, the sum
// measured last plus twice the sum of max_i |v_i| dt over the steps since (with slack for
// rounding). While that bound stays below the skin so does the rule's measure; once it does not,
// the displacements are measured and the rule decides. The rebuilds therefore fall on the very
// steps a measurement at every step gives them: same bits.
#include <algorithm>
#include <cmath>

#include "neighbor_list.hpp"
#include "step_context.hpp"

namespace vem::dem {

class RebuildSchedule {
 public:
  // At the start of an advance (the state may have been edited since): measures. True when due.
  bool start(const StepContext& ctx) {
    limit_ = ctx.neighbors.skin();
    const Vec3& l = ctx.box.edges();
    absolute_ = std::ldexp(std::max({l.x, l.y, l.z}), -48);
    return measure(ctx);
  }
  // After a build: x0 is x rounded to float (within the list's margin of it), and no radius
  // exceeds its species' largest.
  void rebuilt(const StepContext& ctx) { pair_ = 2 * ctx.neighbors.margin(); }
  // After a step that moved every particle by v dt with max_i |v_i|^2 = speed_squared (m^2/s^2),
  // dt in s. True when the list is due for a rebuild before the next step.
  bool after_step(const StepContext& ctx, double speed_squared, double dt) {
    pair_ += 2 * (std::sqrt(speed_squared) * dt * (1 + kRelative) + absolute_);
    if (pair_ < limit_ * (1 - kRelative)) return false;
    return measure(ctx);  // also when NaN
  }

 private:
  // Relative slack for the rounding of |v| dt and of the measured norms; `absolute_` for the
  // rounding of x + v dt (half an ulp of a coordinate per step; here 16 ulps of the longest edge).
  static constexpr double kRelative = 1e-9;

  bool measure(const StepContext& ctx) {
    const NeighborList::Displacement at = ctx.neighbors.displacement(ctx.state, ctx.box);
    pair_ = at.pair + 2 * kRelative * (at.moved + std::abs(at.grown));
    return at.pair >= limit_;
  }

  double limit_ = 0.0;     // m, the skin
  double absolute_ = 0.0;  // m per step
  double pair_ = 0.0;      // m, bound on the sum of the two largest w_i
};

}  // namespace vem::dem
