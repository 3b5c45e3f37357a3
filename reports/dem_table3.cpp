#include "reports/dem_table3.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <gsl/gsl_statistics_double.h>

#include "common/csv.hpp"
#include "common/error.hpp"
#include "reports/gnuplot.hpp"

namespace gbmlab::reports {

std::vector<PublishedValue> read_published_table3(const std::filesystem::path& path) {
  const auto t = CsvTable::read(path);
  const auto c_mat = t.column("material"), c_prop = t.column("property"), c_lab = t.column("lab"), c_gbm = t.column("paper_gbm");
  std::vector<PublishedValue> out;
  for (const auto& row : t.rows()) {
    PublishedValue v{t.text(row, c_mat), t.text(row, c_prop), t.number(row, c_lab), t.number(row, c_gbm)};
    if (!(v.paper_gbm > 0)) t.fail(row, c_gbm, "must be positive");
    out.push_back(std::move(v));
  }
  return out;
}

namespace {

std::vector<double> per_seed(const SimulatedMaterial& m, const std::string& property) {
  if (property == "UCS_MPa") return m.ucs_MPa;
  if (property == "E_GPa") return m.E_GPa;
  if (property == "sigma_t_MPa") return m.sigma_t_MPa;
  if (property == "sigma_t_over_UCS") {
    if (m.sigma_t_MPa.size() != m.ucs_MPa.size())
      throw_input_error("", 0, m.material, "sigma_t/UCS needs a tension and a UCS test for every seed");
    std::vector<double> r;
    for (std::size_t k = 0; k < m.ucs_MPa.size(); ++k) r.push_back(m.sigma_t_MPa[k] / m.ucs_MPa[k]);
    return r;
  }
  throw_input_error("", 0, "property", "unknown property '{}'", property);
}

}  // namespace

SeedStats seed_stats(const std::vector<double>& v) {
  if (v.empty()) return {};
  SeedStats s{gsl_stats_mean(v.data(), 1, v.size()), 0, v.size()};
  if (v.size() > 1) s.sd = gsl_stats_sd_m(v.data(), 1, v.size(), s.mean);
  return s;
}

std::vector<Table3Row> table3_rows(const std::vector<PublishedValue>& paper, const std::vector<SimulatedMaterial>& sims) {
  std::vector<Table3Row> rows;
  for (const auto& m : sims) {
    bool any = false;
    for (const auto& p : paper) {
      if (p.material != m.material) continue;
      const auto values = per_seed(m, p.property);
      if (values.empty()) throw_input_error("", 0, m.material, "no simulated {} (no seeds with that test)", p.property);
      const auto s = seed_stats(values);
      Table3Row r{m.material, p.property, p.lab, p.paper_gbm, s.mean, s.sd, s.n, s.mean / p.paper_gbm};
      r.aim = p.property == "sigma_t_over_UCS" ? 0.0 : m.aim;
      r.within_aim = r.aim == 0 || std::abs(r.ratio - 1) <= r.aim;
      rows.push_back(r);
      any = true;
    }
    if (!any) throw_input_error("", 0, m.material, "the published table has no rows for this material");
  }
  return rows;
}

std::string table3_csv(const std::vector<Table3Row>& rows) {
  std::string csv = csv_line({"material", "property", "lab", "paper_gbm", "gbmlab_mean", "gbmlab_sd", "n_seeds",
                              "ratio_to_paper_gbm", "aim_rel", "within_aim"});
  for (const auto& r : rows)
    csv += csv_line({r.material, r.property, csv_number(r.lab), csv_number(r.paper_gbm), csv_number(r.mean), csv_number(r.sd),
                     std::to_string(r.n), csv_number(r.ratio), r.aim > 0 ? csv_number(r.aim) : "",
                     r.aim > 0 ? (r.within_aim ? "yes" : "no") : ""});
  return csv;
}

nlohmann::json table3_json(const std::vector<Table3Row>& rows) {
  auto out = nlohmann::json::array();
  for (const auto& r : rows)
    out.push_back({{"material", r.material}, {"property", r.property}, {"lab", r.lab}, {"paper_gbm", r.paper_gbm},
                   {"gbmlab_mean", r.mean}, {"gbmlab_sd", r.sd}, {"n_seeds", r.n}, {"ratio_to_paper_gbm", r.ratio},
                   {"aim", r.aim}, {"within_aim", r.within_aim}});
  return out;
}

std::string table3_markdown(const std::vector<Table3Row>& rows) {
  std::string md =
      "| material | property | lab | paper GBM | gbmlab (mean ± sd) | seeds | gbmlab / paper GBM | aim |\n"
      "|---|---|---:|---:|---:|---:|---:|---|\n";
  for (const auto& r : rows) {
    const int digits = r.property == "sigma_t_over_UCS" ? 3 : (r.paper_gbm < 1 ? 3 : 1);
    const auto aim = r.aim > 0 ? fmt::format("±{:.0f} %: {}", 100 * r.aim, r.within_aim ? "met" : "**missed**") : "—";
    md += fmt::format("| {} | {} | {:.{}f} | {:.{}f} | {:.{}f} ± {:.{}f} | {} | {:.2f} | {} |\n", r.material, r.property, r.lab,
                      digits, r.paper_gbm, digits, r.mean, digits, r.sd, digits, r.n, r.ratio, aim);
  }
  return md;
}

std::string envelopes_csv(const std::vector<SimulatedMaterial>& sims) {
  std::string csv = csv_line({"material", "source", "test", "sigma3_MPa", "sigma1_MPa", "sigma1_sd_MPa"});
  for (const auto& m : sims)
    for (const auto* data : {&m.envelope, &m.lab})
      for (const auto& p : data->points)
        csv += csv_line({m.material, data == &m.envelope ? "gbmlab" : "lab", std::string(rockmass::test_name(p.test)),
                         csv_number(p.sigma3_MPa), csv_number(p.sigma1_MPa), p.sd_MPa ? csv_number(*p.sd_MPa) : ""});
  return csv;
}

namespace {

// gnuplot blocks (one per material and source, in sims order: gbmlab then lab): sigma3 sigma1 sd.
std::string envelopes_dat(const std::vector<SimulatedMaterial>& sims) {
  std::string dat;
  for (const auto& m : sims)
    for (const auto* data : {&m.envelope, &m.lab}) {
      auto points = data->points;
      std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) { return a.sigma3_MPa < b.sigma3_MPa; });
      dat += fmt::format("# {} {}\n", m.material, data == &m.envelope ? "gbmlab" : "lab");
      // A tension row's spread is of sigma3 (= -sigma_t), not an error bar on sigma1 = 0.
      for (const auto& p : points)
        dat += fmt::format("{} {} {}\n", p.sigma3_MPa, p.sigma1_MPa, p.test == rockmass::TestKind::tension ? 0.0 : p.sd_MPa.value_or(0.0));
      dat += "\n\n";
    }
  return dat;
}

std::string envelopes_script(const std::vector<SimulatedMaterial>& sims) {
  static const char* colours[] = {"#1f4e9c", "#c0392b", "#27ae60", "#8e44ad"};
  std::string plot;
  for (std::size_t k = 0; k < sims.size(); ++k) {
    const auto* c = colours[k % 4];
    if (!plot.empty()) plot += ", \\\n     ";
    plot += fmt::format(
        "'envelopes.dat' index {0} using 1:2:3 with yerrorlines lw 2 pt 7 lc rgb '{1}' title '{2}: gbmlab (mean ± sd)', \\\n"
        "     'envelopes.dat' index {3} using 1:2 with points pt 4 ps 1.5 lw 2 lc rgb '{1}' title '{2}: lab'",
        2 * k, c, sims[k].material, 2 * k + 1);
  }
  return "# gnuplot script written by gbmlab: simulated envelopes beside the lab data.\n"
         "# Re-run with `gnuplot envelopes.gp` in this folder; it writes envelopes.png.\n" +
         gnuplot_preamble("envelopes.png", 1000, 750) + fmt::format(R"(set xlabel 'σ_3 [MPa] (tension tests at σ_3 = -σ_t)'
set ylabel 'σ_1 at peak [MPa]'
set key left top box opaque
set grid
set offsets graph 0.02, graph 0.04, graph 0.05, 0
set title 'Virtual lab (2D biaxial for triaxial) against Wombeyan marble'
plot {}
unset output
)",
                     plot);
}

}  // namespace

std::vector<std::string> dem_comparison_files(bool with_plot) {
  std::vector<std::string> f{"table3.csv", "table3.md", "envelopes.csv", "envelopes.dat", "envelopes.gp"};
  if (with_plot) f.push_back("envelopes.png");
  return f;
}

void add_dem_comparison(OutputSet& out, const std::vector<Table3Row>& rows, const std::vector<SimulatedMaterial>& sims,
                        bool with_plot) {
  out.add("table3.csv", table3_csv(rows));
  out.add("table3.md", table3_markdown(rows));
  out.add("envelopes.csv", envelopes_csv(sims));
  out.add("envelopes.dat", envelopes_dat(sims));
  out.add("envelopes.gp", envelopes_script(sims));
  if (with_plot) out.reserve("envelopes.png");
}

void render_dem_comparison_plot(const OutputSet& out) { run_gnuplot(out.dir(), "envelopes.gp", {"envelopes.png"}); }

}  // namespace gbmlab::reports
