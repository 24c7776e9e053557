#pragma once
// The cross-engine section of reproduce-paper (studies/crossengine.json): selected cases of the
// paper's figures (Fig. 1's case, one point of Fig. 2, one soft-void point of Fig. 6) run in both
// engines - the in-house engine and LIGGGHTS - with the same physics (viscous damping in both:
// the agreement criterion of docs/liggghts.md is a law of this section) and with the paper's
// local damping (engine) against its LIGGGHTS emulation (reported). The inflection of both
// engines' curves comes from the curve-analysis library, each set against the published value
// where the paper gives one.
#include <string>

#include "figure.hpp"

namespace vem::reproduce {

struct CrossengineOptions {
  std::string work_dir = "runs/crossengine";  // decks, logs, dumps and engine runs (kept)
  int ranks = 1;                              // LIGGGHTS MPI ranks
};

FigureResult derive_crossengine(const vem::studies::StudySpec& study, const std::string& preset,
                                const PublishedValues& published, const CrossengineOptions& options);

}  // namespace vem::reproduce
