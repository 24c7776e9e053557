#pragma once
// From the runs of an error-against-run-time study to its table: per setting the inflection
// (q_i, CN_i, max slope, Phi_T,i) with its bootstrap uncertainty over seeds and the seed-to-seed
// scatter, the run time it cost, its error against the sweep's tightest setting, the knee (the
// cheapest setting whose error is inside the seed-to-seed band for every quantity), and, where
// the knob allows it, the extrapolation of the values to an infinite knob.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "case_runner.hpp"
#include "sweep_study.hpp"

namespace vem::convergence {

inline constexpr std::size_t kQuantities = 4;
inline constexpr std::array<const char*, kQuantities> kQuantityNames = {"q_i", "CN_i", "dCN/dq|_i", "Phi_T,i"};
inline constexpr std::array<const char*, kQuantities> kQuantityKeys = {"q_i", "cn_i", "slope", "phi_t_i"};

struct Value {
  double value = 0.0 / 0.0;
  double u = 0.0 / 0.0;  // standard uncertainty (bootstrap over seeds; NaN with one seed)
};

struct SettingResult {
  std::string base, sweep, label;
  std::optional<double> x;
  bool reference = false, is_default = false;
  std::size_t runs = 0;
  std::vector<std::string> failures;     // runs that stopped, with their diagnostic
  bool found = false;                    // inflection found on all seeds
  std::string message;
  double wall_per_run = 0.0;             // s, mean over the seeds
  double cycles_capped_fraction = 0.0;   // cycles up to q_i whose relaxation hit its cap
  double t0_per_cycle = 0.0;             // mean relaxation length actually spent per cycle (t0)
  std::array<Value, kQuantities> q;      // q_i, CN_i, slope, Phi_T,i on all seeds
  std::array<double, kQuantities> seed_sd{};  // standard deviation of the per-seed values
  std::array<Value, kQuantities> error;  // value - reference's value, u combined
};

struct Extrapolation {
  bool attempted = false;
  std::string model;                     // "a + b / x" and "a + b / sqrt(x)", fitted to the largest x
  std::size_t points = 0;
  std::array<Value, kQuantities> limit_inverse, limit_inverse_sqrt;
  std::array<double, kQuantities> chi2_dof_inverse{}, chi2_dof_inverse_sqrt{};
  // Both models fit (chi^2/dof <= kMaxChi2Dof) and their limits are within 2 combined sigma.
  std::array<bool, kQuantities> models_agree{};
};

struct SweepResult {
  std::string base, sweep, knob;
  std::vector<SettingResult> settings;   // in the study's order
  std::string reference, default_label;
  std::string knee;                      // label; empty when no setting is inside the band
  std::string knee_reason;
  bool default_inside_band = false;
  Extrapolation extrapolation;
};

struct BaseResult {
  std::string base, caption;
  std::array<double, kQuantities> band{};  // seed-to-seed sd at the scene defaults (NaN: unknown)
  std::string band_from;                   // which setting gave the band
  std::vector<SweepResult> sweeps;
};

// Groups the runs by (base, sweep, setting) and analyses each group.
std::vector<BaseResult> analyse(const SweepStudy& study, const std::string& preset,
                                const std::vector<SettingCases>& settings,
                                const std::vector<vem::studies::CaseResult>& results, std::size_t resamples);

// Cheapest setting whose |error| <= band for every quantity (the reference always qualifies);
// exposed for tests. Settings without a result are skipped.
std::string find_knee(const std::vector<SettingResult>& settings, const std::array<double, kQuantities>& band,
                      std::string& reason);

// Weighted least squares of y = a + b t; returns a with its standard uncertainty (exposed for
// tests). With u all NaN or zero the fit is unweighted and u(a) comes from the residuals.
// chi2_dof (weighted fits with more than two points): chi^2 per degree of freedom.
Value fit_intercept(const std::vector<double>& t, const std::vector<double>& y, const std::vector<double>& u,
                    double* chi2_dof = nullptr);

// Above this chi^2 per degree of freedom a two-parameter model does not describe the approach
// (with 2 degrees of freedom, chi^2/dof > 3 has a probability of 5 % for a correct model).
inline constexpr double kMaxChi2Dof = 3.0;

}  // namespace vem::convergence
