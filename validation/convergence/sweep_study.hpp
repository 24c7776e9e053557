#pragma once
// An error-against-run-time study (studies/error_vs_runtime.json): base scenes (the cases whose
// results are at stake), and per preset sweeps that vary one numerical knob at a time around the
// scene defaults. Each sweep names its tightest setting (the reference its errors are measured
// against), the setting equal to the defaults, and whether its knob allows an extrapolation.
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study.hpp"

namespace vem::convergence {

struct Setting {
  std::string label;         // "1000", "adaptive (default)"
  std::optional<double> x;   // the knob's value, when it has one
  nlohmann::json scene;      // overrides of this setting (on top of base and sweep)
};

struct Sweep {
  std::string name;          // "relaxation_local"
  std::string knob;          // "relaxation length per cycle, local damping (t0)"
  std::vector<std::string> bases;
  std::vector<std::uint64_t> seeds;  // empty: the preset's
  std::vector<Setting> settings;
  std::string reference;     // label of the tightest setting
  std::string default_label; // label of the setting equal to the scene defaults ("" if none)
  // Extrapolate the values to x -> infinity (relaxation length, N_S) from the largest x.
  bool extrapolate = false;
};

// A case's scene: the study's scene, then the base's, then the preset's, then the setting's
// (JSON merge patches in that order; a sweep's "with" is part of each of its settings).
struct Preset {
  std::string note;
  nlohmann::json scene = nlohmann::json::object();  // overrides common to every case
  std::vector<std::uint64_t> seeds;
  std::vector<Sweep> sweeps;
};

struct SweepStudy {
  std::string file, name, caption;
  nlohmann::json scene = nlohmann::json::object();
  std::map<std::string, nlohmann::json> bases;  // name -> scene overrides
  std::vector<std::string> base_order;
  std::map<std::string, std::string> base_captions;
  std::map<std::string, Preset> presets;
};

// Strict parse: unknown keys, wrong types, a reference or default that names no setting, a base
// that does not exist are errors naming the file and the JSON pointer.
SweepStudy load_sweep_study(const std::string& path);

// One setting of one sweep on one base, with its runs (one per seed).
struct SettingCases {
  std::string base, sweep;
  std::size_t sweep_index = 0, setting_index = 0;
  std::vector<vem::studies::Case> cases;
};

// Every (base, sweep, setting) of a preset; `only` keeps the sweeps of that name (empty: all).
std::vector<SettingCases> expand(const SweepStudy& study, const std::string& preset, const std::string& only = "");

}  // namespace vem::convergence
