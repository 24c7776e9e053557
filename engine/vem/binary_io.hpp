#pragma once
// Little helpers for the run folder's binary files (native byte order, doubles as-is) and for
// atomic replacement: write to NAME.tmp, flush to disk, rename over NAME.
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "dem/vec3.hpp"

namespace vem::protocol {

class BinaryWriter {
 public:
  void u64(std::uint64_t v) { raw(&v, sizeof v); }
  void f64(double v) { raw(&v, sizeof v); }
  void text(const std::string& s) {
    u64(s.size());
    raw(s.data(), s.size());
  }
  template <class T>
  void array(const std::vector<T>& v) {
    u64(v.size());
    raw(v.data(), v.size() * sizeof(T));
  }
  void raw(const void* p, std::size_t n) {
    const auto* c = static_cast<const char*>(p);
    bytes_.insert(bytes_.end(), c, c + n);
  }
  const std::vector<char>& bytes() const { return bytes_; }

 private:
  std::vector<char> bytes_;
};

class BinaryReader {
 public:
  BinaryReader(std::vector<char> bytes, std::string file) : bytes_(std::move(bytes)), file_(std::move(file)) {}
  std::uint64_t u64() { std::uint64_t v; raw(&v, sizeof v); return v; }
  double f64() { double v; raw(&v, sizeof v); return v; }
  std::string text() {
    std::string s(checked_size(u64(), 1), '\0');
    raw(s.data(), s.size());
    return s;
  }
  template <class T>
  std::vector<T> array() {
    std::vector<T> v(checked_size(u64(), sizeof(T)));
    raw(v.data(), v.size() * sizeof(T));
    return v;
  }
  void raw(void* p, std::size_t n);
  bool at_end() const { return at_ == bytes_.size(); }

 private:
  std::size_t checked_size(std::uint64_t n, std::size_t element);
  std::vector<char> bytes_;
  std::string file_;
  std::size_t at_ = 0;
};

std::vector<char> read_file_bytes(const std::string& path);
// Writes `bytes` to `path` atomically (tmp + fsync + rename). Throws std::runtime_error on failure.
void write_file_atomic(const std::string& path, const std::vector<char>& bytes);
void write_text_atomic(const std::string& path, const std::string& text);

}  // namespace vem::protocol
