#pragma once
// The build identity, generated at every build (cmake/build_info.cmake).
namespace vem {
const char* build_commit();
const char* build_version();
const char* build_compiler();
const char* build_flags();
}  // namespace vem
