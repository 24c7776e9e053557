#pragma once
// What reproduce-paper computes for one figure: data tables, a gnuplot script in the paper's
// axes, the published numbers set against the reproduced ones, and the law checks.
#include <map>
#include <string>
#include <vector>

#include "case_runner.hpp"
#include "published.hpp"
#include "study.hpp"

namespace vem::reproduce {

// A published law that must keep holding (CI fails when one breaks), with its numeric bound.
struct LawCheck {
  std::string name;
  bool pass = false;
  std::string detail;
};

struct FigureResult {
  std::string figure, caption, derive;
  std::map<std::string, std::string> tables;  // file name -> CSV text
  std::string gnuplot;                        // plot body; data files relative to the figure folder
  std::vector<Comparison> comparisons;
  std::vector<LawCheck> laws;
  std::vector<std::string> notes;
  // Chosen structures: file in the figure folder -> the run's file it is copied from.
  std::map<std::string, std::string> copies;
  double run_time = 0.0;  // s, wall time of the runs it uses (cumulative over resumes)
  std::size_t runs = 0;
};

struct DeriveOptions {
  std::size_t resamples = 400;  // bootstrap over seeds
};

using ResultsByFigure = std::map<std::string, std::vector<vem::studies::CaseResult>>;

// The relaxation length per cycle (t0) at which the error-against-run-time study found q_i and
// Phi_T,i converged: 1e4 t0, 3000 t0 for soft voids (K_n < 1e-4).
double converged_relaxation_t0(const vem::protocol::Scene& scene);

// What relaxed the runs that are not converged, e.g. "1000 t0 per cycle (converged: 1e+04 t0) for
// 3 of 3 runs"; empty when every run is. derive_figure adds it to the notes as NOT CONVERGED.
std::string unconverged_relaxation(const std::vector<vem::studies::CaseResult>& runs);

FigureResult derive_figure(const vem::studies::StudySpec& study, const ResultsByFigure& results,
                           const PublishedValues& published, const DeriveOptions& options);

}  // namespace vem::reproduce
