#include "reports/degradation_report.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "common/csv.hpp"
#include "common/json_text.hpp"
#include "reports/gnuplot.hpp"
#include "reports/json.hpp"

namespace gbmlab::reports {
namespace {

using namespace gbmlab::rockmass;

std::string cell(const std::optional<double>& v) { return v ? csv_number(*v) : std::string(); }

std::string md(double v, int digits = 3) {
  if (!std::isfinite(v)) return "–";
  return fmt::format("{:.{}g}", v, digits);
}
std::string md(const std::optional<double>& v, int digits = 3) { return v ? md(*v, digits) : "–"; }
std::string pm(const fitting::FitResult& fit, const char* name, int digits = 3) {
  const double e = fit.error(name);
  return std::isfinite(e) ? fmt::format("{} ± {}", md(fit.value(name), digits), md(e, 2)) : md(fit.value(name), digits);
}

const std::vector<std::string> kPointColumns = {
    "test", "sigma3_MPa", "sigma1_MPa", "basis", "confined", "sigma1_intact_MPa", "sigma1_gsi_eq_MPa",
    "ratio_to_intact", "s_a_mb_held", "C_s_required", "gsi_apparent", "s_apparent", "C_s_paper",
    "phi_inst_gsi_eq_deg", "phi_secant_deg", "sigma3_over_sigma_ci", "sigma1_over_sigma_ci"};

std::vector<std::string> point_cells(const DegradationAnalysis& a, const PointReading& r) {
  const double sci = a.intact.sigma_ci_MPa;
  return {std::string(test_name(r.point.test)), csv_number(r.point.sigma3_MPa), csv_number(r.point.sigma1_MPa),
          r.point.basis, r.confined ? "yes" : "no", csv_number(r.sigma1_intact_MPa), csv_number(r.sigma1_gsi_eq_MPa),
          csv_number(r.ratio_to_intact), cell(r.s_a), cell(r.C_s_required), cell(r.gsi_apparent), cell(r.s_apparent),
          cell(r.C_s_paper), cell(r.phi_inst_deg), cell(r.phi_secant_deg), csv_number(r.point.sigma3_MPa / sci),
          csv_number(r.point.sigma1_MPa / sci)};
}

}  // namespace

nlohmann::json to_json(const DegradationAnalysis& a) {
  using nlohmann::json;
  const auto& c = a.confined;
  const auto& p = a.patton;
  json points = json::array();
  for (const auto& r : a.points)
    points.push_back({{"test", test_name(r.point.test)},
                      {"sigma3_MPa", r.point.sigma3_MPa},
                      {"sigma1_MPa", r.point.sigma1_MPa},
                      {"line", r.point.line},
                      {"confined", r.confined},
                      {"sigma1_intact_MPa", number_or_null(r.sigma1_intact_MPa)},
                      {"sigma1_gsi_eq_MPa", number_or_null(r.sigma1_gsi_eq_MPa)},
                      {"ratio_to_intact", number_or_null(r.ratio_to_intact)},
                      {"s_a_mb_held", number_or_null(r.s_a)},
                      {"C_s_required", number_or_null(r.C_s_required)},
                      {"gsi_apparent", number_or_null(r.gsi_apparent)},
                      {"s_apparent", number_or_null(r.s_apparent)},
                      {"C_s_paper", number_or_null(r.C_s_paper)},
                      {"phi_inst_gsi_eq_deg", number_or_null(r.phi_inst_deg)},
                      {"phi_secant_deg", number_or_null(r.phi_secant_deg)}});
  json trilinear = nullptr;
  if (!a.trilinear.fit.names.empty()) trilinear = fit_to_json(a.trilinear.fit);
  return {
      {"intact_file", a.intact_file},
      {"damaged_file", a.damaged_file},
      {"usable", a.usable()},
      {"failures", a.failures},
      {"intact_fit", fit_to_json(a.intact_fit)},
      {"intact_tension_rows", a.def.intact_tension ? "included" : "set aside"},
      {"intact_sigma_t_MPa", tensile_strength_MPa(a.intact)},
      {"damaged_ucs_MPa", a.ucs_damaged_MPa},
      {"ucs_ratio", a.ucs_ratio},
      {"gsi_eq",
       {{"gsi", a.gsi_eq.gsi}, {"m_b", a.gsi_eq.hb.m_b}, {"s", a.gsi_eq.hb.s}, {"a", a.gsi_eq.hb.a},
        {"D", a.def.D}, {"held", "m_b, s and a all follow GSI (C_m, C_s standard unless overridden)"}}},
      {"confined",
       {{"sigma3_threshold_MPa", c.sigma3_threshold_MPa},
        {"confined_ratio", a.def.confined_ratio},
        {"n", c.n},
        {"mean_ratio_to_intact", c.mean_ratio_to_intact},
        {"apparent_gsi",
         {{"fit", fit_to_json(c.gsi_fit)}, {"s_apparent", c.s_apparent}, {"C_s_paper", number_or_null(c.C_s_paper)},
          {"held", "m_b, s, a all follow one apparent GSI; C_s_paper = (GSI_eq - 100)/ln(s_apparent)"}}},
        {"s_a_mb_held",
         {{"fit", fit_to_json(c.s_fit)}, {"C_s_required", number_or_null(c.C_s_required)},
          {"held", "m_b and a held at GSI_eq; C_s_required = (GSI_eq - 100)/ln(s_a) reproduces this envelope"}}},
        {"m_b_s_refit",
         {{"fit", fit_to_json(c.m_b_s_fit)}, {"held", "a held at GSI_eq; m_b and s both refitted"}}}}},
      {"patton",
       {{"fit", fit_to_json(p.fit.fit)},
        {"phi_r_deg", p.patton.phi_r_deg},
        {"phi_r_std_err_deg", number_or_null(p.phi_r_std_err_deg)},
        {"i_deg", p.patton.i_deg},
        {"i_std_err_deg", number_or_null(p.i_std_err_deg)},
        {"c_a_MPa", p.patton.c_a_MPa},
        {"c_a_std_err_MPa", number_or_null(p.c_a_std_err_MPa)},
        {"c_0_MPa", p.patton.c_0_MPa},
        {"break_sigma3_MPa", p.fit.envelope.breaks_sigma3_MPa.front()},
        {"break_std_err_MPa", number_or_null(p.break_std_err_MPa)},
        {"critical_sigma_n_MPa", p.critical_sigma_n_MPa}}},
      {"trilinear", trilinear},
      {"points", points},
      {"paper",
       {{"gsi_eq", 75}, {"s", 0.062}, {"ucs_ratio", 0.25}, {"gsi_apparent", 97}, {"s_a", 0.717}, {"C_s", "~80"},
        {"friction_deg", {65, 40, 20}}, {"source", "Bahrani et al., Section 4 and Figure 12"}}}};
}

std::string points_csv(const DegradationAnalysis& a) {
  std::string out = csv_line(kPointColumns);
  for (const auto& r : a.points) out += csv_line(point_cells(a, r));
  return out;
}

std::string points_markdown(const DegradationAnalysis& a) {
  std::string out = fmt::format(
      "# Figure 12 table: damaged rock vs Hoek-Brown/GSI\n\n"
      "Intact: sigma_ci = {} MPa, m_i = {}. Equivalent GSI from the unconfined ratio: {} "
      "(m_b = {}, s = {}, a = {}). Confined range: sigma3 > {} MPa ({} sigma_ci).\n\n"
      "s_a holds m_b and a at GSI_eq; C_s_required is the C_s that gives s(GSI_eq) = s_a. "
      "gsi_apparent lets m_b, s and a follow one GSI through the point; C_s_paper = (GSI_eq - 100)/ln s(gsi_apparent) "
      "is the paper's reading.\n\n",
      md(a.intact.sigma_ci_MPa, 4), md(a.intact.m_b), md(a.gsi_eq.gsi, 3), md(a.gsi_eq.hb.m_b), md(a.gsi_eq.hb.s),
      md(a.gsi_eq.hb.a, 4), md(a.confined.sigma3_threshold_MPa), md(a.def.confined_ratio, 2));
  out += "| test | sigma3_MPa | sigma1_MPa | confined | HB intact | HB(GSI_eq) | ratio to intact | s_a (m_b held) | "
         "C_s required | GSI apparent | s apparent | C_s paper | phi_inst (GSI_eq) deg | phi secant deg |\n";
  out += "|---|---:|---:|:-:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& r : a.points)
    out += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                       test_name(r.point.test), md(r.point.sigma3_MPa, 4), md(r.point.sigma1_MPa, 4),
                       r.confined ? "yes" : "no", md(r.sigma1_intact_MPa, 4), md(r.sigma1_gsi_eq_MPa, 4),
                       md(r.ratio_to_intact), md(r.s_a), md(r.C_s_required), md(r.gsi_apparent), md(r.s_apparent),
                       md(r.C_s_paper), md(r.phi_inst_deg), md(r.phi_secant_deg));
  return out;
}

std::string summary_markdown(const DegradationAnalysis& a) {
  const auto& c = a.confined;
  const auto& p = a.patton;
  std::string out = "# Confinement-dependent strength degradation (Section 4, Figure 12)\n\n";
  out += fmt::format("Intact data: `{}`  \nDamaged data: `{}`\n\n", a.intact_file, a.damaged_file);
  if (!a.usable()) {
    out += "**Not usable:**\n\n";
    for (const auto& f : a.failures) out += "- " + f + "\n";
    out += "\n";
  }
  out += "| quantity | gbmlab | paper | held fixed |\n|---|---:|---:|---|\n";
  out += fmt::format("| intact sigma_ci (MPa) | {} | 74 | s = 1, a = 0.5; fit on sigma1, {} |\n",
                     pm(a.intact_fit, "sigma_ci_MPa", 4),
                     a.def.intact_tension ? "tension rows included"
                                          : fmt::format("{} tension row(s) set aside", a.intact_tension_rows_set_aside));
  out += fmt::format("| intact m_i | {} | 6.6 | |\n", pm(a.intact_fit, "m_i"));
  out += fmt::format("| intact fit rms (MPa) | {} | | n = {} |\n", md(a.intact_fit.rms), a.intact_fit.n);
  for (const auto& row : a.intact_points)
    if (row.test == TestKind::tension)
      out += fmt::format("| intact tensile strength (MPa) | HB: {} | measured: {} | sigma_ci/m_i with a = 0.5 |\n",
                         md(tensile_strength_MPa(a.intact)), md(row.sigma3_MPa));
  out += fmt::format("| damaged UCS / sigma_ci | {} | ≈ 0.25 | |\n", md(a.ucs_ratio));
  out += fmt::format("| GSI_eq (unconfined) | {} | ≈ 75 | m_b, s, a follow GSI; C_s = {} |\n", md(a.gsi_eq.gsi),
                     md(C_s_of({a.gsi_eq.gsi, 1, a.def.D, a.def.C_m, a.def.C_s})));
  out += fmt::format("| s at GSI_eq | {} | 0.062 | |\n", md(a.gsi_eq.hb.s));
  out += fmt::format("| confined range | sigma3 > {} MPa, n = {} | sigma3 > 0.08 UCS | |\n",
                     md(c.sigma3_threshold_MPa), c.n);
  out += fmt::format("| mean strength / intact (confined) | {} | ≈ 0.9 | |\n", md(c.mean_ratio_to_intact));
  out += fmt::format("| apparent GSI (confined fit) | {} | ≈ 97 | m_b, s, a follow one GSI |\n",
                     pm(c.gsi_fit, "gsi"));
  out += fmt::format("| s_a = s(apparent GSI) | {} | 0.717 | |\n", md(c.s_apparent));
  out += fmt::format("| C_s, paper's reading | {} | ≈ 80 | GSI_eq with s_a from the apparent GSI |\n",
                     md(c.C_s_paper));
  out += fmt::format("| s_a with m_b held (confined fit) | {} | | m_b, a at GSI_eq |\n", pm(c.s_fit, "s"));
  out += fmt::format("| C_s required, m_b held | {} | | reproduces the fitted s_a envelope exactly |\n",
                     c.C_s_required ? md(c.C_s_required) : std::string("none: s_a >= 1 needs s above intact"));
  if (!c.m_b_s_fit.names.empty())
    out += fmt::format("| m_b, s both refitted (confined) | m_b = {}, s = {} | | a at GSI_eq |\n",
                       pm(c.m_b_s_fit, "m_b"), pm(c.m_b_s_fit, "s"));
  out += fmt::format("| Patton phi_r + i (low confinement) | {} ° | 65° | two-branch fit, sigma3 >= 0 |\n",
                     pm(p.fit.fit, "phi_1_deg"));
  out += fmt::format("| Patton phi_r (high confinement) | {} ° | | |\n", pm(p.fit.fit, "phi_2_deg"));
  out += fmt::format("| Patton i | {} ± {} ° | | |\n", md(p.patton.i_deg), md(p.i_std_err_deg, 2));
  out += fmt::format("| Patton c_a (MPa) | {} ± {} | | c_0 = {} MPa |\n", md(p.patton.c_a_MPa), md(p.c_a_std_err_MPa, 2),
                     md(p.patton.c_0_MPa));
  out += fmt::format("| Patton break sigma3 (MPa) | {} | | sigma_n,crit = {} MPa |\n",
                     pm(p.fit.fit, "break_1_sigma3_MPa"), md(p.critical_sigma_n_MPa));
  if (!a.trilinear.fit.names.empty()) {
    const auto& t = a.trilinear.fit;
    out += fmt::format("| three-branch friction angles (°) | {}, {}, {} | 65, ~40, ~20 | breaks fitted |\n",
                       pm(t, "phi_1_deg"), pm(t, "phi_2_deg"), pm(t, "phi_3_deg"));
    out += fmt::format("| three-branch breaks sigma3 (MPa) | {}, {} | 2 (assumed), 15 | |\n",
                       pm(t, "break_1_sigma3_MPa"), pm(t, "break_2_sigma3_MPa"));
  }
  out += "\nStresses in MPa, compression positive; a tensile strength is negative. "
         "All fits are least squares on sigma1.\n";
  return out;
}

std::string curves_csv(const DegradationAnalysis& a) {
  const double sci = a.intact.sigma_ci_MPa;
  double hi = 0;
  for (const auto& r : a.points) hi = std::max(hi, r.point.sigma3_MPa);
  hi *= 1.05;
  const auto gsi_app = hoek_brown_from_gsi(sci, {a.confined.gsi_fit.value("gsi"), a.intact.m_b, a.def.D, a.def.C_m, a.def.C_s});
  auto s_held = a.gsi_eq.hb;
  s_held.s = a.confined.s_fit.value("s");
  std::string out = csv_line({"sigma3_MPa", "sigma3_over_sigma_ci", "intact_MPa", "gsi_eq_MPa", "gsi_apparent_MPa",
                              "s_a_mb_held_MPa", "patton_MPa"});
  const int n = 200;
  const double lo = std::min(tensile_strength_MPa(a.intact), 0.0);
  for (int k = 0; k <= n; ++k) {
    const double s3 = lo + (hi - lo) * k / n;
    auto above_tension = [&](const HoekBrown& hb) {
      return s3 >= tensile_strength_MPa(hb) ? csv_number(sigma1_MPa(hb, s3)) : std::string();
    };
    out += csv_line({csv_number(s3), csv_number(s3 / sci), above_tension(a.intact), above_tension(a.gsi_eq.hb),
                     above_tension(gsi_app), above_tension(s_held),
                     s3 >= 0 ? csv_number(sigma1_MPa(a.patton.fit.envelope, s3)) : std::string()});
  }
  return out;
}

namespace {

std::string plot_script(const DegradationAnalysis& a) {
  const double sci = a.intact.sigma_ci_MPa;
  // Grey arrow (the paper's): from HB(GSI_eq) up to the apparent-GSI envelope at a confined sigma3.
  double s3_arrow = 0;
  for (const auto& r : a.points) s3_arrow = std::max(s3_arrow, r.point.sigma3_MPa);
  s3_arrow *= 0.6;
  const auto gsi_app = hoek_brown_from_gsi(sci, {a.confined.gsi_fit.value("gsi"), a.intact.m_b, a.def.D, a.def.C_m, a.def.C_s});
  const double y0 = sigma1_MPa(a.gsi_eq.hb, s3_arrow) / sci, y1 = sigma1_MPa(gsi_app, s3_arrow) / sci;
  const double xc = a.confined.sigma3_threshold_MPa / sci;
  return "# gnuplot script written by gbmlab: sigma1/sigma_ci against sigma3/sigma_ci.\n"
         "# Re-run with `gnuplot figure12.gp` in this folder; it writes figure12.png and figure12.svg.\n" +
         gnuplot_preamble("figure12.png", 1100, 800) + fmt::format(R"(set datafile separator ','
set xlabel 'σ_3 / σ_{{ci}}   (σ_{{ci}} = {sci:.1f} MPa, compression positive)'
set ylabel 'σ_1 / σ_{{ci}}'
set key left top box opaque
set grid
set xzeroaxis
set arrow 1 from {x:.5f},{y0:.5f} to {x:.5f},{y1:.5f} lc rgb '#888888' lw 4 filled
set arrow 2 from {xc:.5f}, graph 0 to {xc:.5f}, graph 1 nohead dt 3 lc rgb '#555555'
set label 1 'confined: σ_3 > {ratio:g} σ_{{ci}}' at {xc:.5f}, graph 0.05 offset 0.5,0 tc rgb '#555555'
set label 2 sprintf('GSI %.1f → %.1f', {gsi_eq}, {gsi_app}) at {x:.5f},{ymid:.5f} offset 1,0 tc rgb '#555555'
set title 'Damaged rock against Hoek-Brown / GSI (after Bahrani et al., Figure 12)'
plot 'figure12_curves.csv' skip 1 using 2:($3/{sci}) with lines lw 2 lc rgb '#1f4e9c' title 'intact HB (s = 1)', \
     '' skip 1 using 2:($4/{sci}) with lines lw 2 lc rgb '#c0392b' title sprintf('GSI_{{eq}} = %.1f (C_s = {cs:.1f})', {gsi_eq}), \
     '' skip 1 using 2:($5/{sci}) with lines lw 2 dt 2 lc rgb '#27ae60' title sprintf('apparent GSI = %.1f (confined fit)', {gsi_app}), \
     '' skip 1 using 2:($7/{sci}) with lines lw 1 dt 4 lc rgb '#7f8c8d' title 'two-branch Mohr-Coulomb (Patton)', \
     'intact_points.csv' skip 1 using ($1/{sci}):($2/{sci}) with points pt 7 ps 1.2 lc rgb '#1f4e9c' title 'intact data', \
     'figure12_points.csv' skip 1 using 16:17 with points pt 5 ps 1.2 lc rgb '#c0392b' title 'damaged data'
set terminal svg size 1100,800 font 'Sans,11' background rgb 'white'
set output 'figure12.svg'.suffix
replot
unset output
)",
                     fmt::arg("sci", sci), fmt::arg("x", s3_arrow / sci), fmt::arg("y0", y0), fmt::arg("y1", y1),
                     fmt::arg("ymid", 0.5 * (y0 + y1)),
                     fmt::arg("xc", xc), fmt::arg("ratio", a.def.confined_ratio), fmt::arg("gsi_eq", a.gsi_eq.gsi),
                     fmt::arg("gsi_app", a.confined.gsi_fit.value("gsi")),
                     fmt::arg("cs", C_s_of({a.gsi_eq.gsi, 1, a.def.D, a.def.C_m, a.def.C_s})));
}

}  // namespace

std::vector<std::string> degradation_report_files(bool with_plot) {
  std::vector<std::string> names{"figure12_points.csv", "figure12_points.md", "summary.md",       "summary.json",
                                 "figure12_curves.csv", "intact_points.csv",  "figure12.gp"};
  if (with_plot) names.insert(names.end(), {"figure12.png", "figure12.svg"});
  return names;
}

void add_degradation_report(OutputSet& out, const DegradationAnalysis& a, bool with_plot) {
  out.add("figure12_points.csv", points_csv(a));
  out.add("figure12_points.md", points_markdown(a));
  out.add("summary.md", summary_markdown(a));
  out.add("summary.json", gbmlab::json_text(to_json(a)) + "\n");
  out.add("figure12_curves.csv", curves_csv(a));
  std::string intact = csv_line({"sigma3_MPa", "sigma1_MPa"});
  for (const auto& p : a.intact_points) intact += csv_line({csv_number(p.sigma3_MPa), csv_number(p.sigma1_MPa)});
  out.add("intact_points.csv", intact);
  out.add("figure12.gp", plot_script(a));
  if (with_plot) {
    out.reserve("figure12.png");
    out.reserve("figure12.svg");
  }
}

void render_degradation_plot(const OutputSet& out) {
  run_gnuplot(out.dir(), "figure12.gp", {"figure12.png", "figure12.svg"});
}

}  // namespace gbmlab::reports
