#pragma once
// Exceptions the engine raises. EngineError and MinimumImageViolation are thrown before the state
// is changed, so the caller can still save it; NumericalBlowUp is thrown after the step that blew
// up (the state is then garbage; the protocol falls back on its last checkpoint).
#include <stdexcept>
#include <string>

namespace vem::dem {

// A scene or call the engine cannot honour (bad sizes, unknown species, ...).
struct EngineError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// r_i + r_j + skin >= l/2 for some pair: minimum image would miss or double-count contacts.
struct MinimumImageViolation : EngineError {
  using EngineError::EngineError;
};

// A position, velocity or energy became NaN/Inf, or the kinetic energy passed its bound.
struct NumericalBlowUp : EngineError {
  using EngineError::EngineError;
};

// Throws NumericalBlowUp with the message every stepper gives (stepper.cpp).
[[noreturn]] void throw_blow_up(double kinetic_energy, double bound);

}  // namespace vem::dem
