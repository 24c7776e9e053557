#include "figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

#include "analysis.hpp"
#include "laws.hpp"

namespace vem::reproduce {

namespace an = vem::analysis;
namespace fs = std::filesystem;
using vem::studies::CaseResult;

namespace {

std::string g(double x, int digits = 6) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, x);
  return b;
}

// The runs of one case (all its seeds).
struct Group {
  std::vector<const CaseResult*> runs;
  const vem::protocol::Scene& scene() const { return runs.front()->c.scene; }
  double n() const { return static_cast<double>(scene().voids.count) / static_cast<double>(scene().structural.count); }
  double phi_s() const { return scene().structural.volume_fraction; }
  double k_ratio() const { return scene().voids.material.k_n / scene().structural.material.k_n; }
  std::vector<an::Curve> curves() const {
    std::vector<an::Curve> out;
    for (const auto* r : runs) {
      an::Curve c;
      for (const auto& row : r->curve) {
        c.q.push_back(row.q);
        c.cn.push_back(row.cn);
      }
      out.push_back(std::move(c));
    }
    return out;
  }
  // Cycles at or before q whose relaxation hit its cap, over all seeds.
  std::size_t capped_before(double q) const {
    std::size_t k = 0;
    for (const auto* r : runs)
      for (const auto& row : r->curve)
        if (row.q <= q + 1e-12 && row.cap_hit) ++k;
    return k;
  }
  double wall() const {
    double w = 0;
    for (const auto* r : runs) w += r->wall_time;
    return w;
  }
};

std::vector<Group> groups_of(const std::vector<CaseResult>& results) {
  std::map<std::size_t, Group> by_case;
  for (const auto& r : results) by_case[r.c.case_index].runs.push_back(&r);
  std::vector<Group> out;
  for (auto& [k, grp] : by_case) out.push_back(grp);
  return out;
}

struct GroupInflection {
  an::InflectionResult inf;
  an::Estimate phi_t_i;
  std::size_t capped = 0;
};

GroupInflection inflection_of(const Group& grp, const DeriveOptions& o) {
  an::InflectionOptions opt;
  opt.bootstrap.resamples = o.resamples;
  GroupInflection gi;
  gi.inf = an::analyze_inflection(grp.curves(), opt);
  if (gi.inf.found) {
    gi.phi_t_i = an::phi_t(grp.phi_s(), gi.inf.q_i, grp.n());
    gi.capped = grp.capped_before(gi.inf.q_i.value);
  }
  return gi;
}

// Mean over groups and its standard uncertainty: the spread between groups / sqrt(G) when there
// are several, else the one group's bootstrap se.
std::pair<double, double> mean_and_u(const std::vector<double>& v, const std::vector<double>& se) {
  const double g_count = static_cast<double>(v.size());
  if (v.empty()) return {NAN, NAN};
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / g_count;
  if (v.size() == 1) return {mean, se.empty() ? NAN : se[0]};
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return {mean, std::sqrt(ss / (g_count - 1)) / std::sqrt(g_count)};
}

// Mean curve of a group on the rows all its seeds share (identical q grids by construction).
std::string mean_curve_csv(const Group& grp) {
  std::size_t rows = SIZE_MAX;
  for (const auto* r : grp.runs) rows = std::min(rows, r->curve.size());
  std::ostringstream o;
  o << "q,cn_mean,cn_sd,phi_t_nominal";
  for (std::size_t s = 0; s < grp.runs.size(); ++s) o << ",cn_seed" << grp.runs[s]->c.seed;
  o << "\n";
  for (std::size_t k = 0; k < rows; ++k) {
    double sum = 0, ss = 0;
    for (const auto* r : grp.runs) sum += r->curve[k].cn;
    const double mean = sum / static_cast<double>(grp.runs.size());
    for (const auto* r : grp.runs) ss += (r->curve[k].cn - mean) * (r->curve[k].cn - mean);
    const double sd = grp.runs.size() > 1 ? std::sqrt(ss / static_cast<double>(grp.runs.size() - 1)) : 0.0;
    o << g(grp.runs[0]->curve[k].q) << "," << g(mean) << "," << g(sd) << "," << g(grp.runs[0]->curve[k].phi_t_nominal);
    for (const auto* r : grp.runs) o << "," << g(r->curve[k].cn);
    o << "\n";
  }
  return o.str();
}

std::string estimator_note(const GroupInflection& gi) {
  const auto& i = gi.inf;
  std::ostringstream o;
  o << "estimators (q_i / slope): P-spline " << g(i.pspline.q_i, 4) << " / " << g(i.pspline.slope, 4)
    << ", P-spline at the CV lambda " << g(i.pspline_cv.q_i, 4) << " / " << g(i.pspline_cv.slope, 4) << ", sigmoid "
    << g(i.sigmoid.q_i, 4) << " / " << g(i.sigmoid.slope, 4) << ", local linear " << g(i.local_linear.q_i, 4) << " / "
    << g(i.local_linear.slope, 4) << ", adjacent differences " << g(i.difference.q_i, 4) << " / "
    << g(i.difference.slope, 4);
  return o.str();
}

const char* kStyle =
    "set datafile separator ','\nset key top left\nset grid\n";

// fig1: CN(q) with its inflection.
// The structures one run wrote (snapshots/*.data: LAMMPS data files, lengths in m), to be copied
// into the figure's folder as snapshots/seed-N/: the packing a user can look at and reuse beside
// its curve. One seed is enough to show; the others stay in the run folders.
void choose_snapshots(const CaseResult& run, FigureResult& f) {
  const fs::path dir = fs::path(run.dir) / "snapshots";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && e.path().extension() == ".data") names.push_back(e.path().filename().string());
  if (names.empty()) return;
  std::sort(names.begin(), names.end());
  const std::string to = "snapshots/seed-" + std::to_string(run.c.seed) + "/";
  std::string list;
  for (const auto& n : names) {
    f.copies[to + n] = (dir / n).string();
    list += (list.empty() ? "" : ", ") + n;
  }
  f.notes.push_back("structures of seed " + std::to_string(run.c.seed) + " (LAMMPS data files, lengths in m): `" +
                    f.figure + "/" + to + "` " + list);
}

FigureResult cn_curve(const std::vector<CaseResult>& runs, const PublishedValues& p, const DeriveOptions& o) {
  FigureResult f;
  const auto groups = groups_of(runs);
  const Group& grp = groups.front();
  f.tables["curve.csv"] = mean_curve_csv(grp);
  const auto gi = inflection_of(grp, o);
  const double n = grp.n();
  std::ostringstream gp;
  gp << kStyle << "set xlabel 'q = r_V / r_S'\nset ylabel 'CN'\n";
  if (gi.inf.found) {
    gp << "set arrow from " << gi.inf.q_i.value << ", graph 0 to " << gi.inf.q_i.value
       << ", graph 1 nohead dt 2 lc rgb 'gray40'\n";
    gp << "set label 'q_i = " << g(gi.inf.q_i.value, 3) << "' at " << gi.inf.q_i.value << ", graph 0.95 offset 1,0\n";
  }
  gp << "plot ";
  for (std::size_t s = 0; s < grp.runs.size(); ++s)
    gp << "'curve.csv' using 1:" << 5 + s << " with lines lw 1 lc rgb '#a0a0c0' title '" << (s == 0 ? "seeds" : "")
       << "', ";
  gp << "'curve.csv' using 1:2 with lines lw 3 lc rgb '#1f3fbf' title 'mean of " << grp.runs.size() << " seeds'\n";
  f.gnuplot = gp.str();
  if (!gi.inf.found) {
    f.notes.push_back("no inflection found: " + gi.inf.message);
    f.laws.push_back({"CN(q) has an inflection", false, gi.inf.message});
    return f;
  }
  f.notes.push_back("inflection: q_i " + g(gi.inf.q_i.value, 4) + " +- " + g(gi.inf.q_i.se, 2) + ", CN_i " +
                    g(gi.inf.cn_i.value, 4) + " +- " + g(gi.inf.cn_i.se, 2) + ", dCN/dq|_i " + g(gi.inf.slope.value, 4) +
                    " +- " + g(gi.inf.slope.se, 2) + ", Phi_T,i " + g(gi.phi_t_i.value, 4) + " +- " + g(gi.phi_t_i.se, 2));
  f.notes.push_back(estimator_note(gi));
  const double scale = std::cbrt(n);
  f.comparisons.push_back(compare(p, {"q_i_n13", gi.inf.q_i.value * scale, gi.inf.q_i.se * scale,
                                      "this figure's case alone (n " + g(n, 3) + ")"}));
  f.comparisons.push_back(compare(p, {"phi_t_i_n", gi.phi_t_i.value, gi.phi_t_i.se, "this figure's case alone"}));
  for (auto& law : three_stage_laws(grp.curves(), n, gi.inf.q_i.value, gi.inf.slope.value)) f.laws.push_back(law);
  if (gi.capped)
    f.notes.push_back(std::to_string(gi.capped) + " cycle(s) up to q_i hit the relaxation cap (not converged there)");
  return f;
}

struct InflectionRow {
  const Group* grp;
  GroupInflection gi;
};

std::vector<InflectionRow> inflections(const std::vector<Group>& groups, const DeriveOptions& o) {
  std::vector<InflectionRow> rows;
  for (const auto& grp : groups) rows.push_back({&grp, inflection_of(grp, o)});
  return rows;
}

std::string inflection_table(const std::vector<InflectionRow>& rows) {
  std::ostringstream o;
  o << "N_S,N_V,n,phi_s,K_n,q_i,q_i_se,cn_i,cn_i_se,slope,slope_se,phi_t_i,phi_t_i_se,q_i_n13,slope_n13,capped_cycles,seeds\n";
  for (const auto& r : rows) {
    const auto& s = r.grp->scene();
    const double n = r.grp->n(), c = std::cbrt(n);
    const auto& i = r.gi.inf;
    o << s.structural.count << "," << s.voids.count << "," << g(n) << "," << g(r.grp->phi_s()) << "," << g(r.grp->k_ratio())
      << "," << g(i.q_i.value) << "," << g(i.q_i.se) << "," << g(i.cn_i.value) << "," << g(i.cn_i.se) << ","
      << g(i.slope.value) << "," << g(i.slope.se) << "," << g(r.gi.phi_t_i.value) << "," << g(r.gi.phi_t_i.se) << ","
      << g(i.q_i.value * c) << "," << g(i.slope.value * c) << "," << r.gi.capped << "," << r.grp->runs.size() << "\n";
  }
  return o.str();
}

// fig2: q_i n^(1/3) and dCN/dq|_i n^(1/3) against n.
FigureResult inflection_vs_n(const std::vector<CaseResult>& runs, const PublishedValues& p, const DeriveOptions& o) {
  FigureResult f;
  const auto groups = groups_of(runs);
  const auto rows = inflections(groups, o);
  f.tables["inflection.csv"] = inflection_table(rows);
  std::vector<double> n, q, q13, q13_se, s13, s13_se, slope, phi, phi_se;
  for (const auto& r : rows) {
    if (!r.gi.inf.found) {
      f.notes.push_back("no inflection for N_S " + std::to_string(r.grp->scene().structural.count) + ", N_V " +
                        std::to_string(r.grp->scene().voids.count) + ": " + r.gi.inf.message);
      continue;
    }
    const double c = std::cbrt(r.grp->n());
    n.push_back(r.grp->n());
    q.push_back(r.gi.inf.q_i.value);
    q13.push_back(r.gi.inf.q_i.value * c);
    q13_se.push_back(r.gi.inf.q_i.se * c);
    s13.push_back(r.gi.inf.slope.value * c);
    s13_se.push_back(r.gi.inf.slope.se * c);
    slope.push_back(r.gi.inf.slope.value);
    phi.push_back(r.gi.phi_t_i.value);
    phi_se.push_back(r.gi.phi_t_i.se);
    if (r.gi.capped)
      f.notes.push_back("n " + g(r.grp->n(), 3) + ": " + std::to_string(r.gi.capped) +
                        " cycle(s) up to q_i hit the relaxation cap (not converged there)");
  }
  const auto [m13, u13] = mean_and_u(q13, q13_se);
  const auto [ms13, us13] = mean_and_u(s13, s13_se);
  const auto [mphi, uphi] = mean_and_u(phi, phi_se);
  const std::string over = "mean over " + std::to_string(q13.size()) + " (N_S, N_V) cases, uncertainty their spread / sqrt(cases)";
  f.comparisons.push_back(compare(p, {"q_i_n13", m13, u13, over}));
  f.comparisons.push_back(compare(p, {"slope_n13", ms13, us13, over}));
  f.comparisons.push_back(compare(p, {"phi_t_i_n", mphi, uphi, over}));
  if (n.size() >= 3) {
    const auto fs = an::fit_power(n, slope);
    f.comparisons.push_back(compare(p, {"slope_exponent_n", fs.b, fs.b_se,
                                        "power-law fit of dCN/dq|_i vs n, R^2 " + g(fs.r2, 3) + " (linear scale)"}));
    f.notes.push_back("Eq. 8's normalisation: dCN/dq|_i ~ n^" + g(fs.b, 3) + " +- " + g(fs.b_se, 2) + "; " +
                      (fs.b > 0 ? "the slope grows with n, as the text's exponent 0.3 says, so dCN/dq|_i n^(-1/3) (not "
                                  "n^(+1/3) as printed in Eq. 8) is the near-constant product"
                                : "the slope falls with n, so Eq. 8's product dCN/dq|_i n^(1/3) is the near-constant one"));
  }
  for (auto& law : n_sweep_laws(n, q, phi)) f.laws.push_back(law);
  std::ostringstream gp;
  gp << kStyle << "set logscale x\nset xlabel 'n = N_V / N_S'\nset ylabel 'q_i n^{1/3}'\nset y2label 'dCN/dq|_i n^{1/3}'\n"
     << "set ytics nomirror\nset y2tics\n"
     << "plot 'inflection.csv' using 3:14 with points pt 7 ps 1.5 title 'q_i n^{1/3}', "
     << "0.82 with lines dt 2 lc rgb 'black' title 'Eq. 7: 0.82', "
     << "'inflection.csv' using 3:15 axes x1y2 with points pt 9 ps 1.5 title 'dCN/dq|_i n^{1/3}', "
     << "9.16 axes x1y2 with lines dt 3 lc rgb 'black' title 'Eq. 8: 9.16'\n";
  f.gnuplot = gp.str();
  return f;
}

std::vector<InflectionRow> rows_of(const ResultsByFigure& results, const std::string& figure,
                                   std::vector<Group>& storage, const DeriveOptions& o) {
  const auto it = results.find(figure);
  if (it == results.end()) return {};
  storage = groups_of(it->second);
  return inflections(storage, o);
}

// fig3: CN_i against q_i (runs of fig2), CN_i = a q_i^2 + K.
FigureResult cn_i_vs_q_i(const ResultsByFigure& results, const PublishedValues& p, const DeriveOptions& o) {
  FigureResult f;
  std::vector<Group> groups;
  const auto rows = rows_of(results, "fig2", groups, o);
  f.tables["inflection.csv"] = inflection_table(rows);
  std::vector<double> q2, cn;
  for (const auto& r : rows)
    if (r.gi.inf.found) {
      q2.push_back(r.gi.inf.q_i.value * r.gi.inf.q_i.value);
      cn.push_back(r.gi.inf.cn_i.value);
    }
  if (q2.size() >= 3) {
    const auto fit = an::fit_linear(q2, cn);
    f.comparisons.push_back(compare(p, {"cn_i_q2_coefficient", fit.b, fit.b_se,
                                        "linear fit of CN_i against q_i^2, K = " + g(fit.a, 3) + ", R^2 " + g(fit.r2, 3)}));
    std::ostringstream gp;
    gp << kStyle << "set xlabel 'q_i'\nset ylabel 'CN_i'\n"
       << "plot 'inflection.csv' using 6:8:7:9 with xyerrorbars pt 7 title 'reproduced', "
       << fit.b << "*x**2 + " << fit.a << " title 'fit: " << g(fit.b, 3) << " q_i^2 + " << g(fit.a, 3) << "', "
       << "5.6*x**2 + " << fit.a << " dt 2 title 'Eq. 10: 5.6 q_i^2 + K'\n";
    f.gnuplot = gp.str();
  } else {
    f.notes.push_back("fewer than 3 inflections: no fit of CN_i against q_i^2");
  }
  return f;
}

// fig4: Phi_T,i and CN_i against Phi_S.
FigureResult inflection_vs_phi_s(const std::vector<CaseResult>& runs, const PublishedValues& p, const DeriveOptions& o) {
  FigureResult f;
  const auto groups = groups_of(runs);
  const auto rows = inflections(groups, o);
  f.tables["inflection.csv"] = inflection_table(rows);
  std::vector<double> phis, phi, phi_se, cn;
  for (const auto& r : rows)
    if (r.gi.inf.found) {
      phis.push_back(r.grp->phi_s());
      phi.push_back(r.gi.phi_t_i.value);
      phi_se.push_back(r.gi.phi_t_i.se);
      cn.push_back(r.gi.inf.cn_i.value);
    }
  const auto [m, u] = mean_and_u(phi, phi_se);
  f.comparisons.push_back(compare(p, {"phi_t_i_phi_s", m, u,
                                      "mean over " + std::to_string(phi.size()) + " Phi_S, uncertainty their spread / sqrt(cases)"}));
  if (phis.size() >= 2) {
    const auto fit = an::fit_linear(phis, cn);
    f.laws.push_back({"CN_i rises with Phi_S", fit.b > 0,
                      "linear fit CN_i = " + g(fit.a, 3) + " + " + g(fit.b, 3) + " Phi_S (slope se " + g(fit.b_se, 2) +
                          ", R^2 " + g(fit.r2, 3) + ")"});
  }
  std::ostringstream gp;
  gp << kStyle << "set xlabel 'Phi_S'\nset ylabel 'Phi_{T,i}'\nset y2label 'CN_i'\nset ytics nomirror\nset y2tics\n"
     << "plot 'inflection.csv' using 4:12:13 with yerrorbars pt 7 title 'Phi_{T,i}', "
     << "0.615 with lines dt 2 lc rgb 'black' title 'published 0.615', "
     << "'inflection.csv' using 4:8:9 axes x1y2 with yerrorbars pt 9 title 'CN_i'\n";
  f.gnuplot = gp.str();
  return f;
}

// fig5: beta of Eq. 13 for every case of figs 2 and 4.
FigureResult beta(const ResultsByFigure& results, const PublishedValues& p, const DeriveOptions& o) {
  FigureResult f;
  std::ostringstream t;
  t << "figure,N_S,N_V,n,phi_s,beta,beta_se,beta_minus,beta_plus,r2,r2_log,q_start,q_end,points\n";
  std::map<std::string, std::vector<double>> betas, ses;
  double r2_min = 1.0;
  double shift_sum = 0.0, shift_max = 0.0;  // half the change of beta when Phi_T,i moves by -+ its uncertainty
  std::size_t shifts = 0;
  std::string range_rule;
  for (const std::string fig : {"fig2", "fig4"}) {
    std::vector<Group> groups;
    const auto rows = rows_of(results, fig, groups, o);
    for (const auto& r : rows) {
      if (!r.gi.inf.found) continue;
      an::BetaOptions bo;
      bo.bootstrap.resamples = o.resamples;
      const auto b = an::fit_beta(r.grp->curves(), r.grp->phi_s(), r.grp->n(),
                                  {r.gi.inf.q_i.value, r.gi.inf.cn_i.value, r.gi.phi_t_i.value, r.gi.phi_t_i.se}, bo);
      if (!b.ok) {
        f.notes.push_back(fig + " n " + g(r.grp->n(), 3) + " Phi_S " + g(r.grp->phi_s(), 3) + ": no beta: " + b.message);
        continue;
      }
      range_rule = b.range_rule;
      r2_min = std::min(r2_min, b.r2);
      if (std::isfinite(b.beta_minus) && std::isfinite(b.beta_plus)) {
        const double shift = std::fabs(b.beta_plus - b.beta_minus) / 2;
        shift_sum += shift;
        shift_max = std::max(shift_max, shift);
        ++shifts;
      }
      betas[fig].push_back(b.beta.value);
      ses[fig].push_back(b.beta.se);
      betas["all"].push_back(b.beta.value);
      ses["all"].push_back(b.beta.se);
      const auto& s = r.grp->scene();
      t << fig << "," << s.structural.count << "," << s.voids.count << "," << g(r.grp->n()) << "," << g(r.grp->phi_s())
        << "," << g(b.beta.value) << "," << g(b.beta.se) << "," << g(b.beta_minus) << "," << g(b.beta_plus) << ","
        << g(b.r2) << "," << g(b.r2_log) << "," << g(b.q_start) << "," << g(b.q_end) << "," << b.points << "\n";
    }
  }
  f.tables["beta.csv"] = t.str();
  const std::pair<std::string, std::string> ids[] = {{"fig2", "beta_n"}, {"fig4", "beta_phi"}, {"all", "beta_all"}};
  for (const auto& [key, id] : ids)
    if (!betas[key].empty()) {
      const auto [m, u] = mean_and_u(betas[key], ses[key]);
      f.comparisons.push_back(compare(p, {id, m, u, "mean over " + std::to_string(betas[key].size()) + " cases"}));
    }
  if (!range_rule.empty()) f.notes.push_back("fit range: " + range_rule + "; smallest R^2 (linear scale) " + g(r2_min, 4));
  if (shifts)
    f.notes.push_back("sensitivity to Phi_T,i: moving Phi_T,i by -+ its uncertainty moves beta by " + g(shift_sum / shifts, 2) +
                      " on average over " + std::to_string(shifts) + " cases, at most " + g(shift_max, 2) +
                      " (beta_minus, beta_plus in beta.csv)");
  std::ostringstream gp;
  gp << kStyle << "set xlabel 'case'\nset ylabel 'beta'\n"
     << "plot 'beta.csv' using 0:6:7 with yerrorbars pt 7 title 'beta per case', "
     << "0.37 with lines dt 2 lc rgb 'black' title 'published 0.37 (all)'\n";
  f.gnuplot = gp.str();
  return f;
}

// fig6: CN(q) for every void stiffness.
FigureResult cn_curves_vs_kn(const std::vector<CaseResult>& runs, const DeriveOptions&) {
  FigureResult f;
  const auto groups = groups_of(runs);
  std::ostringstream gp;
  gp << kStyle << "set xlabel 'q'\nset ylabel 'CN'\nset key outside right\nplot ";
  for (std::size_t k = 0; k < groups.size(); ++k) {
    const auto& s = groups[k].scene();
    char name[64];
    std::snprintf(name, sizeof name, "curve_knS%.0e_knV%.0e.csv", s.structural.material.k_n, s.voids.material.k_n);
    f.tables[name] = mean_curve_csv(groups[k]);
    gp << (k ? ", " : "") << "'" << name << "' using 1:2 with lines lw 2 title 'k_{nS} " << g(s.structural.material.k_n, 2)
       << ", K_n " << g(groups[k].k_ratio(), 2) << "'";
    std::size_t capped = 0;
    for (const auto* r : groups[k].runs)
      for (const auto& row : r->curve) capped += row.cap_hit;
    if (capped)
      f.notes.push_back("K_n " + g(groups[k].k_ratio(), 2) + " (k_nS " + g(s.structural.material.k_n, 2) + "): " +
                        std::to_string(capped) + " cycle(s) hit the relaxation cap");
  }
  gp << "\n";
  f.gnuplot = gp.str();
  return f;
}

// figs 7 and 8: q_i or the slope against K_n, two regimes.
FigureResult vs_kn(const ResultsByFigure& results, const PublishedValues& p, const DeriveOptions& o, bool slope) {
  FigureResult f;
  std::vector<Group> groups;
  const auto rows = rows_of(results, "fig6", groups, o);
  f.tables["inflection.csv"] = inflection_table(rows);
  std::vector<double> kn, y;
  for (const auto& r : rows)
    if (r.gi.inf.found) {
      kn.push_back(r.grp->k_ratio());
      y.push_back(slope ? r.gi.inf.slope.value : r.gi.inf.q_i.value);
      if (r.gi.capped)
        f.notes.push_back("K_n " + g(r.grp->k_ratio(), 2) + " (k_nS " + g(r.grp->scene().structural.material.k_n, 2) +
                          "): not converged, " + std::to_string(r.gi.capped) + " cycle(s) up to q_i hit the relaxation cap");
    }
  // Distinct K_n, not cases: two k_nS at one K_n fix a level there, not the lower regime's slope.
  std::set<double> below_kn;
  for (double k : kn)
    if (k <= 1e-4 * (1 + 1e-9)) below_kn.insert(k);
  const std::size_t below = below_kn.size();
  an::SegmentedOptions so;
  so.x_axis = an::Axis::log;
  so.y_axis = slope ? an::Axis::log : an::Axis::linear;
  if (below >= 2 && kn.size() >= 4) {
    const auto seg = an::fit_two_regime(kn, y, so);
    if (seg.ok) {
      const double kc_u = (seg.crossover_hi - seg.crossover_lo) / 4;  // ~95 % interval / (2 x 1.96)
      if (slope) {
        f.comparisons.push_back(compare(p, {"slope_kn_prefactor", seg.lower_a, NAN, "segmented log-log fit, lower regime"}));
        f.comparisons.push_back(compare(p, {"slope_kn_exponent", seg.lower_b, seg.b1_se, "segmented log-log fit, lower regime"}));
        f.comparisons.push_back(compare(p, {"kn_c_slope", seg.crossover, kc_u, "crossover, 95 % profile interval [" +
                                            g(seg.crossover_lo, 3) + ", " + g(seg.crossover_hi, 3) + "]"}));
      } else {
        f.comparisons.push_back(compare(p, {"q_i_log_slope", seg.lower_b, seg.b1_se, "segmented fit, lower regime a ln K_n + b"}));
        f.comparisons.push_back(compare(p, {"q_i_log_intercept", seg.lower_a, seg.c_se, "segmented fit, lower regime"}));
        f.comparisons.push_back(compare(p, {"q_i_plateau", seg.plateau, seg.c_se, "segmented fit, plateau"}));
        f.comparisons.push_back(compare(p, {"kn_c_q_i", seg.crossover, kc_u, "crossover, 95 % profile interval [" +
                                            g(seg.crossover_lo, 3) + ", " + g(seg.crossover_hi, 3) + "]"}));
      }
    } else {
      f.notes.push_back("segmented fit failed: " + seg.message);
    }
  } else {
    f.notes.push_back(std::to_string(below) + " distinct K_n <= 1e-4: too few for the lower regime's slope (the preset's sweep)");
    if (!slope && !y.empty()) {
      double sum = 0;
      std::size_t k = 0;
      for (std::size_t i = 0; i < kn.size(); ++i)
        if (kn[i] > 1e-4) { sum += y[i]; ++k; }
      if (k) {
        std::vector<double> above;
        for (std::size_t i = 0; i < kn.size(); ++i)
          if (kn[i] > 1e-4) above.push_back(y[i]);
        const auto [m, u] = mean_and_u(above, {});
        f.comparisons.push_back(compare(p, {"q_i_plateau", m, u, "mean of q_i over K_n > 1e-4"}));
      }
    }
  }
  if (slope) {
    // The DIGEST's contradiction: which of Eq. 8 and Eq. 3 the default case supports.
    for (const auto& r : rows)
      if (r.gi.inf.found && std::abs(r.grp->k_ratio() - 0.1) < 1e-9 && std::abs(r.grp->n() - 0.5) < 1e-9) {
        const double s = r.gi.inf.slope.value, eq8 = 9.16 / std::cbrt(0.5), eq3 = 410.3 * std::pow(1e-4, 0.2);
        const double se = r.gi.inf.slope.se;
        f.notes.push_back("Eq. 3 vs Eq. 8 at n 0.5, K_n 0.1 (k_nS " + g(r.grp->scene().structural.material.k_n, 3) +
                          " N/m): reproduced dCN/dq|_i " + g(s, 4) +
                          (std::isfinite(se) ? " +- " + g(se, 2) : " (one seed: no uncertainty)") +
                          "; Eq. 8 gives " + g(eq8, 3) + ", Eq. 3's plateau >= " + g(eq3, 3) + ": the simulation supports Eq. " +
                          (std::abs(s - eq8) < std::abs(s - eq3) ? "8" : "3"));
      }
  }
  std::ostringstream gp;
  gp << kStyle << "set logscale x\nset xlabel 'K_n = k_{nV} / k_{nS}'\n";
  if (slope)
    gp << "set logscale y\nset ylabel 'dCN/dq|_i'\nplot 'inflection.csv' using 5:10:11 with yerrorbars pt 7 title 'reproduced', "
       << "(x <= 1e-4 ? 410.3*x**0.2 : 1/0) dt 2 title 'Eq. 3: 410.3 K_n^{0.2}'\n";
  else
    gp << "set ylabel 'q_i'\nplot 'inflection.csv' using 5:6:7 with yerrorbars pt 7 title 'reproduced', "
       << "(x <= 1e-4 ? 0.02*log(x)+1.16 : 1/0) dt 2 title 'Eq. 2', (x >= 5.4e-4 ? 1.022 : 1/0) dt 3 title 'plateau 1.022'\n";
  f.gnuplot = gp.str();
  return f;
}

double run_time_of(const std::vector<CaseResult>& runs) {
  double w = 0;
  for (const auto& r : runs) w += r.wall_time;
  return w;
}

}  // namespace

// results/error-vs-runtime/: sweeps relaxation_local and relaxation_local_long (fig1 bases),
// and the knee of base fig6_Kn1e-8.
double converged_relaxation_t0(const vem::protocol::Scene& s) {
  // The scene default is that converged length (engine/vem/scene.hpp): one number, not two.
  static const double stiff = vem::protocol::ExpansionSpec{}.relaxation.length;
  return s.voids.material.k_n / s.structural.material.k_n < 1e-4 ? 3000.0 : stiff;
}

std::string unconverged_relaxation(const std::vector<CaseResult>& runs) {
  std::map<std::string, std::size_t> short_runs;
  for (const auto& r : runs) {
    const auto& x = r.c.scene.expansion.relaxation;
    if (x.mode == vem::protocol::RelaxationSpec::Mode::adaptive) ++short_runs["the adaptive rule"];
    else if (x.length < converged_relaxation_t0(r.c.scene) - 1e-9)
      ++short_runs[g(x.length, 4) + " t0 per cycle (converged: " + g(converged_relaxation_t0(r.c.scene), 4) + " t0)"];
  }
  std::string out;
  for (const auto& [what, count] : short_runs)
    out += (out.empty() ? "" : "; ") + what + " for " + std::to_string(count) + " of " + std::to_string(runs.size()) + " runs";
  return out;
}

FigureResult derive_figure(const vem::studies::StudySpec& study, const ResultsByFigure& results,
                           const PublishedValues& published, const DeriveOptions& options) {
  auto own = [&]() -> const std::vector<CaseResult>& {
    static const std::vector<CaseResult> none;
    const auto it = results.find(study.figure);
    return it == results.end() ? none : it->second;
  };
  FigureResult f;
  const std::string& d = study.derive;
  const std::vector<std::string> sources = study.uses.empty() ? std::vector<std::string>{study.figure} : study.uses;
  for (const auto& s : sources) {
    const auto it = results.find(s);
    if (it == results.end() || it->second.empty()) {  // every run failed or is missing: nothing to derive
      f.figure = study.figure;
      f.caption = study.caption;
      f.derive = d;
      f.notes.push_back("no finished run of " + s + ": nothing derived (the runs that stopped are listed above)");
      return f;
    }
  }
  if (d == "cn_curve") f = cn_curve(own(), published, options);
  else if (d == "inflection_vs_n") f = inflection_vs_n(own(), published, options);
  else if (d == "cn_i_vs_q_i") f = cn_i_vs_q_i(results, published, options);
  else if (d == "inflection_vs_phi_s") f = inflection_vs_phi_s(own(), published, options);
  else if (d == "beta") f = beta(results, published, options);
  else if (d == "cn_curves_vs_kn") f = cn_curves_vs_kn(own(), options);
  else if (d == "q_i_vs_kn") f = vs_kn(results, published, options, false);
  else if (d == "slope_vs_kn") f = vs_kn(results, published, options, true);
  f.figure = study.figure;
  f.caption = study.caption;
  f.derive = d;
  if (d == "cn_curve") {  // the curve's own structures; the sweeps' figures show numbers, not packings
    const auto& runs = own();
    const auto first = std::find_if(runs.begin(), runs.end(), [](const CaseResult& r) { return !r.failed; });
    if (first != runs.end()) choose_snapshots(*first, f);
  }
  for (const auto& s : sources) {
    const auto it = results.find(s);
    if (it == results.end()) continue;
    f.run_time += run_time_of(it->second);
    f.runs += it->second.size();
    const std::string short_relaxation = unconverged_relaxation(it->second);
    if (!short_relaxation.empty())
      f.notes.push_back("NOT CONVERGED (" + s + "'s runs): relaxed by " + short_relaxation +
                        ". The error-against-run-time study gives the bias of each length "
                        "(results/error-vs-runtime/table.csv, sweep relaxation_local).");
  }
  return f;
}

}  // namespace vem::reproduce
