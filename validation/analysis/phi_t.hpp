#pragma once
// Total volume fraction, Eq. 1 of Schenker et al. 2009: Phi_T = Phi_S (1 + q^3 n), n = N_V / N_S.
#include "curve.hpp"

namespace vem::analysis {

double phi_t(double phi_s, double q, double n);

// Phi_T,i from an inflection estimate q_i (Eq. 1 is increasing in q for q > 0): value and
// intervals are q_i's mapped through Eq. 1 (so their coverage is q_i's), se by the delta method
// dPhi_T/dq = 3 Phi_S n q^2, boot_mean left NaN.
Estimate phi_t(double phi_s, const Estimate& q_i, double n);

}  // namespace vem::analysis
