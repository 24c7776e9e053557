#pragma once
// The deterministic level of the cross-check: from one identical state (the same data file read
// by both codes) the per-particle forces and short trajectories of the engine and LIGGGHTS agree
// to round-off. This is what catches a wrong mapping of units, stiffness, mass or damping.
//
// Integrators. LIGGGHTS integrates velocity Verlet:
//   v(n+1/2) = v(n) + dt/2 F(n)/m,  x(n+1) = x(n) + dt v(n+1/2),  forces, post_force fixes,
//   v(n+1) = v(n+1/2) + dt/2 F(n+1)/m,
// where F(n+1) includes fix viscous / the local-damping fix addforce, which read v(n+1/2). Eliminating
// the full-step velocity gives v(n+3/2) = v(n+1/2) + dt/m F(n+1)[v(n+1/2)]: the engine's leapfrog
// with damping evaluated at the previous half step. The two produce the same positions in exact
// arithmetic once the engine starts from the half-step velocity u = v(-1/2) that satisfies
//   u + dt A(F(0), u) = v(0) + dt/2 A(F(0), v(0))        (A: the engine's damped acceleration)
// per component (leapfrog_start_velocity); LIGGGHTS starts from v(0) of the data file.
//
// Forces. The LIGGGHTS force of a 0-step run (dump at set-up, after the post_force fixes) against
// the engine's: contact force F(0) and, with damping, the total m (v' - v)/dt of one engine step
// from v = v(0). Relative error per particle: |F_engine - F_liggghts| / s_i with
// s_i = sum_j |f_ij| + |F_damp,i| (the size of what was summed: a net force near zero has no
// relative precision of its own).
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dem/stepper.hpp"
#include "dem/system.hpp"
#include "scene.hpp"
#include "snapshot_io.hpp"

namespace vem::liggghts {

// A test state: positions, radii, species, velocities v(0) (m/s).
struct SameStateCase {
  std::string name;  // "SS", "SV", "VV", "all"
  vem::protocol::Snapshot state;
};

// Contacts per species pair of a state (SS, SV, VV), brute force.
std::array<std::size_t, 3> contacts_per_pair(const vem::protocol::Snapshot& state);

// From a packing (e.g. a VEM snapshot) the four cases: structural only (SS contacts only), voids
// only (VV only, plus one isolated structural particle: LIGGGHTS needs type 1), a greedy subset in which no two particles of the same species overlap (SV only),
// and the whole state. Velocities are drawn uniformly in [-v_scale, v_scale] per component (seeded).
std::vector<SameStateCase> same_state_cases(const vem::protocol::Snapshot& packing, double v_scale,
                                            std::uint64_t seed);

struct SameStateResult {
  std::string name;
  vem::dem::DampingKind damping = vem::dem::DampingKind::none;
  std::size_t particles = 0;
  std::array<std::size_t, 3> contacts{};  // SS, SV, VV
  double dt = 0.0;                        // s
  // Forces at the start (step 0): max_i |dF_i| / s_i, and the worst plain |dF_i| / |F_i| over
  // particles whose net force is at least 1e-3 s_i.
  double force_rel = 0.0;
  double force_rel_net = 0.0;
  // Trajectories: max over steps 1..N and particles of |x_engine - x_liggghts| / r_S.
  int steps = 0;
  double trajectory_rel = 0.0;
  double trajectory_rel_final = 0.0;  // at step N only
  double max_displacement = 0.0;      // max |x(N) - x(0)| / r_S (the trajectories did move)
  double liggghts_wall = 0.0;         // s
};

// The engine's starting half-step velocity u for LIGGGHTS' v(0) (see above), per particle.
// `contact_force` is F(0); returns u for every particle.
std::vector<vem::dem::Vec3> leapfrog_start_velocity(const std::vector<vem::dem::Vec3>& v0,
                                                    const std::vector<vem::dem::Vec3>& contact_force,
                                                    const std::vector<double>& inv_mass, double dt,
                                                    const vem::dem::DampingSpec& damping);

// Runs both codes from `c.state` with the scene's contact law, inertia rule and time-step rule and
// the given damping; the deck, data file, dumps and log are kept in `dir`.
// `tamper` (tests only) may rewrite the deck folder (in.same_state, state.data) before LIGGGHTS runs,
// to show that a wrong mapping is caught.
SameStateResult compare_same_state(const vem::protocol::Scene& scene, const SameStateCase& c,
                                   const vem::dem::DampingSpec& damping, int steps, const std::string& dir,
                                   int ranks = 1,
                                   const std::function<void(const std::string& dir)>& tamper = {});

// The data file both codes read: per-atom density m_i / (4/3 pi r_i^3) so that LIGGGHTS' masses
// are the engine's (inertia rule included), positions and velocities with 17 digits.
void write_same_state_data(const std::string& path, const vem::dem::System& system,
                           const std::vector<vem::dem::Vec3>& velocity, const std::string& comment);

}  // namespace vem::liggghts
