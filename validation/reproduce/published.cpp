#include "published.hpp"

#include <cmath>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace vem::reproduce {

const PublishedValue& PublishedValues::at(const std::string& id) const {
  for (const auto& v : values)
    if (v.id == id) return v;
  throw std::runtime_error("no published value with id \"" + id + "\"");
}

PublishedValues load_published(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the published values");
  const auto j = nlohmann::json::parse(in);
  PublishedValues p;
  p.source = j.at("source").get<std::string>();
  p.tolerance_rule = j.at("tolerance_rule").get<std::string>();
  p.tolerance_sigma = j.at("tolerance_sigma").get<double>();
  for (const auto& v : j.at("values"))
    p.values.push_back({v.at("id"), v.at("figure"), v.at("where"), v.at("quantity"), v.at("value").get<double>(),
                        v.at("error").get<double>()});
  for (const auto& c : j.at("contradictions"))
    p.contradictions.push_back({c.at("id"), c.at("text"), c.at("compare").get<std::vector<std::string>>()});
  return p;
}

Comparison compare(const PublishedValues& p, Comparison c) {
  const auto& pub = p.at(c.id);
  c.published = pub.value;
  c.published_error = pub.error;
  const double combined = std::sqrt(pub.error * pub.error + c.uncertainty * c.uncertainty);
  c.deviation_sigma = combined > 0 ? (c.value - pub.value) / combined : (c.value == pub.value ? 0.0 : INFINITY);
  c.pass = std::isfinite(c.value) && std::abs(c.deviation_sigma) <= p.tolerance_sigma;
  return c;
}

}  // namespace vem::reproduce
