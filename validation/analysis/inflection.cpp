#include "inflection.hpp"

#include <cmath>

#include "local_slope.hpp"
#include "pooled.hpp"

namespace vem::analysis {

const char* to_string(InflectionEstimator e) {
  switch (e) {
    case InflectionEstimator::pspline: return "pspline";
    case InflectionEstimator::sigmoid: return "sigmoid";
    case InflectionEstimator::local_linear: return "local_linear";
  }
  return "?";
}

namespace {

struct Context {
  const std::vector<Curve>& seeds;
  const PooledGrid& grid;
  const InflectionOptions& opt;
  const PsplineSmoother& spline;
  double lambda_full;
  SigmoidFit sigmoid_full;
};

PointEstimate pspline_point(const Context& cx, const Multiplicities& m, double lambda) {
  PointEstimate p;
  const auto a = cx.spline.fit(m, lambda);
  if (a.empty()) {
    p.message = "pspline: singular system";
    return p;
  }
  std::size_t drawn = 0;
  for (int k : m) drawn += static_cast<std::size_t>(k);
  const SteepestPoint s = cx.spline.steepest(a, cx.spline.residual_rms(a, m), drawn);
  p.found = s.found;
  p.message = s.message;
  p.q_i = s.q;
  p.cn_i = s.value;
  p.slope = s.slope;
  return p;
}

PointEstimate from(const SigmoidFit& f) {
  return {f.ok, f.message, f.q_i, f.cn_i, f.slope};
}
PointEstimate from(const SlopePoint& s) {
  return {s.found, s.message, s.q_i, s.cn_i, s.slope};
}

// The chosen estimator on the seeds drawn with multiplicities m.
PointEstimate chosen(const Context& cx, const Multiplicities& m) {
  switch (cx.opt.estimator) {
    case InflectionEstimator::pspline: {
      std::size_t distinct = 0;
      for (int k : m) distinct += k > 0;
      const bool reselect = cx.opt.reselect_lambda && cx.opt.pspline.rule != SmoothingRule::fixed &&
                            distinct >= 3;
      return pspline_point(
          cx, m,
          reselect ? cx.spline.choose_lambda(
                        m, nullptr, std::log10(cx.lambda_full / cx.opt.pspline.undersmooth),
                        2.0)
                  : cx.lambda_full);
    }
    case InflectionEstimator::sigmoid:
      return from(fit_sigmoid(pool(cx.seeds, cx.grid, m), cx.opt.sigmoid, &cx.sigmoid_full));
    case InflectionEstimator::local_linear:
      return from(max_local_slope(pool(cx.seeds, cx.grid, m),
                                  cx.opt.local_window * cx.sigmoid_full.width));
  }
  return {};
}

}  // namespace

InflectionResult analyze_inflection(const std::vector<Curve>& seeds,
                                    const InflectionOptions& opt) {
  const PooledGrid grid = make_grid(seeds);
  InflectionResult r;
  r.estimator = opt.estimator;
  r.seeds = seeds.size();
  const Multiplicities all = all_once(seeds.size());
  const WeightedCurve mean = pool(seeds, grid, all);

  PsplineSmoother spline(seeds, grid, opt.pspline);
  r.segments = spline.segments();
  r.lambda_rel = spline.choose_lambda(all, &r.smoothing_rule);
  const SigmoidFit sig = fit_sigmoid(mean, opt.sigmoid);
  Context cx{seeds, grid, opt, spline, r.lambda_rel, sig};

  r.lambda_cv = opt.pspline.rule == SmoothingRule::fixed
                    ? r.lambda_rel
                    : r.lambda_rel / opt.pspline.undersmooth;
  r.pspline = pspline_point(cx, all, r.lambda_rel);
  r.pspline_cv = pspline_point(cx, all, r.lambda_cv);
  r.sigmoid = from(sig);
  if (sig.ok) {
    r.width = sig.width;
    r.window_lo = sig.window_lo;
    r.window_hi = sig.window_hi;
    r.local_half_width = opt.local_window * sig.width;
    r.local_linear = from(max_local_slope(mean, r.local_half_width));
  } else {
    r.local_linear.message = "local slope: needs the sigmoid's width for its window";
  }
  r.difference = from(max_difference_slope(mean));

  const PointEstimate* best = nullptr;
  switch (opt.estimator) {
    case InflectionEstimator::pspline: best = &r.pspline; break;
    case InflectionEstimator::sigmoid: best = &r.sigmoid; break;
    case InflectionEstimator::local_linear: best = &r.local_linear; break;
  }
  if (!best->found) {
    r.message = best->message;
    return r;
  }
  r.found = true;
  if (seeds.size() >= 2 && opt.bootstrap.resamples > 0) {
    const BootstrapRun run = run_bootstrap(
        seeds.size(), 3, opt.bootstrap, [&](const Multiplicities& m, std::vector<double>& out) {
          const PointEstimate p = chosen(cx, m);
          if (!p.found) return false;
          out = {p.q_i, p.cn_i, p.slope};
          return true;
        });
    r.resamples = opt.bootstrap.resamples;
    r.failed_resamples = run.failed;
    r.q_i = summarise(best->q_i, run.replicates[0], seeds.size(), opt.bootstrap.level);
    r.cn_i = summarise(best->cn_i, run.replicates[1], seeds.size(), opt.bootstrap.level);
    r.slope = summarise(best->slope, run.replicates[2], seeds.size(), opt.bootstrap.level);
  } else {
    r.q_i.value = best->q_i;
    r.cn_i.value = best->cn_i;
    r.slope.value = best->slope;
  }
  return r;
}

}  // namespace vem::analysis
