#include "cycle_record.hpp"

#include <cstdio>

namespace vem::protocol {

const std::vector<std::string>& csv_columns() {
  static const std::vector<std::string> cols = {
      "cycle", "q", "cn", "phi_t_nominal", "phi_t_actual", "strain_energy", "strain_energy_dimless",
      "kinetic_energy", "unbalanced_force_ratio", "max_overlap_ratio", "contacts_ss", "contacts_sv",
      "contacts_vv", "mechanical_cn", "non_rattlers", "virial_pressure", "steps", "t0_spent",
      "cap_hit", "stop", "dt", "stiffness_flags", "wall_time"};
  return cols;
}

namespace {
std::string g(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}
}  // namespace

std::string csv_row(const CycleRecord& r) {
  std::string s;
  auto add = [&](const std::string& v) { s += (s.empty() ? "" : ",") + v; };
  add(std::to_string(r.cycle));
  add(g(r.q));
  add(g(r.cn));
  add(g(r.phi_t_nominal));
  add(g(r.phi_t_actual));
  add(g(r.strain_energy));
  add(g(r.strain_energy_dimless));
  add(g(r.kinetic_energy));
  add(g(r.unbalanced_force_ratio));
  add(g(r.max_overlap_ratio));
  add(std::to_string(r.contacts_ss));
  add(std::to_string(r.contacts_sv));
  add(std::to_string(r.contacts_vv));
  add(g(r.mechanical_cn));
  add(std::to_string(r.non_rattlers));
  add(g(r.virial_pressure));
  add(std::to_string(r.steps));
  add(g(r.t0_spent));
  add(r.cap_hit ? "1" : "0");
  add(r.stop);
  add(g(r.dt));
  add(std::to_string(r.stiffness_flags));
  add(g(r.wall_time));
  return s;
}

nlohmann::json to_json(const CycleRecord& r) {
  return {{"cycle", r.cycle}, {"q", r.q}, {"cn", r.cn}, {"phi_t_nominal", r.phi_t_nominal},
          {"phi_t_actual", r.phi_t_actual}, {"strain_energy", r.strain_energy},
          {"strain_energy_dimless", r.strain_energy_dimless}, {"kinetic_energy", r.kinetic_energy},
          {"unbalanced_force_ratio", r.unbalanced_force_ratio},
          {"max_overlap_ratio", r.max_overlap_ratio}, {"contacts_ss", r.contacts_ss},
          {"contacts_sv", r.contacts_sv}, {"contacts_vv", r.contacts_vv},
          {"mechanical_cn", r.mechanical_cn}, {"non_rattlers", r.non_rattlers},
          {"virial_pressure", r.virial_pressure}, {"steps", r.steps}, {"t0_spent", r.t0_spent},
          {"cap_hit", r.cap_hit}, {"stop", r.stop}, {"dt", r.dt},
          {"stiffness_flags", r.stiffness_flags}, {"wall_time", r.wall_time}};
}

CycleRecord record_from_json(const nlohmann::json& j) {
  CycleRecord r;
  r.cycle = j.at("cycle").get<int>();
  r.q = j.at("q").get<double>();
  r.cn = j.at("cn").get<double>();
  r.phi_t_nominal = j.at("phi_t_nominal").get<double>();
  r.phi_t_actual = j.at("phi_t_actual").get<double>();
  r.strain_energy = j.at("strain_energy").get<double>();
  r.strain_energy_dimless = j.at("strain_energy_dimless").get<double>();
  r.kinetic_energy = j.at("kinetic_energy").get<double>();
  r.unbalanced_force_ratio = j.at("unbalanced_force_ratio").get<double>();
  r.max_overlap_ratio = j.at("max_overlap_ratio").get<double>();
  r.contacts_ss = j.at("contacts_ss").get<std::uint64_t>();
  r.contacts_sv = j.at("contacts_sv").get<std::uint64_t>();
  r.contacts_vv = j.at("contacts_vv").get<std::uint64_t>();
  r.mechanical_cn = j.at("mechanical_cn").get<double>();
  r.non_rattlers = j.at("non_rattlers").get<std::uint64_t>();
  r.virial_pressure = j.at("virial_pressure").get<double>();
  r.steps = j.at("steps").get<std::uint64_t>();
  r.t0_spent = j.at("t0_spent").get<double>();
  r.cap_hit = j.at("cap_hit").get<bool>();
  r.stop = j.at("stop").get<std::string>();
  r.dt = j.at("dt").get<double>();
  r.stiffness_flags = j.at("stiffness_flags").get<std::uint64_t>();
  r.wall_time = j.at("wall_time").get<double>();
  return r;
}

}  // namespace vem::protocol
