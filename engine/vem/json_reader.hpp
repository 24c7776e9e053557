#pragma once
// Strict reading of a JSON object: every key is declared once with its type, default and range;
// an unknown key, a wrong type or an out-of-range value is an error naming the file, the JSON
// pointer of the value, what was found and what was expected.
#include <functional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace vem::protocol {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class JsonReader {
 public:
  JsonReader(const nlohmann::json& value, std::string file, std::string pointer);

  // Numbers; `lo`/`hi` bound the value, `lo_open`/`hi_open` make a bound strict.
  double number(const std::string& key, double fallback, double lo, double hi, bool lo_open = false,
                bool hi_open = false);
  std::int64_t integer(const std::string& key, std::int64_t fallback, std::int64_t lo, std::int64_t hi);
  bool boolean(const std::string& key, bool fallback);
  std::string text(const std::string& key, const std::string& fallback);
  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& options);
  std::vector<double> numbers(const std::string& key, double lo, double hi);
  bool has(const std::string& key) const;
  // The raw value of a key (nullptr when absent), marked as known; for values of free shape
  // (scene overrides) that another reader checks.
  const nlohmann::json* raw(const std::string& key) { return lookup(key); }
  // A nested object (an empty one when absent), read with the same strictness.
  JsonReader object(const std::string& key);

  // Throws for every key of this object that no call above asked for.
  void finish() const;

  [[noreturn]] void fail(const std::string& key, const std::string& found,
                         const std::string& expected) const;
  std::string pointer(const std::string& key) const { return pointer_ + "/" + key; }
  const std::string& file() const { return file_; }

 private:
  const nlohmann::json* lookup(const std::string& key);

  const nlohmann::json& value_;
  std::string file_;
  std::string pointer_;
  std::set<std::string> seen_;
  static const nlohmann::json kEmpty;
};

std::string describe(const nlohmann::json& v);  // "the string \"abc\"", "the number -3", ...

}  // namespace vem::protocol
