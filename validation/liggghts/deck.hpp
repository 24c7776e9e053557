#pragma once
// Scene -> LIGGGHTS 3.8.0 translation: an input deck, a data file and a per-stage schedule that
// make LIGGGHTS run the same VEM protocol as `vem run` with the same physics (docs/liggghts.md).
//
// Mapping (SI units both sides, atom_style granular, boundary p p p, type = species + 1):
//   contact      pair_style gran model hooke/stiffness tangential no_history; per type pair the
//                already combined series stiffnesses k_n,ab and k_t,ab (vem::dem::PairTable),
//                gamman = gammat = 0, coefficientFriction = 0 (frictionless scenes only)
//   masses       LIGGGHTS sets m = rho 4/3 pi r^3; every stage resets `set type T diameter D`
//                and then `set type T density X` with X = m_T / (4/3 pi r_T^3), m_T from the
//                engine's own inertia rule (vem::dem::assign_masses), so both codes use the same
//                masses (floor or density scaling included)
//   time step    vem::dem::critical_time_step with those masses, recomputed per stage
//   viscous      fix viscous 1.0 scale T (2 zeta m_T / t0), reissued per stage
//   local        Cundall's local damping emulated exactly: fix addforce with atom-style variables
//                -d |f_x| v_x / (|v_x| + 1e-30), the same for y, z (post_force, half-step velocity)
//   relaxation   `fixed` only: ceil(length t0 / dt) steps per stage (the engine's count)
//   growth/cycle a loop over stages in the input script; the radii change between runs (a
//                growing particle inside one run would lose contacts: the cut-off is fixed at set-up)
//   record       after growth and after every expansion cycle: write_dump of the structural
//                positions (id x y z, 17 digits) to rows/row_<cycle>.dump
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem/species.hpp"
#include "dem/stepper.hpp"
#include "dem/system.hpp"
#include "scene.hpp"
#include "snapshot_io.hpp"

namespace vem::liggghts {

// A scene the translation cannot honour, or a LIGGGHTS run that failed (see runner.hpp).
struct TranslationError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One LIGGGHTS `run` between two radius changes.
struct Stage {
  bool growth = false;   // growth step (true) or expansion cycle (false)
  int index = 0;         // growth step k = 1..m, or expansion cycle c = 1..C
  double radius[2]{};    // m, per species (S, V)
  double mass[2]{};      // kg, per species, the engine's inertia rule
  double density[2]{};   // kg/m^3 that gives LIGGGHTS `mass` at `radius`
  double gamma[2]{};     // N s/m, fix viscous per type (viscous damping only)
  double dt = 0.0;       // s
  std::uint64_t steps = 0;
};

// The damping the LIGGGHTS deck applies.
struct DampingMap {
  vem::dem::DampingKind kind = vem::dem::DampingKind::none;
  double coefficient = 0.0;  // local: d; viscous: zeta
  double t0 = 1.0;           // s, viscous rate 2 zeta / t0
};

// Everything needed to write a deck.
struct Deck {
  vem::protocol::Scene scene;
  vem::protocol::Snapshot start;  // the engine's placement (same seed, same code)
  std::vector<Stage> growth;      // growth steps (may be empty: then row 0 is the placement)
  std::vector<Stage> expansion;   // expansion cycles
  vem::dem::PairTable pairs;
  DampingMap damping;
  double skin = 0.0;              // m
  std::uint64_t total_steps() const;
};

// The engine configuration of a scene is vem::protocol::engine_config (engine/vem/scene.hpp),
// the one `vem run` uses.

// The scene's placement: N_S structural spheres at r_S/(m+1) (and the voids at r_V0 when they are
// inserted at the start), drawn with the engine's generator and placement code from `seed`.
vem::protocol::Snapshot initial_placement(const vem::protocol::Scene& scene);

// Masses (the engine's rule) and the time step for the given species radii.
void stage_inertia(const vem::protocol::Scene& scene, Stage& stage);

// Builds the schedule. Throws TranslationError for what LIGGGHTS cannot run the same way:
// adaptive relaxation (the stop rule is the engine's), friction, voids inserted after growth.
// `max_cycles` limits the expansion (default: up to q_max, the engine's rule; the energy stop rule
// is the engine's and is applied by comparing on the common range of q).
Deck make_deck(const vem::protocol::Scene& scene, int max_cycles = -1);

// Writes in.vem, start.data, schedule/*.txt and an empty rows/ folder into `dir` (created).
void write_deck(const Deck& deck, const std::string& dir);

// The input script alone (for inspection and tests).
std::string deck_input(const Deck& deck);

// Shared pieces of every deck (also the deterministic decks of deterministic.hpp):
// units, atom style, box from `data_file`, neighbour settings, the per-type-pair contact
// properties and the pair style. `newton_pair`: each pair with a ghost atom computed once and its
// reaction sent back (`newton on`, which LIGGGHTS runs with this no_history model), instead of on
// both sides (`newton off`, the cross-check's setting). The same forces and trajectories to
// round-off (SameState.NewtonOnGivesTheSameForcesAndTrajectories); `vem bench` times `on`
// (results/bench/newton: no clear difference in speed).
std::string deck_header(const std::string& data_file, const vem::dem::PairTable& pairs, double skin,
                        bool newton_pair = false);
// The damping fixes that do not change between stages (local damping emulation).
std::string deck_static_damping(const DampingMap& damping);
// fix viscous with per-type gamma (N s/m), reissued whenever masses change.
std::string deck_viscous(const double gamma[2]);

// Formats a double with 17 significant digits (round trip).
std::string g17(double x);

}  // namespace vem::liggghts
