#include "error_table.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "analysis.hpp"

namespace vem::convergence {

namespace an = vem::analysis;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

an::Curve curve_of(const vem::studies::CaseResult& r) {
  an::Curve c;
  for (const auto& row : r.curve) {
    c.q.push_back(row.q);
    c.cn.push_back(row.cn);
  }
  return c;
}

std::array<double, kQuantities> point_values(const an::InflectionResult& inf, double phi_s, double n) {
  return {inf.q_i.value, inf.cn_i.value, inf.slope.value, an::phi_t(phi_s, inf.q_i.value, n)};
}

SettingResult analyse_setting(const Sweep& sw, const Setting& set, const std::string& base,
                              const std::vector<const vem::studies::CaseResult*>& runs, std::size_t resamples) {
  SettingResult s;
  s.base = base;
  s.sweep = sw.name;
  s.label = set.label;
  s.x = set.x;
  s.reference = set.label == sw.reference;
  s.is_default = set.label == sw.default_label;
  s.runs = runs.size();
  std::vector<an::Curve> curves;
  double wall = 0.0, t0 = 0.0;
  std::size_t cycles = 0;
  for (const auto* r : runs) {
    if (r->failed) {
      s.failures.push_back(r->c.label + ": " + r->failure);
      continue;
    }
    curves.push_back(curve_of(*r));
    wall += r->wall_time;
    for (const auto& row : r->curve)
      if (row.cycle > 0) {
        t0 += row.t0_spent;
        ++cycles;
      }
  }
  if (curves.empty()) {
    s.message = "no run finished";
    return s;
  }
  s.wall_per_run = wall / static_cast<double>(curves.size());
  s.t0_per_cycle = cycles ? t0 / static_cast<double>(cycles) : 0.0;
  const auto& scene = runs.front()->c.scene;
  const double phi_s = scene.structural.volume_fraction;
  const double n = static_cast<double>(scene.voids.count) / static_cast<double>(scene.structural.count);
  an::InflectionOptions opt;
  opt.bootstrap.resamples = resamples;
  an::InflectionResult inf;
  try {
    inf = an::analyze_inflection(curves, opt);
  } catch (const an::AnalysisError& e) {
    s.message = e.what();
    return s;
  }
  if (!inf.found) {
    s.message = inf.message;
    return s;
  }
  s.found = true;
  const an::Estimate phi = an::phi_t(phi_s, inf.q_i, n);
  s.q = {Value{inf.q_i.value, inf.q_i.se}, Value{inf.cn_i.value, inf.cn_i.se}, Value{inf.slope.value, inf.slope.se},
         Value{phi.value, phi.se}};
  // Per-seed values: the seed-to-seed scatter (the band below which extra accuracy buys nothing).
  std::array<std::vector<double>, kQuantities> per_seed;
  an::InflectionOptions one = opt;
  one.bootstrap.resamples = 0;
  for (const auto& c : curves) {
    try {
      const auto r = an::analyze_inflection({c}, one);
      if (!r.found) continue;
      const auto v = point_values(r, phi_s, n);
      for (std::size_t k = 0; k < kQuantities; ++k) per_seed[k].push_back(v[k]);
    } catch (const an::AnalysisError&) {
    }
  }
  for (std::size_t k = 0; k < kQuantities; ++k) {
    const auto& v = per_seed[k];
    if (v.size() < 2) {
      s.seed_sd[k] = kNaN;
      continue;
    }
    double mean = 0.0, ss = 0.0;
    for (double x : v) mean += x;
    mean /= static_cast<double>(v.size());
    for (double x : v) ss += (x - mean) * (x - mean);
    s.seed_sd[k] = std::sqrt(ss / static_cast<double>(v.size() - 1));
  }
  std::size_t capped = 0, upto = 0;
  for (const auto* r : runs)
    if (!r->failed)
      for (const auto& row : r->curve)
        if (row.cycle > 0 && row.q <= inf.q_i.value + 1e-12) {
          ++upto;
          if (row.cap_hit) ++capped;
        }
  s.cycles_capped_fraction = upto ? static_cast<double>(capped) / static_cast<double>(upto) : 0.0;
  return s;
}

Value combined_error(const Value& a, const Value& ref, bool same) {
  if (same) return {0.0, 0.0};
  const double ua = std::isfinite(a.u) ? a.u : 0.0, ur = std::isfinite(ref.u) ? ref.u : 0.0;
  return {a.value - ref.value, std::sqrt(ua * ua + ur * ur)};
}

Extrapolation extrapolate(const std::vector<SettingResult>& settings) {
  Extrapolation e;
  std::vector<const SettingResult*> pts;
  for (const auto& s : settings)
    if (s.found && s.x && *s.x > 0) pts.push_back(&s);
  std::sort(pts.begin(), pts.end(), [](auto* a, auto* b) { return *a->x < *b->x; });
  if (pts.size() < 3) return e;
  // The largest x only: the leading correction is all a two-parameter model can describe.
  const std::size_t keep = std::min<std::size_t>(4, pts.size());
  pts.erase(pts.begin(), pts.end() - static_cast<std::ptrdiff_t>(keep));
  e.attempted = true;
  e.points = keep;
  e.model = "a + b / x and a + b / sqrt(x), weighted least squares on the " + std::to_string(keep) + " largest x";
  for (std::size_t k = 0; k < kQuantities; ++k) {
    std::vector<double> t1, t2, y, u;
    for (const auto* p : pts) {
      t1.push_back(1.0 / *p->x);
      t2.push_back(1.0 / std::sqrt(*p->x));
      y.push_back(p->q[k].value);
      u.push_back(p->q[k].u);
    }
    double chi_1 = kNaN, chi_2 = kNaN;
    e.limit_inverse[k] = fit_intercept(t1, y, u, &chi_1);
    e.limit_inverse_sqrt[k] = fit_intercept(t2, y, u, &chi_2);
    e.chi2_dof_inverse[k] = chi_1;
    e.chi2_dof_inverse_sqrt[k] = chi_2;
    const double d = std::abs(e.limit_inverse[k].value - e.limit_inverse_sqrt[k].value);
    const double uc = std::hypot(e.limit_inverse[k].u, e.limit_inverse_sqrt[k].u);
    // A limit needs both models to describe the data (chi^2 per degree of freedom below
    // kMaxChi2Dof: the leading correction is all there is at these x) and to agree.
    const bool fits = !(chi_1 > kMaxChi2Dof) && !(chi_2 > kMaxChi2Dof);
    e.models_agree[k] = fits && std::isfinite(d) && d <= 2.0 * uc;
  }
  return e;
}

}  // namespace

Value fit_intercept(const std::vector<double>& t, const std::vector<double>& y, const std::vector<double>& u,
                    double* chi2_dof) {
  const std::size_t n = t.size();
  if (chi2_dof) *chi2_dof = kNaN;
  if (n < 2 || y.size() != n || u.size() != n) return {};
  bool weighted = true;
  for (double x : u)
    if (!(std::isfinite(x) && x > 0)) weighted = false;
  double sw = 0, st = 0, sy = 0, stt = 0, sty = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = weighted ? 1.0 / (u[i] * u[i]) : 1.0;
    sw += w;
    st += w * t[i];
    sy += w * y[i];
    stt += w * t[i] * t[i];
    sty += w * t[i] * y[i];
  }
  const double det = sw * stt - st * st;
  if (!(std::abs(det) > 0)) return {};
  const double a = (stt * sy - st * sty) / det, b = (sw * sty - st * sy) / det;
  double var_a = stt / det;  // weighted: the covariance of the fit
  double chi2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = weighted ? 1.0 / (u[i] * u[i]) : 1.0;
    chi2 += w * (y[i] - a - b * t[i]) * (y[i] - a - b * t[i]);
  }
  // Scatter beyond the stated uncertainties (or no uncertainties): scale by the residuals.
  if (n > 2) {
    const double scale = chi2 / static_cast<double>(n - 2);
    if (chi2_dof && weighted) *chi2_dof = scale;
    if (!weighted || scale > 1.0) var_a *= scale;
  } else if (!weighted) {
    var_a = kNaN;
  }
  return {a, std::sqrt(var_a)};
}

std::string find_knee(const std::vector<SettingResult>& settings, const std::array<double, kQuantities>& band,
                      std::string& reason) {
  const SettingResult* best = nullptr;
  for (const auto& s : settings) {
    if (!s.found || !s.failures.empty()) continue;
    bool inside = true;
    for (std::size_t k = 0; k < kQuantities; ++k)
      if (!(std::abs(s.error[k].value) <= band[k])) inside = false;
    if (!inside) continue;
    if (!best || s.wall_per_run < best->wall_per_run) best = &s;
  }
  if (!best) {
    reason = "no setting has every error inside the seed-to-seed band";
    return "";
  }
  std::ostringstream o;
  o << "cheapest setting with |error| <= the seed-to-seed band for q_i, CN_i, slope and Phi_T,i ("
    << best->wall_per_run << " s per run)";
  reason = o.str();
  return best->label;
}

std::vector<BaseResult> analyse(const SweepStudy& study, const std::string& preset,
                                const std::vector<SettingCases>& settings,
                                const std::vector<vem::studies::CaseResult>& results, std::size_t resamples) {
  const Preset& p = study.presets.at(preset);
  std::vector<BaseResult> out;
  std::size_t cursor = 0;
  auto base_of = [&](const std::string& name) -> BaseResult& {
    for (auto& b : out)
      if (b.base == name) return b;
    BaseResult b;
    b.base = name;
    b.caption = study.base_captions.count(name) ? study.base_captions.at(name) : "";
    b.band.fill(kNaN);
    out.push_back(b);
    return out.back();
  };
  for (const auto& sc : settings) {
    std::vector<const vem::studies::CaseResult*> runs;
    for (std::size_t k = 0; k < sc.cases.size(); ++k) runs.push_back(&results.at(cursor++));
    const Sweep& sw = p.sweeps.at(sc.sweep_index);
    BaseResult& b = base_of(sc.base);
    if (b.sweeps.empty() || b.sweeps.back().sweep != sw.name) {
      SweepResult r;
      r.base = sc.base;
      r.sweep = sw.name;
      r.knob = sw.knob;
      r.reference = sw.reference;
      r.default_label = sw.default_label;
      b.sweeps.push_back(r);
    }
    b.sweeps.back().settings.push_back(analyse_setting(sw, sw.settings.at(sc.setting_index), sc.base, runs, resamples));
  }
  for (auto& b : out) {
    // The band: seed-to-seed scatter at the scene defaults (the setting every sweep shares);
    // the first sweep that has a default setting with a finite scatter gives it.
    for (const auto& sw : b.sweeps) {
      for (const auto& s : sw.settings)
        if (s.is_default && s.found && std::isfinite(s.seed_sd[0])) {
          b.band = s.seed_sd;
          b.band_from = sw.sweep + " / " + s.label;
          break;
        }
      if (!b.band_from.empty()) break;
    }
    for (auto& sw : b.sweeps) {
      const SettingResult* ref = nullptr;
      for (const auto& s : sw.settings)
        if (s.reference) ref = &s;
      for (auto& s : sw.settings)
        for (std::size_t k = 0; k < kQuantities; ++k)
          s.error[k] = ref && ref->found && s.found ? combined_error(s.q[k], ref->q[k], &s == ref) : Value{};
      sw.knee = find_knee(sw.settings, b.band, sw.knee_reason);
      for (const auto& s : sw.settings)
        if (s.is_default && s.found) {
          bool inside = true;
          for (std::size_t k = 0; k < kQuantities; ++k)
            if (!(std::abs(s.error[k].value) <= b.band[k])) inside = false;
          sw.default_inside_band = inside;
        }
      const Sweep* spec = nullptr;
      for (const auto& x : p.sweeps)
        if (x.name == sw.sweep) spec = &x;
      if (spec && spec->extrapolate) sw.extrapolation = extrapolate(sw.settings);
    }
  }
  return out;
}

}  // namespace vem::convergence
