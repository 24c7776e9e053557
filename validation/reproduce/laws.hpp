#pragma once
// The published laws CI guards, each with its numeric bound (stated here and in
// docs/reproduce-paper.md). A law check is a statistical statement about our own runs; it fails
// when the law no longer holds, not when a value misses the paper's number.
//
//   three stages (Fig. 1), on the seeds of one case:
//     - stage I: |slope of a straight-line fit over q <= q_i / 2| < max slope / 5;
//     - stage II: CN rises by >= 2 within 0.15 in q n^(1/3) (mean over the seeds of each seed's
//       largest rise);
//     - stage III: CN at the end of the curve above CN at the inflection.
//   n sweep (Fig. 2, Eq. 7):
//     - q_i ~ n^b with |b + 1/3| <= 3 se_b + 0.02 (se_b from the power-law fit over the cases:
//       the measured scatter; 0.02 keeps a near-perfect fit of few points from demanding the
//       impossible);
//     - every case's Phi_T,i within [0.55, 0.66].
#include <vector>

#include "analysis.hpp"
#include "figure.hpp"

namespace vem::reproduce {

inline constexpr double kStageISlopeFraction = 0.2;
inline constexpr double kMinRise = 2.0;
inline constexpr double kRiseWindow = 0.15;  // in q n^(1/3)
inline constexpr double kExponentSigma = 3.0;
inline constexpr double kExponentFloor = 0.02;
inline constexpr double kPhiTiLow = 0.55, kPhiTiHigh = 0.66;

std::vector<LawCheck> three_stage_laws(const std::vector<vem::analysis::Curve>& seeds, double n, double q_i,
                                       double max_slope);
std::vector<LawCheck> n_sweep_laws(const std::vector<double>& n, const std::vector<double>& q_i,
                                   const std::vector<double>& phi_t_i);

}  // namespace vem::reproduce
