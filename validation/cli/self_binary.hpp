#pragma once
// The running `vem` executable, so that commands can start their cases as `vem run` processes.
#include <unistd.h>

#include <stdexcept>
#include <string>

namespace vem::cli {

inline std::string self_binary() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw std::runtime_error("cannot locate the vem binary (/proc/self/exe)");
  buf[n] = 0;
  return buf;
}

}  // namespace vem::cli
