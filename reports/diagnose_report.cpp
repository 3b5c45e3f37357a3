#include "reports/diagnose_report.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "common/csv.hpp"
#include "common/json_text.hpp"
#include "reports/gnuplot.hpp"
#include "reports/json.hpp"

namespace gbmlab::reports {
namespace {

using rockmass::HbGsiDiagnosis;
using rockmass::HbGsiModel;

std::string g4(double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : "–"; }

// An observation with the sigma the diagnosis used (given, or from its estimated error model).
fitting::Observation as_tested(const HbGsiDiagnosis& r, std::size_t k) {
  auto o = r.observations[k];
  if (k < r.diagnosis.sigma.size()) o.sigma = r.diagnosis.sigma[k];
  return o;
}

double z(double pred, const fitting::Observation& o) { return (pred - o.value) / o.sigma; }

nlohmann::json error_model_json(const fitting::ErrorModel& m, std::size_t n) {
  if (!m.estimated) return {{"estimated", false}, {"basis", "every row gives sigma1_sd_MPa"}};
  return {{"estimated", true},
          {"form", "sigma_i^2 = sigma_abs^2 + (relative * y_i)^2, maximum likelihood with the model"},
          {"sigma_abs_MPa", m.sigma_abs},
          {"relative", m.relative},
          {"rows_estimated", m.n_estimated},
          {"rows_given", n - m.n_estimated},
          {"replicate_groups", m.replicate_groups},
          {"test", "F test (the scale profiled out), Bonferroni over the candidates, and AICc"}};
}

nlohmann::json flagged_json(const fitting::Diagnosis& d) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& f : d.flagged)
    rows.push_back({{"label", f.label}, {"line", f.line}, {"measured_MPa", f.value}, {"predicted_MPa", f.predicted},
                    {"studentized_residual", f.statistic}, {"p_value", f.p_value}, {"set_aside", f.set_aside}});
  return rows;
}

}  // namespace

nlohmann::json to_json(const HbGsiDiagnosis& r) {
  using nlohmann::json;
  const auto& d = r.diagnosis;
  const json rounds = rounds_json(d);
  const json points = points_json(r.observations, d);
  const double shrink = r.confined_gap_before_MPa > 0 ? 1 - r.confined_gap_after_MPa / r.confined_gap_before_MPa : 0;
  return {{"model", d.model},
          {"effect", d.added.empty() ? json(nullptr) : json(d.added.front())},
          {"effects_added", d.added},
          {"parameters", fitted_parameters(d.final_fit)},
          {"gap_before", r.gap_before_MPa},
          {"gap_after", r.gap_after_MPa},
          {"gap_units", "MPa (RMS of prediction - measurement over the measured rock-mass rows)"},
          {"confined",
           {{"sigma3_threshold_MPa", r.confined_threshold_MPa}, {"n", r.confined_n},
            {"gap_before_MPa", r.confined_gap_before_MPa}, {"gap_after_MPa", r.confined_gap_after_MPa},
            {"shrink_fraction", shrink}}},
          {"intact", fit_to_json(r.intact_fit)},
          {"gsi_eq", r.gsi_eq},
          {"rounds", rounds},
          {"ranking", rounds.empty() ? json::array() : rounds.front()["ranking"]},
          {"points", points},
          {"error_model", error_model_json(d.error_model, r.observations.size())},
          {"flagged_rows", flagged_json(d)},
          {"evaluations", d.evaluations},
          {"verdict", d.verdict}};
}

std::string disagreement_csv(const HbGsiDiagnosis& r) {
  const auto& d = r.diagnosis;
  std::string out = csv_line({"label", "group", "sigma3_MPa", "measured_MPa", "sigma_MPa", "base_MPa", "base_z",
                              "final_MPa", "final_z"});
  for (std::size_t k = 0; k < r.observations.size(); ++k) {
    const auto o = as_tested(r, k);
    out += csv_line({o.label, o.group, csv_number(o.x), csv_number(o.value), csv_number(o.sigma),
                     csv_number(d.base_responses[k]), csv_number(z(d.base_responses[k], o)),
                     csv_number(d.final_responses[k]), csv_number(z(d.final_responses[k], o))});
  }
  return out;
}

namespace {
std::string ranking_csv(const HbGsiDiagnosis& r) {
  std::string out = csv_line({"round", "effect", "delta_chi2", "extra_parameters", "p_value", "delta_aicc", "delta_bic",
                              "significant", "chosen"});
  for (std::size_t k = 0; k < r.diagnosis.rounds.size(); ++k) {
    const auto& round = r.diagnosis.rounds[k];
    for (const auto& s : round.ranking)
      out += csv_line({std::to_string(k + 1), s.effect, csv_number(s.delta_chi2), std::to_string(s.extra),
                       csv_number(s.p_value), csv_number(s.delta_aicc), csv_number(s.delta_bic),
                       s.significant ? "yes" : "no", round.chosen && *round.chosen == s.effect ? "yes" : "no"});
  }
  return out;
}
}  // namespace

std::string diagnosis_markdown(const HbGsiDiagnosis& r) {
  const auto& d = r.diagnosis;
  std::string out = fmt::format("# Diagnosis: {} against the measured data\n\n", d.model);
  const std::string added = d.added.empty() ? std::string("no effect added: ") + d.verdict
                                            : fmt::format("added {}: RMS gap over the rock-mass rows {} -> {} MPa",
                                                          fmt::join(d.added, ", "), g4(r.gap_before_MPa), g4(r.gap_after_MPa));
  out += fmt::format("Base model as given: the intact fit (sigma_ci = {} MPa, m_i = {}) with GSI_eq = {} from the "
                     "unconfined ratio, C_m = 28, C_s = 9. In every fit sigma_ci, m_i and GSI are refitted with the "
                     "intact and rock-mass rows together.\n\n**{}**\n\n",
                     g4(r.intact_fit.value("sigma_ci_MPa")), g4(r.intact_fit.value("m_i")), g4(r.gsi_eq), added);
  const double shrink = r.confined_gap_before_MPa > 0 ? 1 - r.confined_gap_after_MPa / r.confined_gap_before_MPa : 0;
  out += "| gap (RMS of prediction - measurement) | before | after |\n|---|---:|---:|\n";
  out += fmt::format("| all rock-mass rows (MPa) | {} | {} |\n", g4(r.gap_before_MPa), g4(r.gap_after_MPa));
  out += fmt::format("| confined range, sigma3 > {} MPa, n = {} (MPa) | {} | {} ({:+.0f} %) |\n\n",
                     g4(r.confined_threshold_MPa), r.confined_n, g4(r.confined_gap_before_MPa),
                     g4(r.confined_gap_after_MPa), -100 * shrink);
  const auto& em = d.error_model;
  out += em.estimated
             ? fmt::format("Measurement error, estimated with the model (no sigma1_sd_MPa on {} of {} rows): sigma^2 = "
                           "({} MPa)^2 + ({} sigma1)^2, {} replicate group(s); candidates judged by an F test (its scale "
                           "profiled out), each in the error model refitted with the candidate.\n\n",
                           em.n_estimated, r.observations.size(), g4(em.sigma_abs), g4(em.relative), em.replicate_groups)
             : std::string("Measurement error: every row gives sigma1_sd_MPa; candidates judged by the likelihood ratio.\n\n");
  if (!d.flagged.empty()) {
    out += fmt::format("Rows the final model fails beyond chance (externally studentized residual: the misfit to the model "
                       "refitted without the row, in its standard deviation; Bonferroni over the rows at {:g} %). A row is "
                       "set aside only when the search without it names other effects.\n\n| row | line | measured MPa | "
                       "predicted MPa | studentized residual | p | |\n|---|---:|---:|---:|---:|---:|---|\n",
                       100 * d.outlier_alpha);
    for (const auto& f : d.flagged)
      out += fmt::format("| {} | {} | {} | {} | {:+.1f} | {:.2g} | {} |\n", f.label, f.line, g4(f.value), g4(f.predicted),
                         f.statistic, f.p_value, f.set_aside ? "set aside: the effects named change without it" : "kept: changes nothing");
    out += "\n";
  }
  out += "## Where the base model disagrees (normalised residuals z = (model - data)/sigma)\n\n";
  for (const auto& g : d.base_where.groups)
    out += fmt::format("- {}: n = {}, mean z = {:+.2f}, rms z = {:.2f}, {} beyond |z| > 2\n", g.group, g.n, g.mean_z,
                       g.rms_z, g.beyond_noise);
  for (const auto& rg : d.base_where.ranges)
    out += fmt::format("- {} rows at sigma3 {}–{} MPa: {} points {} (mean z = {:+.1f})\n", rg.group, g4(rg.x_from),
                       g4(rg.x_to), rg.n, rg.mean_z < 0 ? "under-predicted" : "over-predicted", rg.mean_z);
  out += fmt::format("- trend of z with sigma3: {:+.3g} per MPa (t = {:.1f})\n\n", d.base_where.trend_slope,
                     d.base_where.trend_t);
  for (std::size_t k = 0; k < d.rounds.size(); ++k) {
    const auto& round = d.rounds[k];
    out += fmt::format("## Round {} (model so far: {})\n\n", k + 1,
                       round.active.empty() ? std::string("base") : fmt::format("base + {}", fmt::join(round.active, " + ")));
    out += fmt::format("| effect | delta chi2 | extra params | p ({}) | delta AICc | delta BIC | significant | fitted |\n",
                       em.estimated ? "F" : "LRT");
    out += ""
           "|---|---:|---:|---:|---:|---:|:-:|---|\n";
    for (const auto& s : round.ranking) {
      std::string fitted;
      for (std::size_t q = 0; q < s.fit.names.size(); ++q)
        if (s.fit.names[q].rfind(s.effect + ".", 0) == 0)
          fitted += fmt::format("{} = {} ± {}; ", s.fit.names[q].substr(s.effect.size() + 1), g4(s.fit.values[q]),
                                g4(s.fit.std_err[q]));
      out += fmt::format("| {}{} | {} | {} | {:.2g} | {} | {} | {} | {} |\n", s.effect,
                         round.chosen && *round.chosen == s.effect ? " ⟵ chosen" : "", g4(s.delta_chi2), s.extra,
                         s.p_value, g4(s.delta_aicc), g4(s.delta_bic), s.significant ? "yes" : "no", fitted);
    }
    out += "\n";
  }
  out += "## Per point\n\n| row | sigma3 MPa | measured | sigma | base | z | final | z |\n|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t k = 0; k < r.observations.size(); ++k) {
    const auto o = as_tested(r, k);
    out += fmt::format("| {} | {} | {} | {} | {} | {:+.1f} | {} | {:+.1f} |\n", o.label, g4(o.x), g4(o.value),
                       g4(o.sigma), g4(d.base_responses[k]), z(d.base_responses[k], o), g4(d.final_responses[k]),
                       z(d.final_responses[k], o));
  }
  out += "\nTension rows compare uniaxial tensile strengths (sigma3 at sigma1 = 0); the others sigma1. "
         "An effect is accepted when its p-value (likelihood ratio with given sigmas, F test with the estimated error "
         "model) is below alpha / (number of candidates) and it lowers AICc.\n";
  return out;
}

std::vector<std::string> diagnosis_report_files(bool with_plot) {
  std::vector<std::string> names{"diagnosis.md", "diagnosis.json", "disagreement.csv", "ranking.csv",
                                 "diagnosis_curves.csv", "diagnosis.gp"};
  if (with_plot) names.push_back("diagnosis.png");
  return names;
}

void add_diagnosis_report(OutputSet& out, const HbGsiDiagnosis& r, bool with_plot) {
  const auto& d = r.diagnosis;
  out.add("diagnosis.md", diagnosis_markdown(r));
  out.add("diagnosis.json", gbmlab::json_text(to_json(r)) + "\n");
  out.add("disagreement.csv", disagreement_csv(r));
  out.add("ranking.csv", ranking_csv(r));

  // Envelopes of the base and the final model over the measured sigma3 range.
  const HbGsiModel model(r.intact_fit.value("sigma_ci_MPa"), r.intact_fit.value("m_i"), r.gsi_eq);
  double hi = 0;
  for (const auto& o : r.observations) hi = std::max(hi, o.x);
  std::vector<fitting::Observation> grid(201);
  for (std::size_t k = 0; k < grid.size(); ++k) {
    grid[k].group = "triaxial";
    grid[k].x = 1.05 * hi * static_cast<double>(k) / 200.0;
  }
  std::vector<double> base(grid.size()), final_(grid.size());
  model.predict(grid, fitting::given_parameters(model), base);
  model.predict(grid, d.final_fit.values, final_);
  const auto intact = rockmass::intact_rock(d.final_fit.values[HbGsiModel::sigma_ci], d.final_fit.values[HbGsiModel::m_i]);
  std::string curves = csv_line({"sigma3_MPa", "base_MPa", "final_MPa", "intact_MPa"});
  for (std::size_t k = 0; k < grid.size(); ++k)
    curves += csv_line({csv_number(grid[k].x), csv_number(base[k]), csv_number(final_[k]),
                        csv_number(rockmass::sigma1_MPa(intact, grid[k].x))});
  out.add("diagnosis_curves.csv", curves);
  const std::string added = d.added.empty() ? std::string("nothing added") : fmt::format("{}", fmt::join(d.added, " + "));
  out.add("diagnosis.gp",
          "# gnuplot script written by gbmlab diagnose; re-run with `gnuplot diagnosis.gp` here.\n" +
              gnuplot_preamble("diagnosis.png", 1000, 700) + fmt::format(R"(set datafile separator ','
set xlabel 'σ_3 (MPa, compression positive)'
set ylabel 'σ_1 at peak (MPa)'
set key left top box opaque
set grid
set title 'Diagnosis of {model}: base (GSI_eq = {gsi:.1f}) and base + {added}' noenhanced
rock(c) = (strstrt(strcol(2), "intact") || strcol(2) eq "tension") ? NaN : c
intact(c) = strstrt(strcol(2), "intact") ? c : NaN
plot 'diagnosis_curves.csv' skip 1 using 1:4 with lines lw 1 dt 2 lc rgb '#1f4e9c' title 'intact envelope (refitted)', \
     '' skip 1 using 1:2 with lines lw 2 lc rgb '#c0392b' title 'base model (GSI_{{eq}}, C_s = 9)', \
     '' skip 1 using 1:3 with lines lw 2 lc rgb '#27ae60' title 'augmented model', \
     'disagreement.csv' skip 1 using 3:(intact($4)):5 with yerrorbars pt 6 ps 1 lc rgb '#1f4e9c' title 'intact rock (± σ)', \
     '' skip 1 using 3:(rock($4)):5 with yerrorbars pt 7 ps 1 lc rgb '#c0392b' title 'rock mass, measured (± σ)'
unset output
)",
                      fmt::arg("model", d.model), fmt::arg("gsi", r.gsi_eq), fmt::arg("added", added)));
  if (with_plot) out.reserve("diagnosis.png");
}

void render_diagnosis_plot(const OutputSet& out) { run_gnuplot(out.dir(), "diagnosis.gp", {"diagnosis.png"}); }

}  // namespace gbmlab::reports
