#pragma once
// The curve-analysis library in one include (see docs/curve-analysis.md).
#include "beta.hpp"         // Eq. 13: beta above the inflection
#include "bootstrap.hpp"    // resampling of whole seeds, Estimate summaries
#include "curve.hpp"        // Curve, Estimate, AnalysisError
#include "fits.hpp"         // linear, power, logarithmic, exponential fits with R^2
#include "inflection.hpp"   // q_i, CN_i, dCN/dq|_i with bootstrap uncertainties
#include "phi_t.hpp"        // Eq. 1: Phi_T
#include "segmented_fit.hpp"  // two regimes and their crossover (K_n^c)
