#include "json_reader.hpp"

#include <cmath>
#include <sstream>

namespace vem::protocol {

const nlohmann::json JsonReader::kEmpty = nlohmann::json::object();

std::string describe(const nlohmann::json& v) {
  std::string dump = v.dump();
  if (dump.size() > 60) dump = dump.substr(0, 57) + "...";
  switch (v.type()) {
    case nlohmann::json::value_t::null: return "null";
    case nlohmann::json::value_t::boolean: return "the boolean " + dump;
    case nlohmann::json::value_t::string: return "the string " + dump;
    case nlohmann::json::value_t::array: return "an array " + dump;
    case nlohmann::json::value_t::object: return "an object " + dump;
    default: return "the number " + dump;
  }
}

namespace {
std::string num(double x) {
  std::ostringstream s;
  s.precision(10);
  s << x;
  return s.str();
}
std::string range_text(double lo, double hi, bool lo_open, bool hi_open) {
  std::string t;
  if (std::isfinite(lo)) t += (lo_open ? "> " : ">= ") + num(lo);
  if (std::isfinite(hi)) t += (t.empty() ? "" : " and ") + std::string(hi_open ? "< " : "<= ") + num(hi);
  return t;
}
}  // namespace

JsonReader::JsonReader(const nlohmann::json& value, std::string file, std::string pointer)
    : value_(value), file_(std::move(file)), pointer_(std::move(pointer)) {
  if (!value_.is_object())
    throw InputError(file_ + ": " + (pointer_.empty() ? "/" : pointer_) + ": expected an object, found " +
                     describe(value_));
}

void JsonReader::fail(const std::string& key, const std::string& found,
                      const std::string& expected) const {
  throw InputError(file_ + ": " + pointer(key) + ": expected " + expected + ", found " + found);
}

const nlohmann::json* JsonReader::lookup(const std::string& key) {
  seen_.insert(key);
  auto it = value_.find(key);
  return it == value_.end() ? nullptr : &*it;
}

bool JsonReader::has(const std::string& key) const { return value_.contains(key); }

double JsonReader::number(const std::string& key, double fallback, double lo, double hi,
                          bool lo_open, bool hi_open) {
  const auto* v = lookup(key);
  std::string expected = "a number";
  const std::string range = range_text(lo, hi, lo_open, hi_open);
  if (!range.empty()) expected.append(" ").append(range);
  if (!v) return fallback;
  if (!v->is_number()) fail(key, describe(*v), expected);
  const double x = v->get<double>();
  const bool ok = std::isfinite(x) && (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  if (!ok) fail(key, describe(*v), expected);
  return x;
}

std::int64_t JsonReader::integer(const std::string& key, std::int64_t fallback, std::int64_t lo,
                                 std::int64_t hi) {
  const auto* v = lookup(key);
  const std::string expected = "an integer >= " + std::to_string(lo) + " and <= " + std::to_string(hi);
  if (!v) return fallback;
  if (!v->is_number_integer()) {
    // 8000.0 is accepted as 8000; 0.5 is not.
    if (v->is_number_float()) {
      const double x = v->get<double>();
      // `< hi + 1` (not `<= hi`): double(INT64_MAX) is 2^63, whose conversion would overflow.
      if (std::isfinite(x) && x == std::floor(x) && x >= static_cast<double>(lo) &&
          x < static_cast<double>(hi) + 1.0)
        return static_cast<std::int64_t>(x);
    }
    fail(key, describe(*v), expected);
  }
  // An unsigned value above hi is out of range as it is (hi + 1 would overflow for INT64_MAX).
  if (v->is_number_unsigned() && v->get<std::uint64_t>() > static_cast<std::uint64_t>(hi))
    fail(key, describe(*v), expected);
  const std::int64_t x = v->get<std::int64_t>();
  if (x < lo || x > hi) fail(key, describe(*v), expected);
  return x;
}

bool JsonReader::boolean(const std::string& key, bool fallback) {
  const auto* v = lookup(key);
  if (!v) return fallback;
  if (!v->is_boolean()) fail(key, describe(*v), "true or false");
  return v->get<bool>();
}

std::string JsonReader::text(const std::string& key, const std::string& fallback) {
  const auto* v = lookup(key);
  if (!v) return fallback;
  if (!v->is_string()) fail(key, describe(*v), "a string");
  return v->get<std::string>();
}

std::string JsonReader::choice(const std::string& key, const std::string& fallback,
                               const std::vector<std::string>& options) {
  std::string expected = "one of";
  for (std::size_t i = 0; i < options.size(); ++i) expected += (i ? ", \"" : " \"") + options[i] + "\"";
  const auto* v = lookup(key);
  if (!v) return fallback;
  if (!v->is_string()) fail(key, describe(*v), expected);
  const auto s = v->get<std::string>();
  for (const auto& o : options)
    if (o == s) return s;
  fail(key, describe(*v), expected);
}

std::vector<double> JsonReader::numbers(const std::string& key, double lo, double hi) {
  const auto* v = lookup(key);
  if (!v) return {};
  const std::string expected = "an array of numbers " + range_text(lo, hi, false, false);
  if (!v->is_array()) fail(key, describe(*v), expected);
  std::vector<double> out;
  for (std::size_t i = 0; i < v->size(); ++i) {
    const auto& e = (*v)[i];
    if (!e.is_number() || !(e.get<double>() >= lo && e.get<double>() <= hi))
      fail(key + "/" + std::to_string(i), describe(e), "a number " + range_text(lo, hi, false, false));
    out.push_back(e.get<double>());
  }
  return out;
}

JsonReader JsonReader::object(const std::string& key) {
  const auto* v = lookup(key);
  if (!v) return JsonReader(kEmpty, file_, pointer(key));
  if (!v->is_object()) fail(key, describe(*v), "an object");
  return JsonReader(*v, file_, pointer(key));
}

void JsonReader::finish() const {
  for (auto it = value_.begin(); it != value_.end(); ++it) {
    if (seen_.count(it.key())) continue;
    std::string known;
    for (const auto& k : seen_) known += (known.empty() ? "" : ", ") + k;
    throw InputError(file_ + ": " + pointer(it.key()) + ": unknown key \"" + it.key() +
                     "\"; expected one of: " + known);
  }
}

}  // namespace vem::protocol
