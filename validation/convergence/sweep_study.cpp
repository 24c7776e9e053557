#include "sweep_study.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "json_reader.hpp"
#include "scene_json.hpp"

namespace vem::convergence {

using vem::protocol::InputError;
using vem::protocol::JsonReader;

namespace {


std::string label_of(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", x);
  return b;
}

// {"set": "/expansion/relaxation/length", "values": [...]}: one setting per value, the value
// written at that JSON pointer of the scene overrides.
void value_settings(JsonReader& s, const nlohmann::json& common, Sweep& sw) {
  const nlohmann::json* set = s.raw("set");
  const auto values = s.numbers("values", -1e300, 1e300);
  if (!set && values.empty()) return;
  if (!set || !set->is_string() || set->get<std::string>().empty() || set->get<std::string>()[0] != '/')
    s.fail("set", set ? vem::protocol::describe(*set) : "nothing", "a JSON pointer into the scene, e.g. \"/expansion/relaxation/length\"");
  if (values.empty()) s.fail("values", "nothing", "an array of the knob's values");
  for (double x : values) {
    Setting st;
    st.x = x;
    st.label = label_of(x);
    st.scene = common;
    const std::string ptr = set->get<std::string>();
    nlohmann::json patch = nlohmann::json::object();
    patch[nlohmann::json::json_pointer(ptr)] = x;
    st.scene.merge_patch(patch);
    sw.settings.push_back(std::move(st));
  }
}

}  // namespace

SweepStudy load_sweep_study(const std::string& path) {
  const nlohmann::json doc = vem::studies::read_study_json(path);
  SweepStudy st;
  st.file = path;
  JsonReader r(doc, path, "");
  st.name = r.text("study", "");
  if (st.name.empty()) r.fail("study", "nothing", "the study's name, e.g. \"error_vs_runtime\"");
  st.caption = r.text("caption", "");
  st.scene = vem::studies::scene_overrides(r, "scene");
  {
    const nlohmann::json* bases = r.raw("bases");
    if (!bases || !bases->is_object() || bases->empty())
      r.fail("bases", bases ? vem::protocol::describe(*bases) : "nothing", "an object of base scenes (name: {caption, scene})");
    JsonReader br(*bases, path, "/bases");
    for (auto it = bases->begin(); it != bases->end(); ++it) {
      JsonReader b = br.object(it.key());
      st.base_captions[it.key()] = b.text("caption", "");
      st.bases[it.key()] = vem::studies::scene_overrides(b, "scene");
      st.base_order.push_back(it.key());
      b.finish();
    }
  }
  const nlohmann::json* presets = r.raw("presets");
  if (!presets || !presets->is_object() || presets->empty())
    r.fail("presets", presets ? vem::protocol::describe(*presets) : "nothing", "an object of presets");
  JsonReader pr(*presets, path, "/presets");
  for (auto it = presets->begin(); it != presets->end(); ++it) {
    JsonReader p = pr.object(it.key());
    Preset ps;
    ps.note = p.text("note", "");
    ps.scene = vem::studies::scene_overrides(p, "scene");
    ps.seeds = vem::studies::read_seeds(p);
    if (ps.seeds.empty()) ps.seeds.push_back(1);
    const nlohmann::json* sweeps = p.raw("sweeps");
    if (!sweeps || !sweeps->is_array() || sweeps->empty())
      p.fail("sweeps", sweeps ? vem::protocol::describe(*sweeps) : "nothing", "an array of sweeps");
    for (std::size_t k = 0; k < sweeps->size(); ++k) {
      const std::string where = "/presets/" + it.key() + "/sweeps/" + std::to_string(k);
      if (!(*sweeps)[k].is_object()) p.fail("sweeps/" + std::to_string(k), vem::protocol::describe((*sweeps)[k]), "an object (a sweep)");
      JsonReader s((*sweeps)[k], path, where);
      Sweep sw;
      sw.name = s.text("name", "");
      if (sw.name.empty()) s.fail("name", "nothing", "the sweep's name");
      sw.knob = s.text("knob", "");
      if (const nlohmann::json* b = s.raw("bases")) {
        if (!b->is_array() || b->empty()) s.fail("bases", vem::protocol::describe(*b), "an array of base names");
        for (std::size_t i = 0; i < b->size(); ++i) {
          const auto& e = (*b)[i];
          if (!e.is_string() || !st.bases.count(e.get<std::string>())) {
            std::string names;
            for (const auto& n : st.base_order) names += (names.empty() ? "" : ", ") + n;
            s.fail("bases/" + std::to_string(i), vem::protocol::describe(e), "one of the bases: " + names);
          }
          sw.bases.push_back(e.get<std::string>());
        }
      } else {
        sw.bases = st.base_order;
      }
      sw.seeds = vem::studies::read_seeds(s);
      const nlohmann::json common = vem::studies::scene_overrides(s, "with");
      value_settings(s, common, sw);
      if (const nlohmann::json* extra = s.raw("extra")) {
        if (!extra->is_array()) s.fail("extra", vem::protocol::describe(*extra), "an array of {label, scene}");
        for (std::size_t i = 0; i < extra->size(); ++i) {
          if (!(*extra)[i].is_object()) s.fail("extra/" + std::to_string(i), vem::protocol::describe((*extra)[i]), "an object {label, scene}");
          JsonReader e((*extra)[i], path, where + "/extra/" + std::to_string(i));
          Setting set;
          set.label = e.text("label", "");
          if (set.label.empty()) e.fail("label", "nothing", "a label for the setting");
          if (e.has("x")) set.x = e.number("x", 0.0, -1e300, 1e300);
          set.scene = vem::studies::scene_overrides(e, "scene");
          e.finish();
          sw.settings.push_back(std::move(set));
        }
      }
      if (sw.settings.size() < 2) s.fail("values", std::to_string(sw.settings.size()) + " setting(s)", "at least two settings (values and extra)");
      std::set<std::string> labels;
      for (const auto& set : sw.settings)
        if (!labels.insert(set.label).second) s.fail("values", "the setting " + set.label + " twice", "distinct settings");
      auto label_key = [&](const std::string& key, bool required) {
        const nlohmann::json* v = s.raw(key);
        if (!v) {
          if (required) s.fail(key, "nothing", "the label or value of one of the sweep's settings");
          return std::string();
        }
        const std::string l = v->is_number() ? label_of(v->get<double>()) : v->is_string() ? v->get<std::string>() : "";
        if (!labels.count(l)) {
          std::string all;
          for (const auto& set : sw.settings) all += (all.empty() ? "" : ", ") + set.label;
          s.fail(key, vem::protocol::describe(*v), "one of the sweep's settings: " + all);
        }
        return l;
      };
      sw.reference = label_key("reference", true);
      sw.default_label = label_key("default", false);
      sw.extrapolate = s.boolean("extrapolate", false);
      s.finish();
      ps.sweeps.push_back(std::move(sw));
    }
    p.finish();
    st.presets[it.key()] = std::move(ps);
  }
  r.finish();
  return st;
}

std::vector<SettingCases> expand(const SweepStudy& study, const std::string& preset, const std::string& only) {
  const auto it = study.presets.find(preset);
  if (it == study.presets.end()) throw InputError(study.file + ": /presets: no preset \"" + preset + "\"");
  const Preset& p = it->second;
  std::vector<SettingCases> out;
  bool matched = only.empty();
  std::size_t index = 0;
  for (std::size_t w = 0; w < p.sweeps.size(); ++w) {
    const Sweep& sw = p.sweeps[w];
    if (!only.empty() && sw.name != only) continue;
    matched = true;
    for (const auto& base : sw.bases)
      for (std::size_t k = 0; k < sw.settings.size(); ++k) {
        SettingCases sc;
        sc.base = base;
        sc.sweep = sw.name;
        sc.sweep_index = w;
        sc.setting_index = k;
        for (std::uint64_t seed : sw.seeds.empty() ? p.seeds : sw.seeds) {
          nlohmann::json scene = study.scene;
          scene.merge_patch(study.bases.at(base));
          scene.merge_patch(p.scene);
          scene.merge_patch(sw.settings[k].scene);
          scene["seed"] = seed;
          vem::studies::Case c;
          c.figure = study.name + "/" + base + "/" + sw.name;
          c.case_index = index;
          c.seed = seed;
          c.label = sw.settings[k].label + ", seed " + std::to_string(seed);
          c.scene_json = scene;
          const std::string where = study.file + " (preset " + preset + ", base " + base + ", sweep " + sw.name +
                                    ", setting " + sw.settings[k].label + ")";
          c.scene = vem::protocol::parse_scene(scene, where).scene;
          c.scene_hash = vem::protocol::scene_hash(c.scene);
          sc.cases.push_back(std::move(c));
        }
        ++index;
        out.push_back(std::move(sc));
      }
  }
  if (!matched) {
    std::string names;
    for (const auto& sw : p.sweeps) names += (names.empty() ? "" : ", ") + sw.name;
    throw InputError(study.file + ": no sweep \"" + only + "\" in preset \"" + preset + "\" (sweeps: " + names + ")");
  }
  return out;
}

}  // namespace vem::convergence
