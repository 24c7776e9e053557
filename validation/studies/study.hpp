#pragma once
// A study: one figure of the paper as a declarative file (studies/figN.json). It names the
// figure, its caption, a base scene, and per preset (`paper`, `ci`) the cases (scene overrides)
// and seeds; or, for figures built from other figures' runs, which studies it uses. `derive`
// names what is computed from the runs.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "json_reader.hpp"
#include "scene.hpp"

namespace vem::studies {

struct PresetSpec {
  nlohmann::json scene = nlohmann::json::object();  // overrides common to the preset's cases
  std::vector<nlohmann::json> cases;                // one scene override per case
  std::vector<std::uint64_t> seeds;
  std::string note;                                 // what the preset reduces, and why
};

struct StudySpec {
  std::string file;
  std::string figure;   // "fig1" ...
  std::string caption;
  std::string derive;   // what the analysis computes (validation/studies/derive.hpp)
  std::vector<std::string> uses;  // figures whose runs this one reuses (then no cases of its own)
  nlohmann::json scene = nlohmann::json::object();  // base scene overrides
  std::map<std::string, PresetSpec> presets;
};

// One run: a resolved scene, its label for reports, its identity for the cache.
struct Case {
  std::string figure;
  std::string label;      // e.g. "N_V 400, seed 2"
  std::size_t case_index = 0;
  std::uint64_t seed = 0;
  nlohmann::json scene_json;   // the merged scene as written to the run folder
  vem::protocol::Scene scene;
  std::string scene_hash;
};

// A free-shaped object of scene overrides at `key` (empty when absent): checked to be an object
// here, key by key by the scene parser once merged.
nlohmann::json scene_overrides(vem::protocol::JsonReader& r, const std::string& key);

// The integer array at "seeds" (empty when absent); a fraction or a negative value is an error.
std::vector<std::uint64_t> read_seeds(vem::protocol::JsonReader& r);

// A study file's JSON; InputError naming the file when it is a folder, unreadable or malformed.
nlohmann::json read_study_json(const std::string& path);

// Strict parse (unknown keys, wrong types are errors naming the file and the JSON pointer).
StudySpec load_study(const std::string& path);

// The cases of one preset: base scene, then preset overrides, then the case, then the seed
// (JSON merge patches, in that order), each parsed strictly as a scene.
std::vector<Case> expand_cases(const StudySpec& study, const std::string& preset);

// A short label of what a case overrides, e.g. "voids.count 400, seed 2".
std::string describe_overrides(const nlohmann::json& overrides);

}  // namespace vem::studies
