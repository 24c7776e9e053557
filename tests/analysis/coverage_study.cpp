// The Monte Carlo behind the bias/coverage tables of docs/curve-analysis.md (not a test):
//   analysis_coverage_study STEP RHO SIGMA K [REALISATIONS [RESAMPLES [UNDERSMOOTH [ESTIMATOR]]]]
// ESTIMATOR: pspline (default), sigmoid, local_linear.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "coverage.hpp"

int main(int argc, char** argv) {
  using namespace vem::analysis;
  if (argc < 5) {
    std::fprintf(stderr,
                 "usage: %s STEP RHO SIGMA K [REALISATIONS [RESAMPLES [UNDERSMOOTH [ESTIMATOR]]]]\n",
                 argv[0]);
    return 2;
  }
  testing::CoverageCase c;
  c.step = std::atof(argv[1]);
  c.rho = std::atof(argv[2]);
  c.sigma = std::atof(argv[3]);
  c.k = std::atof(argv[4]);
  if (argc > 5) c.realisations = std::atoi(argv[5]);
  if (argc > 6) c.resamples = static_cast<std::size_t>(std::atol(argv[6]));
  if (argc > 7) c.options.pspline.undersmooth = std::atof(argv[7]);
  if (argc > 8) {
    const std::string e = argv[8];
    c.options.estimator = e == "sigmoid"        ? InflectionEstimator::sigmoid
                          : e == "local_linear" ? InflectionEstimator::local_linear
                                                : InflectionEstimator::pspline;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const auto s = testing::run_coverage(c);
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("estimator %s, undersmooth %g\n%s  (%.1f s)\n", to_string(c.options.estimator),
              c.options.pspline.undersmooth, testing::describe(c, s).c_str(), dt);
  return 0;
}
