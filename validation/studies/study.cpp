#include "study.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "json_reader.hpp"
#include "scene_json.hpp"

namespace vem::studies {

using vem::protocol::InputError;
using vem::protocol::JsonReader;

nlohmann::json scene_overrides(JsonReader& r, const std::string& key) {
  const nlohmann::json* v = r.raw(key);
  if (!v) return nlohmann::json::object();
  if (!v->is_object()) r.fail(key, vem::protocol::describe(*v), "an object (scene overrides)");
  return *v;
}

std::vector<std::uint64_t> read_seeds(JsonReader& r) {
  std::vector<std::uint64_t> out;
  for (double seed : r.numbers("seeds", 0, 9.0e15)) {
    if (seed != static_cast<double>(static_cast<std::uint64_t>(seed))) r.fail("seeds", std::to_string(seed), "integer seeds");
    out.push_back(static_cast<std::uint64_t>(seed));
  }
  return out;
}

namespace {

void flatten(const nlohmann::json& j, const std::string& prefix, std::vector<std::string>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object()) flatten(*it, key, out);
    else out.push_back(key + " " + it->dump());
  }
}

}  // namespace

std::string describe_overrides(const nlohmann::json& overrides) {
  std::vector<std::string> parts;
  if (overrides.is_object()) flatten(overrides, "", parts);
  std::string s;
  for (const auto& p : parts) s += (s.empty() ? "" : ", ") + p;
  return s.empty() ? "base scene" : s;
}

nlohmann::json read_study_json(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a folder, not a study file");
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the study file");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for numbers beyond a double (1e400)
    throw InputError(path + ": malformed JSON: " + e.what());
  } catch (const std::ios_base::failure& e) {
    throw InputError(path + ": cannot read the study file: " + e.what());
  }
}

StudySpec load_study(const std::string& path) {
  const nlohmann::json doc = read_study_json(path);
  StudySpec s;
  s.file = path;
  JsonReader r(doc, path, "");
  s.figure = r.text("figure", "");
  if (s.figure.empty()) r.fail("figure", "nothing", "the figure's name, e.g. \"fig1\"");
  s.caption = r.text("caption", "");
  s.derive = r.choice("derive", "cn_curve",
                      {"cn_curve", "inflection_vs_n", "cn_i_vs_q_i", "inflection_vs_phi_s", "beta",
                       "cn_curves_vs_kn", "q_i_vs_kn", "slope_vs_kn", "crossengine"});
  if (const nlohmann::json* uses = r.raw("uses")) {
    if (!uses->is_array()) r.fail("uses", vem::protocol::describe(*uses), "an array of figure names");
    for (std::size_t i = 0; i < uses->size(); ++i) {
      if (!(*uses)[i].is_string())
        r.fail("uses/" + std::to_string(i), vem::protocol::describe((*uses)[i]), "a figure name");
      s.uses.push_back((*uses)[i].get<std::string>());
    }
  }
  s.scene = scene_overrides(r, "scene");
  if (const nlohmann::json* presets = r.raw("presets")) {
    if (!presets->is_object()) r.fail("presets", vem::protocol::describe(*presets), "an object of presets");
    JsonReader pr(*presets, path, "/presets");
    for (auto it = presets->begin(); it != presets->end(); ++it) {
      JsonReader p = pr.object(it.key());
      PresetSpec ps;
      ps.note = p.text("note", "");
      ps.scene = scene_overrides(p, "scene");
      if (const nlohmann::json* cases = p.raw("cases")) {
        if (!cases->is_array()) p.fail("cases", vem::protocol::describe(*cases), "an array of scene overrides");
        for (std::size_t k = 0; k < cases->size(); ++k) {
          if (!(*cases)[k].is_object())
            p.fail("cases/" + std::to_string(k), vem::protocol::describe((*cases)[k]), "an object (scene overrides)");
          ps.cases.push_back((*cases)[k]);
        }
      }
      ps.seeds = read_seeds(p);
      p.finish();
      if (ps.cases.empty()) ps.cases.push_back(nlohmann::json::object());
      if (ps.seeds.empty()) ps.seeds.push_back(1);
      s.presets[it.key()] = ps;
    }
  }
  r.finish();
  if (s.uses.empty() && s.presets.empty())
    r.fail("presets", "nothing", "presets with cases, or \"uses\" naming the figures whose runs this one reuses");
  return s;
}

std::vector<Case> expand_cases(const StudySpec& study, const std::string& preset) {
  std::vector<Case> out;
  if (!study.uses.empty() && study.presets.empty()) return out;
  const auto it = study.presets.find(preset);
  if (it == study.presets.end())
    throw InputError(study.file + ": /presets: no preset \"" + preset + "\"");
  const PresetSpec& p = it->second;
  for (std::size_t k = 0; k < p.cases.size(); ++k)
    for (std::uint64_t seed : p.seeds) {
      nlohmann::json scene = study.scene;
      scene.merge_patch(p.scene);
      scene.merge_patch(p.cases[k]);
      scene["seed"] = seed;
      Case c;
      c.figure = study.figure;
      c.case_index = k;
      c.seed = seed;
      c.label = describe_overrides(p.cases[k]) + ", seed " + std::to_string(seed);
      c.scene_json = scene;
      const std::string where = study.file + " (preset " + preset + ", case " + std::to_string(k) + ")";
      c.scene = vem::protocol::parse_scene(scene, where).scene;
      c.scene_hash = vem::protocol::scene_hash(c.scene);
      out.push_back(std::move(c));
    }
  return out;
}

}  // namespace vem::studies
