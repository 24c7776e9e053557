#pragma once
// Carries a long study campaign between machines and sessions. A case folder of the cache holds a
// run's per-cycle positions and snapshots (tens of MB); what a finished case needs to be analysed
// (its curve and provenance) and what an unfinished one needs to be resumed (its checkpoint and
// the curve so far) is about 1 MB. `save` copies that compact state of a study's cases into a
// folder that can be committed; `restore` copies it back into a cache, where `vem study` resumes
// the unfinished cases and `vem reproduce-paper` reads the finished ones.
#include <cstdint>
#include <string>
#include <vector>

#include "study.hpp"

namespace vem::studies {

struct CarriedCase {
  std::string folder;  // the case folder's name: <scene hash>-<engine id>
  std::string label;
  enum class State { finished, unfinished } state = State::finished;
  std::uint64_t curve_rows = 0;  // rows of curve.csv carried (how far an unfinished run got)
  std::uintmax_t bytes = 0;
  std::string note;  // why a case was skipped, or "" when it was carried
};

struct CarryResult {
  std::vector<CarriedCase> carried;
  std::vector<CarriedCase> skipped;  // with their note
  std::vector<std::string> absent;   // labels of cases with no folder that could be carried
};

// Copies, for every case folder of `cases` in `cache` (any engine id), the files that analysis or
// a resume needs into `into`/<folder>, replacing what was there. Safe while the runs go on: the
// checkpoint is copied before the files appended after it. A file over `max_file_bytes` (a run
// that records per-cycle positions) is refused with an InputError naming it and the scene setting
// that avoids it; nothing is half-written (a case goes in under a temporary name, then renamed).
CarryResult save_campaign(const std::vector<Case>& cases, const std::string& cache, const std::string& into,
                          std::uintmax_t max_file_bytes);

// Copies every carried case of `cases` from `from` into `cache` unless the cache already holds it
// finished or further advanced (more curve rows). A case folder in use by a running `vem run` is
// left alone and listed in skipped.
CarryResult restore_campaign(const std::vector<Case>& cases, const std::string& from, const std::string& cache);

}  // namespace vem::studies
