#include "nlls.hpp"

#include <cmath>
#include <memory>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

#include "curve.hpp"
#include "gsl_guard.hpp"

namespace vem::analysis {

namespace {

int f_cb(const gsl_vector* x, void* data, gsl_vector* f) {
  const auto* pr = static_cast<const NllsProblem*>(data);
  pr->residual(x->data, f->data);
  for (std::size_t i = 0; i < pr->n; ++i)
    if (!std::isfinite(gsl_vector_get(f, i))) return GSL_EBADFUNC;
  return GSL_SUCCESS;
}

int df_cb(const gsl_vector* x, void* data, gsl_matrix* J) {
  const auto* pr = static_cast<const NllsProblem*>(data);
  // gsl_matrix rows may be padded (tda); fill through a dense buffer.
  std::vector<double> buf(pr->n * pr->p);
  pr->jacobian(x->data, buf.data());
  for (std::size_t i = 0; i < pr->n; ++i)
    for (std::size_t j = 0; j < pr->p; ++j) {
      const double v = buf[i * pr->p + j];
      if (!std::isfinite(v)) return GSL_EBADFUNC;
      gsl_matrix_set(J, i, j, v);
    }
  return GSL_SUCCESS;
}

struct WorkspaceDeleter {
  void operator()(gsl_multifit_nlinear_workspace* w) const { gsl_multifit_nlinear_free(w); }
};
struct MatrixDeleter {
  void operator()(gsl_matrix* m) const { gsl_matrix_free(m); }
};

}  // namespace

double NllsResult::se(std::size_t j, std::size_t n) const {
  const std::size_t p = x.size();
  if (!ok || n <= p) return nan;
  return std::sqrt(cov[j * p + j] * chisq / static_cast<double>(n - p));
}

NllsResult solve_nlls(const NllsProblem& pr, const std::vector<double>& x0, std::size_t max_iter) {
  ensure_gsl_handler_off();
  NllsResult res;
  res.x = x0;
  if (pr.n < pr.p || pr.p == 0 || x0.size() != pr.p) {
    res.message = "nlls: fewer residuals than parameters";
    return res;
  }
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  params.trs = gsl_multifit_nlinear_trs_lm;
  params.scale = gsl_multifit_nlinear_scale_more;
  params.solver = gsl_multifit_nlinear_solver_qr;
  std::unique_ptr<gsl_multifit_nlinear_workspace, WorkspaceDeleter> w(
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, pr.n, pr.p));
  if (!w) {
    res.message = "nlls: allocation failed";
    return res;
  }
  gsl_multifit_nlinear_fdf fdf;
  fdf.f = f_cb;
  fdf.df = pr.jacobian ? df_cb : nullptr;
  fdf.fvv = nullptr;
  fdf.n = pr.n;
  fdf.p = pr.p;
  fdf.params = const_cast<NllsProblem*>(&pr);
  gsl_vector_const_view xv = gsl_vector_const_view_array(x0.data(), pr.p);
  int status = gsl_multifit_nlinear_init(&xv.vector, &fdf, w.get());
  if (status != GSL_SUCCESS) {
    res.message = std::string("nlls: bad starting point: ") + gsl_strerror(status);
    return res;
  }
  int info = 0;
  status = gsl_multifit_nlinear_driver(max_iter, 1e-10, 1e-12, 0.0, nullptr, nullptr, &info,
                                       w.get());
  res.iterations = gsl_multifit_nlinear_niter(w.get());
  const gsl_vector* x = gsl_multifit_nlinear_position(w.get());
  for (std::size_t j = 0; j < pr.p; ++j) res.x[j] = gsl_vector_get(x, j);
  const gsl_vector* f = gsl_multifit_nlinear_residual(w.get());
  gsl_blas_ddot(f, f, &res.chisq);
  // GSL_ENOPROG: no step reduces the cost any further; at a minimum this is convergence
  // (tolerances tighter than the round-off), so it is accepted when the result is finite.
  if (status != GSL_SUCCESS && status != GSL_ENOPROG) {
    res.message = std::string("nlls: ") + gsl_strerror(status);
    return res;
  }
  std::unique_ptr<gsl_matrix, MatrixDeleter> cov(gsl_matrix_alloc(pr.p, pr.p));
  status = gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w.get()), 0.0, cov.get());
  if (status != GSL_SUCCESS) {
    res.message = std::string("nlls: covariance: ") + gsl_strerror(status);
    return res;
  }
  res.cov.resize(pr.p * pr.p);
  for (std::size_t i = 0; i < pr.p; ++i)
    for (std::size_t j = 0; j < pr.p; ++j) res.cov[i * pr.p + j] = gsl_matrix_get(cov.get(), i, j);
  bool finite = std::isfinite(res.chisq);
  for (double v : res.x) finite = finite && std::isfinite(v);
  if (!finite) {
    res.message = "nlls: non-finite result";
    return res;
  }
  res.ok = true;
  return res;
}

}  // namespace vem::analysis
