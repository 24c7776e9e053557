#pragma once
// Scaling above the inflection, Eq. 13 of Schenker et al. 2009 (Sect. 3.3, Fig. 5):
//   CN - CN_i = C (Phi_T - Phi_T,i)^beta,   Phi_T = Phi_S (1 + q^3 n) (Eq. 1),
// with CN_i and Phi_T,i fixed from the inflection (not fitted). Published: beta_n 0.39 +- 0.04,
// beta_Phi 0.35 +- 0.03, all 0.37 +- 0.04, R^2 > 0.999.
//
// Fit: nonlinear least squares of (C, beta) on the pooled mean curve (all seeds, linear scale of
// CN - CN_i; gsl_multifit_nlinear, started from the log-log regression of the points with
// CN > CN_i). Fit range (stated in the result): q_start <= q <= q_end and Phi_T > Phi_T,i;
// defaults: every sample above the inflection (q > q_i, the paper's "above the inflection") up to
// the end of the curves. Uncertainty of beta: bootstrap over seeds (CN_i, Phi_T,i held fixed);
// sensitivity: beta refitted with Phi_T,i - err and Phi_T,i + err (same q range, CN_i fixed).
#include <cstddef>
#include <string>
#include <vector>

#include "bootstrap.hpp"
#include "curve.hpp"

namespace vem::analysis {

struct InflectionPoint {
  double q_i = nan, cn_i = nan;
  double phi_t_i = nan, phi_t_i_err = 0.0;  // Phi_T,i and its uncertainty (e.g. its bootstrap se)
};

struct BetaOptions {
  double q_start = nan;  // first q of the fit range; NaN: q_i (every sample above it)
  double q_end = nan;    // last q; NaN: the end of the curves
  BootstrapOptions bootstrap;
};

struct BetaResult {
  bool ok = false;
  std::string message;
  Estimate beta;               // bootstrap over seeds
  double beta_fit_se = nan;    // from the one fit's covariance (ignores the points' correlation)
  double prefactor = nan, prefactor_se = nan;  // C
  double r2 = nan;             // linear scale, CN - CN_i of the pooled mean curve
  double r2_log = nan;         // log-log (points with CN > CN_i), same parameters
  std::string range_rule;      // the fit range in words
  double q_start = nan, q_end = nan;        // range actually used (pooled grid points)
  double phi_start = nan, phi_end = nan;    // same in Phi_T
  std::size_t points = 0;                   // pooled grid points in the fit
  double beta_minus = nan, beta_plus = nan; // beta with Phi_T,i - err and Phi_T,i + err
  std::size_t failed_resamples = 0;
};

BetaResult fit_beta(const std::vector<Curve>& seeds, double phi_s, double n,
                    const InflectionPoint& inflection, const BetaOptions& opt = {});

}  // namespace vem::analysis
