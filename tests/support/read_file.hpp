#pragma once
// The whole of a file as a string (empty when it cannot be read): for tests that compare a
// written file, or a child process's captured output, with what they expect.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace vem::test_support {

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace vem::test_support
