#pragma once
// The paper's published numbers as data (validation/published/paper_values.json): each value
// with its equation or section, its stated error, and the tolerance rule we test against.
#include <map>
#include <string>
#include <vector>

namespace vem::reproduce {

struct PublishedValue {
  std::string id, figure, where, quantity;
  double value = 0.0;
  double error = 0.0;  // as stated by the paper (0 when it states none)
};

struct Contradiction {
  std::string id, text;
  std::vector<std::string> compare;
};

struct PublishedValues {
  std::string source, tolerance_rule;
  double tolerance_sigma = 2.0;
  std::vector<PublishedValue> values;
  std::vector<Contradiction> contradictions;
  const PublishedValue& at(const std::string& id) const;
};

PublishedValues load_published(const std::string& path);

// A reproduced number set against its published value.
struct Comparison {
  std::string id;
  double value = 0.0;        // reproduced
  double uncertainty = 0.0;  // its standard uncertainty (bootstrap over seeds, or spread / sqrt(cases))
  std::string note;          // how it was obtained
  // Filled by compare():
  double published = 0.0, published_error = 0.0;
  double deviation_sigma = 0.0;  // (value - published) / sqrt(err_pub^2 + u^2)
  bool pass = false;
};

Comparison compare(const PublishedValues& p, Comparison c);

}  // namespace vem::reproduce
