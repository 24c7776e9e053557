#pragma once
// A run's curve.csv without its last column (the wall time of each cycle's relaxation): what must
// be identical, bit for bit, between an interrupted-and-resumed run and an uninterrupted one.
#include <fstream>
#include <string>
#include <vector>

namespace vem::testing {

inline std::vector<std::string> physics_rows(const std::string& csv) {
  std::ifstream in(csv);
  std::vector<std::string> rows;
  std::string line;
  while (std::getline(in, line)) rows.push_back(line.substr(0, line.rfind(',')));
  return rows;
}

}  // namespace vem::testing
