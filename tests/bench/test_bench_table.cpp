// vem bench against LIGGGHTS: the table of ratios taken repetition by repetition holds, for each
// state, the engine's rate over LIGGGHTS' in the same repetition (engine-reps.csv has both), and
// their median. Runs LIGGGHTS (Debian package `liggghts`) on a small state for a few steps.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "../stability/run_child.hpp"

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string part; std::getline(in, part, sep);) out.push_back(part);
  return out;
}

TEST(BenchTable, EngineAgainstLiggghtsIsTakenRepetitionByRepetition) {
  const std::string dir = vem::testing::scratch("bench-table");
  const auto r = vem::testing::run_child({VEM_BINARY, "bench", "--structural", "200", "--voids", "100", "--steps", "50",
                                          "--reps", "3", "--threads", "1", "--ranks", "1", "-o", dir + "/out"},
                                         dir + "/bench", 300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // rate by (code, state) and repetition, one thread or rank, viscous
  std::map<std::string, std::vector<double>> rate;
  std::stringstream csv(vem::testing::read_file(dir + "/out/engine-reps.csv"));
  std::string row;
  std::getline(csv, row);  // code,state,damping,threads,rep,rate,round_trip_ns
  while (std::getline(csv, row)) {
    const auto f = split(row, ',');
    ASSERT_GE(f.size(), 6u) << row;
    if (f[2] == "viscous" && f[3] == "1") rate[f[0] + "|" + f[1]].push_back(std::stod(f[5]));
  }
  const std::string md = vem::testing::read_file(dir + "/out/engine.md");
  for (const std::string state : {"dense q 1.0", "early q 0.1"}) {
    const auto& e = rate["engine|" + state];
    const auto& l = rate["LIGGGHTS|" + state];
    ASSERT_EQ(e.size(), 3u);
    ASSERT_EQ(l.size(), 3u);
    const std::string head = "| " + state + " | 1 | ";
    const auto at = md.find(head);
    ASSERT_NE(at, std::string::npos) << md;
    const auto cells = split(md.substr(at + head.size(), md.find('\n', at) - at - head.size()), '|');
    ASSERT_GE(cells.size(), 3u);
    const auto by_rep = split(cells[0], ',');
    ASSERT_EQ(by_rep.size(), 3u) << cells[0];
    std::vector<double> want;
    for (std::size_t k = 0; k < 3; ++k) {
      want.push_back(e[k] / l[k]);
      // engine-reps.csv keeps 4 digits: the ratio agrees to about 1e-3
      EXPECT_NEAR(std::stod(by_rep[k]), want[k], 0.01 * want[k] + 0.006) << state << ", repetition " << k + 1;
    }
    std::sort(want.begin(), want.end());
    EXPECT_NEAR(std::stod(cells[1]), want[1], 0.01 * want[1] + 0.006) << state << ": the median";
  }
}

}  // namespace
