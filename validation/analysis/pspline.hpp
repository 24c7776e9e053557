#pragma once
// P-spline smoother of the pooled seeds (Eilers & Marx 1996, Statist. Sci. 11:89): cubic
// B-splines on uniform knots over the data range (GSL gsl_bspline), penalised least squares
//   min_a  sum_s m_s sum_r (y_{s,r} - f(q_{s,r}))^2 + lambda |D_d a|^2,   f = sum_j a_j B_j,
// D_d the d-th order difference matrix. The knots are many (one segment per grid spacing, at
// most max_segments) so that lambda alone sets the smoothness.
//
// Smoothing rule (lambda): leave-one-seed-out cross-validation (Rice & Silverman 1991,
// JRSS B 53:233), i.e. minimise sum_s m_s |y_s - f_{-s}(q_s)|^2 with f_{-s} fitted without seed
// s. Seeds are independent while points of one run are correlated, so this is the CV that
// the within-run correlation does not fool (ordinary CV/GCV treat correlated noise as signal
// and undersmooth). With fewer than three distinct seeds: GCV (Craven & Wahba 1979).
// lambda is reported relative: lambda = lambda_rel * tr(B^T W B) / tr(D^T D) (full data).
// Undersmoothing: the CV-optimal lambda balances the smooth's bias against its variance, so at
// the optimum the bias of the steepest slope is of the order of its standard error and the
// intervals undercover (Hall 1992, Ann. Statist. 20:675). The lambda used is the CV choice times
// `undersmooth` (default 10^-1/2, i.e. an equivalent bandwidth 10^-1/12 = 0.83 times the CV one
// for d = 3); docs/curve-analysis.md has the measured bias and coverage for 1, 10^-1/2 and 0.1.
//
// The steepest point: for a cubic spline f'' is piecewise linear between knots, so the maxima
// of f' are found exactly at the + -> - zero crossings of f''.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "band.hpp"
#include "bootstrap.hpp"
#include "curve.hpp"
#include "pooled.hpp"

namespace vem::analysis {

enum class SmoothingRule { automatic, leave_one_seed_out, gcv, fixed };

struct PsplineOptions {
  int penalty_order = 3;            // d, 1 .. 3
  std::size_t max_segments = 100;   // knot intervals: min(grid points - 1, max_segments)
  SmoothingRule rule = SmoothingRule::automatic;  // automatic: LOSO-CV with >= 3 seeds, else GCV
  double lambda_rel = nan;          // used with SmoothingRule::fixed
  double log10_lambda_min = -4.0, log10_lambda_max = 10.0;  // search range of lambda_rel
  // The lambda_rel chosen by the rule is multiplied by this factor (half a decade of
  // undersmoothing, see the header comment and docs/curve-analysis.md).
  double undersmooth = 0.31622776601683794;
};

struct SteepestPoint {
  bool found = false;
  std::string message;
  double q = nan, value = nan, slope = nan;
};

// Keeps what it needs of the seeds (basis rows and values): they need not outlive it.
class PsplineSmoother {
 public:
  PsplineSmoother(const std::vector<Curve>& seeds, const PooledGrid& grid,
                  const PsplineOptions& opt);
  ~PsplineSmoother();
  PsplineSmoother(const PsplineSmoother&) = delete;
  PsplineSmoother& operator=(const PsplineSmoother&) = delete;

  std::size_t coefficients() const { return ncoef_; }
  std::size_t segments() const { return nseg_; }

  // lambda_rel by the rule (times `undersmooth`), for the seeds drawn with multiplicities m;
  // `rule_used` says which rule. With a finite centre_log10 the search for the rule's optimum is
  // limited to centre -+ half_range decades (used inside the bootstrap).
  double choose_lambda(const Multiplicities& m, std::string* rule_used = nullptr,
                       double centre_log10 = nan, double half_range = 2.0) const;
  // Coefficients for multiplicities m (empty when the system is singular).
  std::vector<double> fit(const Multiplicities& m, double lambda_rel) const;
  // f^(deriv)(q), deriv 0 .. 2. Not thread-safe (one GSL workspace per smoother).
  double eval(const std::vector<double>& a, double q, int deriv = 0) const;
  // RMS scatter of the seeds' points about the smooth.
  double residual_rms(const std::vector<double>& a, const Multiplicities& m) const;
  // Largest slope of the smooth (see header comment) with the detection rules of
  // docs/curve-analysis.md; `noise_rms` is the scatter used for the rise test.
  SteepestPoint steepest(const std::vector<double>& a, double noise_rms, std::size_t seeds) const;

  double q_min() const { return qmin_; }
  double q_max() const { return qmax_; }

 private:
  struct Row {
    std::size_t start;
    double b[4];
    double y;
  };
  double cv_score(const Multiplicities& m, double lambda_abs) const;
  double gcv_score(const Multiplicities& m, double lambda_abs) const;
  BandMatrix normal_matrix(const Multiplicities& m, std::size_t skip) const;
  std::vector<double> normal_rhs(const Multiplicities& m, std::size_t skip) const;
  double predict(const std::vector<double>& a, const Row& r) const;
  // Solves (G + lambda P) x = rhs (g is factorised in place).
  bool solve(BandMatrix& g, std::vector<double>& rhs, double lambda_abs) const;
  double seed_sse(const std::vector<double>& a, std::size_t s) const;

  PsplineOptions opt_;
  double qmin_ = 0, qmax_ = 0;
  std::size_t nseg_ = 0, ncoef_ = 0;
  struct Gsl;                  // GSL B-spline workspace (pimpl: GSL's types are anonymous)
  std::unique_ptr<Gsl> gsl_;
  std::vector<std::vector<Row>> rows_;   // per seed, per row: nonzero basis values
  std::vector<BandMatrix> gram_;         // per seed: B_s^T B_s
  std::vector<std::vector<double>> rhs_; // per seed: B_s^T y_s
  BandMatrix penalty_;                   // D^T D
  double scale_ = 1.0;                   // tr(B^T B) / tr(D^T D), full data
  std::vector<double> knots_;            // breakpoints
  std::vector<Row> knot_d2_;             // f'' basis at each breakpoint
};

}  // namespace vem::analysis
