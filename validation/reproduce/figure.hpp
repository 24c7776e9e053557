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
  double run_time = 0.0;  // s, wall time of the runs it uses (cumulative over resumes)
  std::size_t runs = 0;
};

struct DeriveOptions {
  std::size_t resamples = 400;  // bootstrap over seeds
};

using ResultsByFigure = std::map<std::string, std::vector<vem::studies::CaseResult>>;

FigureResult derive_figure(const vem::studies::StudySpec& study, const ResultsByFigure& results,
                           const PublishedValues& published, const DeriveOptions& options);

}  // namespace vem::reproduce
