#pragma once
// Helpers of the stability suite: an extreme scene (small base + overrides) run through the `vem`
// binary with a wall-clock limit, its curve read back from curve.csv, and the checks every
// finished run must pass.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "run_child.hpp"
#include "scene_json.hpp"
#include "snapshot_io.hpp"

namespace vem::testing {

// The base of every extreme scene: N_S 300, n 0.5, Phi_S 0.4, the paper's materials and damping,
// our default relaxation, q_max 1.4 (past stage III: the energy rule ends these runs near q 1.2).
inline nlohmann::json base_scene() {
  return {{"structural", {{"count", 300}, {"volume_fraction", 0.4}}},
          {"voids", {{"count", 150}}},
          // The adaptive relaxation (the default when the suite was written): the suite checks
          // the engine's limits, not converged curves, and a fixed 1e4 t0 per cycle would cost 28x.
          {"expansion", {{"q_max", 1.4}, {"relaxation", {{"mode", "adaptive"}}}}},
          {"record", {{"positions", false}, {"snapshots", {{"at_inflection", false}}}}},
          {"seed", 1}};
}

struct Curve {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;  // as written
  std::vector<double> col(const std::string& name) const {
    std::vector<double> v;
    std::size_t k = 0;
    while (k < columns.size() && columns[k] != name) ++k;
    for (const auto& r : rows) v.push_back(k < r.size() ? std::strtod(r[k].c_str(), nullptr) : NAN);
    return v;
  }
};

inline Curve read_curve_csv(const std::string& path) {
  Curve c;
  std::ifstream in(path);
  std::string line;
  auto split = [](const std::string& s) {
    std::vector<std::string> f;
    std::stringstream ss(s);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    return f;
  };
  if (std::getline(in, line)) c.columns = split(line);
  while (std::getline(in, line)) c.rows.push_back(split(line));
  return c;
}

struct Extreme {
  std::string name, dir;
  nlohmann::json scene_json;
  vem::protocol::Scene scene;
  ChildResult child;
  Curve curve;
  nlohmann::json run_json;
};

inline Extreme run_extreme(const std::string& name, const nlohmann::json& overrides, double limit_s) {
  Extreme e;
  e.name = name;
  e.dir = scratch("stability_" + name);
  e.scene_json = base_scene();
  e.scene_json.merge_patch(overrides);
  const std::string scene_file = e.dir + "/scene.in.json";
  std::ofstream(scene_file) << e.scene_json.dump(2) << "\n";
  try {
    e.scene = vem::protocol::parse_scene(e.scene_json, scene_file).scene;
  } catch (const std::exception&) {
    // refused at parse time: the binary must say so too
  }
  const std::string out = e.dir + "/run";
  e.child = run_child({VEM_BINARY, "run", scene_file, "-o", out, "--force", "-j", "1", "--quiet"}, e.dir + "/vem",
                      limit_s);
  e.curve = read_curve_csv(out + "/curve.csv");
  std::ifstream rj(out + "/run.json");
  if (rj) {
    try {
      e.run_json = nlohmann::json::parse(rj);
    } catch (...) {
    }
  }
  std::printf("[stability] %-22s exit %d in %.1f s, peak RSS %.1f MB, %zu rows%s\n", name.c_str(),
              e.child.exit_code, e.child.wall_s, e.child.max_rss_kb / 1024.0, e.curve.rows.size(),
              e.child.timed_out ? " (KILLED at the time limit)" : "");
  ::testing::Test::RecordProperty("wall_s", std::to_string(e.child.wall_s));
  ::testing::Test::RecordProperty("max_rss_kb", std::to_string(e.child.max_rss_kb));
  return e;
}

// Limits a finished run must stay within.
struct Limits {
  double strain_energy_dimless = 0.05;  // E / (N k_nS r_S^2)
  double max_overlap_ratio = 1.0;       // largest overlap of any contact / r_S (curve column)
  double ss_overlap_ratio = 0.2;        // largest structural-structural overlap / r_S, final state
};

// Largest overlap between two structural particles of a snapshot, in r_S.
inline double structural_overlap(const std::string& data_file) {
  const auto s = vem::protocol::read_lammps_data(data_file);
  double r_s = 0, best = -1e300;
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < s.position.size(); ++i)
    if (s.species[i] == 0) {
      idx.push_back(i);
      r_s = s.radius[i];
    }
  for (std::size_t a = 0; a < idx.size(); ++a)
    for (std::size_t b = a + 1; b < idx.size(); ++b) {
      const auto d = s.box.min_image(s.position[idx[a]] - s.position[idx[b]]);
      best = std::max(best, s.radius[idx[a]] + s.radius[idx[b]] - std::sqrt(dot(d, d)));
    }
  return best / r_s;
}

// A finished run: exit 0, status finished, every number of every row finite, kinetic energy
// below the blow-up bound, and the stated limits.
inline void expect_finished_within(const Extreme& e, const Limits& lim) {
  ASSERT_FALSE(e.child.timed_out) << e.name << ": did not finish in time";
  ASSERT_EQ(e.child.exit_code, 0) << e.name << ": " << e.child.err;
  EXPECT_EQ(e.run_json.value("status", ""), "finished");
  ASSERT_GE(e.curve.rows.size(), 2u);
  const std::size_t stop_col = 19;  // the only text column
  ASSERT_EQ(e.curve.columns.at(stop_col), "stop");
  for (std::size_t k = 0; k < e.curve.rows.size(); ++k) {
    const auto& r = e.curve.rows[k];
    ASSERT_EQ(r.size(), e.curve.columns.size()) << e.name << " row " << k;
    for (std::size_t c = 0; c < r.size(); ++c) {
      if (c == stop_col) continue;
      char* end = nullptr;
      const double x = std::strtod(r[c].c_str(), &end);
      ASSERT_TRUE(end && *end == 0 && std::isfinite(x))
          << e.name << " row " << k << " column " << e.curve.columns[c] << " = " << r[c];
    }
  }
  const auto& s = e.scene;
  const double n_total = static_cast<double>(s.structural.count + s.voids.count);
  const double ke_bound = s.blowup_energy * n_total * s.structural.material.k_n * s.structural.radius * s.structural.radius;
  double e_max = 0, ov_max = 0, ke_max = 0;
  for (double x : e.curve.col("strain_energy_dimless")) e_max = std::max(e_max, x);
  for (double x : e.curve.col("max_overlap_ratio")) ov_max = std::max(ov_max, x);
  for (double x : e.curve.col("kinetic_energy")) ke_max = std::max(ke_max, x);
  for (double x : e.curve.col("cn")) {
    EXPECT_GE(x, 0.0);
    EXPECT_LE(x, 12.5);
  }
  for (double x : e.curve.col("dt")) EXPECT_GT(x, 0.0);
  EXPECT_LT(ke_max, ke_bound) << e.name;
  EXPECT_LE(e_max, lim.strain_energy_dimless) << e.name << ": strain energy (dimensionless)";
  EXPECT_LE(ov_max, lim.max_overlap_ratio) << e.name << ": largest overlap / r_S";
  const double ss = structural_overlap(e.dir + "/run/snapshots/final.data");
  EXPECT_LE(ss, lim.ss_overlap_ratio) << e.name << ": structural-structural overlap / r_S";
  std::printf("[stability] %-22s finished: max E/(N k r^2) %.3g, max overlap %.3f r_S, S-S overlap %.3f r_S, "
              "KE max %.2g of the bound, %d capped cycles\n",
              e.name.c_str(), e_max, ov_max, ss, ke_max / ke_bound,
              [&] { int n = 0; for (double x : e.curve.col("cap_hit")) n += x > 0.5; return n; }());
  ::testing::Test::RecordProperty("max_strain_energy_dimless", std::to_string(e_max));
  ::testing::Test::RecordProperty("max_overlap_ratio", std::to_string(ov_max));
  ::testing::Test::RecordProperty("ss_overlap_ratio", std::to_string(ss));
}

// A refusal: the exit code and every expected piece of the message.
inline void expect_refused(const Extreme& e, int exit_code, const std::vector<std::string>& says) {
  ASSERT_FALSE(e.child.timed_out) << e.name << ": hung instead of refusing";
  EXPECT_EQ(e.child.exit_code, exit_code) << e.name << ": " << e.child.err;
  for (const auto& s : says) EXPECT_NE(e.child.err.find(s), std::string::npos) << e.name << ": missing \"" << s << "\" in: " << e.child.err;
  // Whatever curve was written is not garbage.
  for (std::size_t k = 0; k < e.curve.rows.size(); ++k)
    for (const auto& f : e.curve.rows[k]) {
      EXPECT_EQ(f.find("nan"), std::string::npos) << e.name << " row " << k;
      EXPECT_EQ(f.find("inf"), std::string::npos) << e.name << " row " << k;
    }
}

}  // namespace vem::testing
