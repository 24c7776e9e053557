#include "relaxation.hpp"

#include <algorithm>
#include <cmath>

namespace vem::protocol {

namespace {
std::uint64_t steps_for(double length_t0, double t0, double dt) {
  return static_cast<std::uint64_t>(std::ceil(length_t0 * t0 / dt - 1e-9));
}
}  // namespace

RelaxationOutcome relax(vem::dem::System& system, const RelaxationSpec& spec, double t0, double r_s,
                        double k_ns) {
  RelaxationOutcome out;
  const double dt = system.dt();
  const std::uint64_t min_steps = steps_for(spec.min_length, t0, dt);
  if (spec.mode == RelaxationSpec::Mode::fixed) {
    out.steps = steps_for(spec.length, t0, dt);
    system.advance(out.steps);
    out.stop = "fixed";
  } else {
    const std::uint64_t chunk = std::max<std::uint64_t>(1, steps_for(spec.check_every, t0, dt));
    const std::uint64_t cap = std::max<std::uint64_t>(1, steps_for(spec.cap, t0, dt));
    // "quiet": the mean strain plus kinetic energy per particle is below the elastic energy of one
    // contact at tol_delta (a gas that cold has collision overlaps of order tol_delta r_S).
    const double quiet = quiet_energy(system, spec, r_s, k_ns);
    for (;;) {
      if (out.steps >= min_steps) {
        const auto m = vem::dem::relaxation_metrics(system);
        if (m.max_overlap <= spec.tol_delta * r_s) {
          out.stop = "unstressed";
          break;
        }
        if (m.contacts > 0 && m.unbalanced_force_ratio < spec.tol_F) {
          out.stop = "balanced";
          break;
        }
        if (m.strain_energy + system.kinetic_energy() <= quiet) {
          out.stop = "quiet";
          break;
        }
      }
      if (out.steps >= cap) {
        out.cap_hit = true;
        out.stop = "cap";
        break;
      }
      const std::uint64_t n = std::min(chunk, cap - out.steps);
      system.advance(n);
      out.steps += n;
    }
  }
  out.summary = vem::dem::summarize_contacts(system);
  out.t0_spent = static_cast<double>(out.steps) * dt / t0;
  return out;
}

double quiet_energy(const vem::dem::System& system, const RelaxationSpec& spec, double r_s, double k_ns) {
  return static_cast<double>(system.state().size()) * 0.5 * k_ns * (spec.tol_delta * r_s) * (spec.tol_delta * r_s);
}

}  // namespace vem::protocol
