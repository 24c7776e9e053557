#pragma once
// The build identity, generated at every build (cmake/build_info.cmake).
namespace vem {
const char* build_commit();
const char* build_version();
const char* build_compiler();
const char* build_flags();
// Hash of the engine sources, compiler and flags: the key of cached results.
const char* build_engine_id();
}  // namespace vem
