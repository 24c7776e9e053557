#pragma once
// FIRE, the fast inertial relaxation engine (Bitzek, Koskinen, Gumbsch, Gumbsch, Moseler 2006):
// an alternative to damped dynamics for relaxing a packing after each increase. Per step, with
// the forces F(n) at x(n) and the velocities v(n-1/2) (global sums over all particles):
//   P = F.v;  if P > 0 for more than n_delay steps: dt <- min(f_inc dt, dt_max), alpha <- f_alpha alpha
//             if P <= 0: v <- 0, dt <- max(f_dec dt, dt_min), alpha <- alpha_start
//   v <- (1 - alpha) v + alpha |v| F / |F|     (mixing: steer downhill)
//   v(n+1/2) = v + dt F / m,  x(n+1) = x(n) + dt v(n+1/2)   (semi-implicit Euler, as leapfrog)
// restart() (radii, masses or positions changed) resets dt to the rule's dt and alpha to alpha_start.
// Frictionless only: there is no rotation to steer.
#include <memory>

#include "stepper.hpp"

namespace vem::dem {

std::unique_ptr<Stepper> make_fire_stepper(const FireParams& params);

}  // namespace vem::dem
