#pragma once
// The scene file: JSON <-> Scene. The only place that knows the scene's keys.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "json_reader.hpp"
#include "scene.hpp"

namespace vem::protocol {

struct ParsedScene {
  Scene scene;
  std::vector<std::string> warnings;  // beyond the paper's range, but possible
};

// Throws InputError (file, JSON pointer, found, expected) on any malformed or impossible scene.
ParsedScene parse_scene(const nlohmann::json& document, const std::string& file);
ParsedScene load_scene(const std::string& path);

// Every key with its resolved value: what the run actually used (written to run.json, hashed).
nlohmann::json scene_to_json(const Scene& scene);
std::string scene_hash(const Scene& scene);  // 16 hex digits, FNV-1a of the resolved scene

}  // namespace vem::protocol
