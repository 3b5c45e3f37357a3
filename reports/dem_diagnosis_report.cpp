#include "reports/dem_diagnosis_report.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "common/csv.hpp"
#include "common/gnuplot_preamble.hpp"
#include "common/json_text.hpp"
#include "dem/lab/lab_output.hpp"
#include "reports/json.hpp"

namespace gbmlab::reports {
namespace {

using dem_diagnosis::DemDiagnosis;

std::string g4(double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : "–"; }

// "lower–upper", an end on the parameter's bound marked: there the chi-square stays within the quantile.
std::string interval_text(const fitting::ProfileInterval& i) {
  if (!i.message.empty()) return "no profile: " + i.message;
  return fmt::format("{}{}–{}{}", g4(i.lower), i.lower_at_bound ? " (bound)" : "", g4(i.upper), i.upper_at_bound ? " (bound)" : "");
}
double z(double pred, const fitting::Observation& o) { return (pred - o.value) / o.sigma; }
bool confirmed(const DemDiagnosis& d) { return !d.dem_final_responses.empty(); }
// A confirmed response of row k, NaN where the run failed.
double dem_at(const std::vector<double>& v, std::size_t k) { return k < v.size() ? v[k] : std::nan(""); }

const dem_diagnosis::DemEffect* effect(const DemDiagnosis& d, const std::string& name) {
  for (const auto& e : d.catalogue)
    if (e.name == name) return &e;
  return nullptr;
}

std::string value_at(const fitting::PowerCurve& c, double power) {
  const double v = c.value_for(power);
  return std::isfinite(v) ? g4(v) : fmt::format("beyond {}", g4(c.points.empty() ? c.absent : c.points.back().value));
}

nlohmann::json power_json(const std::vector<DemDiagnosis::PowerDesign>& designs) {
  nlohmann::json a = nlohmann::json::array();
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  for (const auto& d : designs) {
    nlohmann::json curves = nlohmann::json::array();
    for (const auto& c : d.curves) {
      nlohmann::json points = nlohmann::json::array();
      for (const auto& p : c.points)
        points.push_back({{"value", p.value}, {"lambda", p.twin.lambda}, {"lambda_unfitted", p.twin.lambda_unfitted},
                          {"fitted_delta_chi2", p.twin.fitted_delta_chi2},
                          {"threshold", p.twin.threshold}, {"power", p.twin.power}, {"named", p.twin.named}});
      curves.push_back({{"effect", c.effect}, {"parameter", c.parameter}, {"unit", c.unit}, {"absent", c.absent}, {"level", c.level},
                        {"value_at_50_percent", number(c.value_for(0.5))}, {"value_at_80_percent", number(c.value_for(0.8))},
                        {"twins", points}});
    }
    a.push_back({{"model_seeds", d.noise.model_seeds}, {"specimens_per_row", d.noise.specimens_per_row}, {"curves", curves}});
  }
  return a;
}

std::string power_markdown(const DemDiagnosis& r) {
  if (r.power.empty()) return {};
  const auto& as_run = r.power.front();
  std::string out = fmt::format(
      "## What these rows can show: each candidate's test on noise-free twins\n\n"
      "A twin of the measured file: the surrogates' prediction at the null fit's base with one effect at a value, in place of "
      "every measured value, each row keeping its sigma above. On it the null misses by lambda, the noncentrality of the "
      "candidate's test; the power is the chance that a file like it clears the bar to be named (the test's critical value "
      "at alpha / candidates, or the AICc rule's penalty when higher), and the twin's own diagnosis names what a typical "
      "such file gets (a rival that mimics the effect wins there too). lambda0: the same twin against the base with the "
      "effect off and not refitted, the effect's whole size; what lambda lacks of it the refitted base parameters mimic. "
      "Values in fit coordinates, as in the rounds above.\n\nAs run ({} model seeds, one measured specimen per row):\n\n"
      "| effect | parameter (absent) | 50 % power at | 80 % power at | twins: value, lambda (lambda0), power, named |\n"
      "|---|---|---:|---:|---|\n",
      as_run.noise.model_seeds);
  for (const auto& c : as_run.curves) {
    std::vector<std::string> cells;
    for (const auto& p : c.points)
      cells.push_back(fmt::format("{}: {} ({}), {:.2f}, {}", g4(p.value), g4(p.twin.lambda), g4(p.twin.lambda_unfitted), p.twin.power,
                                  p.twin.named));
    out += fmt::format("| {} | {} {}({}) | {} | {} | {} |\n", c.effect, c.parameter, c.unit.empty() ? "" : "[" + c.unit + "] ",
                       g4(c.absent), value_at(c, 0.5), value_at(c, 0.8), fmt::join(cells, "; "));
  }
  if (r.power.size() > 1) {
    out += "\nThe value at 80 % power with more model seeds and more measured specimens per row (each row their mean), the "
           "same surrogates (their error stays):\n\n| effect |";
    std::string rule = "|---|";
    for (const auto& d : r.power) {
      out += fmt::format(" {} seeds, {} per row |", d.noise.model_seeds, d.noise.specimens_per_row);
      rule += "---:|";
    }
    out += "\n" + rule + "\n";
    for (std::size_t k = 0; k < as_run.curves.size(); ++k) {
      std::vector<std::string> cells;
      for (const auto& d : r.power) cells.push_back(value_at(d.curves[k], 0.8));
      out += fmt::format("| {} | {} |\n", as_run.curves[k].effect, fmt::join(cells, " | "));
    }
  }
  return out + "\n";
}

// The crack counts in the order of the pictures' legend.
const std::vector<std::pair<std::string, std::string>> kCrackKinds{{"inter_tensile", "inter-grain tensile"},
                                                                   {"inter_shear", "inter-grain shear"},
                                                                   {"intra_tensile", "intra-grain tensile"},
                                                                   {"intra_shear", "intra-grain shear"},
                                                                   {"total", "total"}};

int count_of(const dem_diagnosis::CrackRun& c, const std::string& kind) {
  const auto it = c.cracks.find(kind);
  return it == c.cracks.end() ? 0 : it->second;
}

std::string where_of(const dem_diagnosis::CrackRun& c) {
  if (c.test == "ucs") return "UCS";
  if (c.test == "tension") return "tension";
  return fmt::format("sigma3 = {} MPa", c.response.substr(c.response.find('@') + 1));
}

std::string picture_of(const dem_diagnosis::CrackRun& c) { return fmt::format("cracks_{}.png", c.label); }

// Both pictures from one script: cracks_<label>.png from cracks_<label>.dat and its grains.
std::string cracks_script(const DemDiagnosis& r) {
  std::string out;
  for (const auto& c : r.crack_runs) {
    dem::CrackPicture p;
    p.width_mm = 1e3 * c.width_m, p.height_mm = 1e3 * c.height_m;
    p.png = picture_of(c);
    p.grains = fmt::format("cracks_{}_grains.dat", c.label);
    p.cracks = fmt::format("cracks_{}.dat", c.label);
    p.written_by = "gbmlab diagnose --model dem-gbm";
    p.title = fmt::format("{}: {}, seed {}: {} cracks, peak {} MPa", c.label, where_of(c), c.seed, count_of(c, "total"), g4(c.value_MPa));
    out += crack_picture_script(p);
  }
  return out;
}

nlohmann::json refinement_json(const DemDiagnosis::Refinement& f) {
  return {{"overrides", f.overrides}, {"run", f.run}, {"effects_added", f.added}, {"row", f.row},
          {"surrogate_MPa", f.surrogate_MPa}, {"dem_MPa", f.dem_MPa}, {"z_surrogate_error", f.z},
          {"chi2_surrogate", f.chi2_surrogate}, {"chi2_dem", f.chi2_dem}};
}

// KEY=VALUE with a number shown to 6 digits (the override applied keeps every digit; the JSON has it).
std::string readable_override(const std::string& o) {
  const auto eq = o.find('=');
  if (eq == std::string::npos) return o;
  const auto v = parse_finite(std::string_view(o).substr(eq + 1));
  return v ? fmt::format("{}={:.6g}", o.substr(0, eq), *v) : o;
}

// A final fit the surrogates missed, learned before the diagnosis reran, and how the reported one fares.
std::string refinement_markdown(const DemDiagnosis& r) {
  std::string out;
  if (!r.refinements.empty()) {
    out += fmt::format("**The surrogates were refined {} time{}:** the final fit, run by the DEM, missed their prediction "
                       "by more than {} times their leave-one-out error on some row; the point joined the design and the "
                       "diagnosis reran.\n\n"
                       "| pass | the fit's point | named | row missed most | surrogates | DEM | z | chi-square: surrogates | DEM |\n"
                       "|---:|---|---|---|---:|---:|---:|---:|---:|\n",
                       r.refinements.size(), r.refinements.size() == 1 ? "" : "s", g4(r.refine_z));
    for (std::size_t k = 0; k < r.refinements.size(); ++k) {
      const auto& f = r.refinements[k];
      std::vector<std::string> shown;
      for (const auto& o : f.overrides) shown.push_back(readable_override(o));
      out += fmt::format("| {} | `{}` | {} | {} | {} | {} | {:+.1f} | {} | {} |\n", k + 1, fmt::join(shown, " "),
                         f.added.empty() ? "none" : fmt::format("{}", fmt::join(f.added, ", ")), f.row, g4(f.surrogate_MPa),
                         g4(f.dem_MPa), f.z, g4(f.chi2_surrogate), g4(f.chi2_dem));
    }
    out += "\n";
  }
  const auto& c = r.final_check;
  if (!c.row.empty())
    out += fmt::format("The final fit run by the DEM misses the surrogates most at {}: {} MPa predicted, {} run, z = {:+.1f} in "
                       "units of their leave-one-out error{}.\n\n",
                       c.row, g4(c.surrogate_MPa), g4(c.dem_MPa), c.z,
                       std::abs(c.z) <= r.refine_z
                           ? fmt::format(" (within {} times it: confirmed)", g4(r.refine_z))
                           : fmt::format(" (beyond {} times it, after {} refinements: not confirmed)", g4(r.refine_z), r.refinements.size()));
  return out;
}

}  // namespace

nlohmann::json to_json(const DemDiagnosis& r) {
  using nlohmann::json;
  const auto& d = r.diagnosis;
  const json rounds = rounds_json(d);
  const json points = points_json(r.observations, d);
  json mechanism = json::array();
  for (const auto& name : d.added)
    if (const auto* e = effect(r, name)) mechanism.push_back({{"effect", name}, {"mechanism", e->mechanism}});
  return {{"model", d.model},
          {"effect", d.added.empty() ? json(nullptr) : json(d.added.front())},
          {"effects_added", d.added},
          {"mechanism", mechanism},
          {"parameters", fitted_parameters(d.final_fit)},
          {"final_overrides", r.final_overrides},
          {"gap_before", r.surrogate.before_MPa},
          {"gap_after", r.surrogate.after_MPa},
          {"gap_units", "MPa (RMS of simulation - measurement over the simulated rows; sigma_t for tension rows)"},
          {"chi2_before", r.surrogate.chi2_before},
          {"chi2_after", r.surrogate.chi2_after},
          {"confined",
           {{"sigma3_threshold_MPa", r.confined_threshold_MPa},
            {"n", r.confined_n},
            {"gap_before_MPa", r.surrogate.confined_before_MPa},
            {"gap_after_MPa", r.surrogate.confined_after_MPa},
            {"shrink_fraction", r.surrogate.confined_shrink()}}},
          {"dem_confirmation",
           confirmed(r) ? json{{"seeds", r.seeds},
                               {"base_responses", r.dem_base_responses},
                               {"final_responses", r.dem_final_responses},
                               {"gap_before_MPa", r.dem.before_MPa},
                               {"gap_after_MPa", r.dem.after_MPa},
                               {"confined_gap_before_MPa", r.dem.confined_before_MPa},
                               {"confined_gap_after_MPa", r.dem.confined_after_MPa},
                               {"confined_shrink_fraction", r.dem.confined_shrink()},
                               {"chi2_before", r.dem.chi2_before},
                               {"chi2_after", r.dem.chi2_after},
                               {"run", r.final_check.run},
                               {"refine_z", r.refine_z},
                               {"largest_miss", refinement_json(r.final_check)}}
                        : json{{"error", r.dem_error}}},
          {"refinements", [&] {
             json a = json::array();
             for (const auto& f : r.refinements) a.push_back(refinement_json(f));
             return a;
           }()},
          {"null_restarted", d.null_restarted},
          {"cracks", [&] {
             json a = json::array();
             for (const auto& c : r.crack_runs)
               a.push_back({{"label", c.label}, {"response", c.response}, {"test", c.test}, {"seed", c.seed},
                            {"value_MPa", c.value_MPa}, {"counts", c.cracks}, {"picture", picture_of(c)}});
             return a;
           }()},
          {"rounds", rounds},
          {"ranking", rounds.empty() ? json::array() : rounds.front()["ranking"]},
          {"power", power_json(r.power)},
          {"points", points},
          {"rows_not_simulated", r.not_simulated},
          {"noise",
           {{"form", "sd^2 = (cv y)^2 + (cv y)^2 / n_seeds + sd_surrogate^2, a row's own sigma1_sd_MPa in place of the first term: y the row's prediction by the null fit, cv per test kind over the material as given on scatter_packings independent packings (the model's seeds and the scatter seeds), its square times nu / (nu - 2) with nu = scatter_packings - 1, sd_surrogate the RMS leave-one-out error of the surrogates; shared between rows (generalised chi-square): the model's packings by every row, correlated between responses as seed_correlation, a surrogate's error by the rows of its response, a specimen's draw by its rows"},
            {"seed_cv", r.seed_cv},
            {"seed_correlation", r.seed_correlation},
            {"scatter_packings", r.scatter_sample},
            {"surrogate_error_MPa", r.surrogate_error_MPa},
            {"seeds", r.seeds}}},
          {"dem_points", r.dem_points},
          {"tests_at_strain_limit", r.tests_at_strain_limit},
          {"wall_time_s", r.wall_seconds},
          {"tests_kept", r.tests_kept},
          {"test_time_s", r.test_seconds},
          {"verdict", d.verdict}};
}

std::string dem_diagnosis_markdown(const DemDiagnosis& r) {
  const auto& d = r.diagnosis;
  std::string out = "# Diagnosis: the grain-based DEM against the measured data\n\n";
  const auto& gap = r.surrogate;
  const std::string by_dem = confirmed(r) ? fmt::format("; run by the DEM {} -> {} MPa ({:+.0f} %)", g4(r.dem.confined_before_MPa),
                                                        g4(r.dem.confined_after_MPa), -100 * r.dem.confined_shrink())
                                          : std::string();
  out += d.added.empty()
             ? "**No mechanism added: " + d.verdict + "**\n\n"
             : fmt::format("**Added {}: chi-square {} -> {}; RMS gap {} -> {} MPa; confined range {} -> {} MPa ({:+.0f} %){}.**\n\n",
                           fmt::join(d.added, ", "), g4(gap.chi2_before), g4(gap.chi2_after), g4(gap.before_MPa),
                           g4(gap.after_MPa), g4(gap.confined_before_MPa), g4(gap.confined_after_MPa),
                           -100 * gap.confined_shrink(), by_dem);
  for (const auto& name : d.added)
    if (const auto* e = effect(r, name)) out += fmt::format("- {}: {}.\n", name, e->mechanism);
  if (!d.added.empty()) out += "\n";
  out += fmt::format("{} DEM points ({} seeds each; the {} tests kept under runs/ took {:.0f} s on one thread each, this run "
                     "{:.0f} s). Noise of every row: the seed-to-seed scatter (coefficient "
                     "of variation {}, from {} packings of the material as given, its square times nu / (nu - 2) for the estimate's "
                     "nu degrees of freedom) of the measured specimen and of the model's mean over its seeds, relative to the row's "
                     "value under the null fit (a row's own sigma1_sd_MPa in place of the measured specimen's part), and the surrogates' leave-one-out error; the model's seeds are one draw behind every row, "
                     "correlated between tests as one packing's are (the chi-square is the generalised one).\n\n",
                     r.dem_points, r.seeds, r.tests_kept, r.test_seconds, r.wall_seconds, [&] {
                       std::string s;
                       for (const auto& [g, cv] : r.seed_cv) s += fmt::format("{}{} {:.1f} %", s.empty() ? "" : ", ", g, 100 * cv);
                       return s;
                     }(), r.scatter_sample);
  if (r.tests_at_strain_limit)
    out += fmt::format("{} compression tests were still hardening at the strain limit: their strength is the largest "
                       "stress within it.\n\n",
                       r.tests_at_strain_limit);
  if (!r.not_simulated.empty())
    out += fmt::format("Rows not simulated (other confinement levels, true-triaxial rows): lines {}.\n\n", fmt::join(r.not_simulated, ", "));
  out += "| gap (RMS of simulation - measurement) | before | after |\n|---|---:|---:|\n";
  out += fmt::format("| all simulated rows (MPa) | {} | {} |\n", g4(r.surrogate.before_MPa), g4(r.surrogate.after_MPa));
  out += fmt::format("| confined, sigma3 > {} MPa (n = {}) | {} | {} |\n", g4(r.confined_threshold_MPa), r.confined_n,
                     g4(r.surrogate.confined_before_MPa), g4(r.surrogate.confined_after_MPa));
  out += fmt::format("| chi-square over the rows (generalised) | {} | {} |\n", g4(r.surrogate.chi2_before), g4(r.surrogate.chi2_after));
  if (confirmed(r)) {
    out += fmt::format("| run by the DEM: all simulated rows (MPa) | {} | {} |\n", g4(r.dem.before_MPa), g4(r.dem.after_MPa));
    out += fmt::format("| run by the DEM: confined (MPa) | {} | {} ({:+.0f} %) |\n", g4(r.dem.confined_before_MPa),
                       g4(r.dem.confined_after_MPa), -100 * r.dem.confined_shrink());
    out += fmt::format("| run by the DEM: chi-square (generalised) | {} | {} |\n\n", g4(r.dem.chi2_before), g4(r.dem.chi2_after));
    out += fmt::format("Before and after: the base as given and the final fit. The first rows are the surrogates' "
                       "predictions; the \"run by the DEM\" rows are DEM suites at those two points on the model's {} seeds "
                       "and specimens. z uses each row's sigma below; the RMS gaps in MPa weigh every row alike, so a "
                       "row of large scatter can grow while the fit closes the gap where the noise is small.\n\n",
                       r.seeds);
    if (r.dem.chi2_after > r.dem.chi2_before && r.surrogate.chi2_after <= r.surrogate.chi2_before)
      out += fmt::format("**The DEM does not confirm the final fit:** run by the DEM its chi-square is {} against the base's "
                         "{}, where the surrogates predict {} against {}. The surrogates are wrong at the final point by more "
                         "than their leave-one-out error says; the base as given is the better model until DEM points there "
                         "say otherwise.\n\n",
                         g4(r.dem.chi2_after), g4(r.dem.chi2_before), g4(r.surrogate.chi2_after), g4(r.surrogate.chi2_before));
  } else {
    out += fmt::format("\nThe final fit could not be run by the DEM: {}\n\n", r.dem_error);
  }
  out += refinement_markdown(r);
  out += "## Where the base simulation disagrees (z = (simulation - data) / sigma)\n\n";
  for (const auto& g : d.base_where.groups)
    out += fmt::format("- {}: n = {}, mean z = {:+.2f}, {} beyond |z| > 2\n", g.group, g.n, g.mean_z, g.beyond_noise);
  for (const auto& rg : d.base_where.ranges)
    out += fmt::format("- {} at sigma3 {}–{} MPa: {} rows {} (mean z = {:+.1f})\n", rg.group, g4(rg.x_from), g4(rg.x_to), rg.n,
                       rg.mean_z < 0 ? "under-predicted" : "over-predicted", rg.mean_z);
  out += fmt::format("- trend of z with sigma3: {:+.3g} per MPa (t = {:.1f})\n\n", d.base_where.trend_slope, d.base_where.trend_t);
  for (std::size_t k = 0; k < d.rounds.size(); ++k) {
    const auto& round = d.rounds[k];
    out += fmt::format("## Round {} (model: {})\n\n| effect | delta chi2 | extra | p | delta AICc | delta BIC | significant | fitted |\n"
                       "|---|---:|---:|---:|---:|---:|:-:|---|\n",
                       k + 1, round.active.empty() ? std::string("base") : fmt::format("base + {}", fmt::join(round.active, " + ")));
    for (const auto& s : round.ranking) {
      std::string fitted;
      for (std::size_t q = 0; q < s.fit.names.size(); ++q)
        if (s.fit.names[q].rfind(s.effect + ".", 0) == 0) {
          fitted += fmt::format("{} = {} ± {}", s.fit.names[q].substr(s.effect.size() + 1), g4(s.fit.values[q]), g4(s.fit.std_err[q]));
          const auto i = std::find_if(s.intervals.begin(), s.intervals.end(),
                                      [&](const auto& x) { return x.parameter == s.fit.names[q]; });
          if (i != s.intervals.end()) fitted += fmt::format(" (95 %: {})", interval_text(*i));
          fitted += "; ";
        }
      out += fmt::format("| {}{} | {} | {} | {:.2g} | {} | {} | {} | {} |\n", s.effect,
                         round.chosen && *round.chosen == s.effect ? " ⟵ chosen" : "", g4(s.delta_chi2), s.extra, s.p_value,
                         g4(s.delta_aicc), g4(s.delta_bic), s.significant ? "yes" : "no", fitted);
    }
    out += "\n";
    if (k == 0 && d.null_restarted)
      out += "The null was fitted from another start across the base's bounds: from the given base the fit stopped "
             "higher.\n\n";
  }
  out += power_markdown(r);
  if (r.crack_runs.size() == 2) {
    const auto &base = r.crack_runs[0], &final = r.crack_runs[1];
    out += fmt::format("## How the base and the final model break ({}, seed {})\n\n"
                       "The same specimen tested to the end of the test in both; cracks at the end.\n\n"
                       "| cracks | base | final |\n|---|---:|---:|\n",
                       where_of(base), base.seed);
    for (const auto& [kind, name] : kCrackKinds)
      out += fmt::format("| {} | {} | {} |\n", name, count_of(base, kind), count_of(final, kind));
    out += fmt::format("| peak (MPa) | {} | {} |\n\n", g4(base.value_MPa), g4(final.value_MPa));
    std::vector<std::string> pictures;
    for (const auto& c : r.crack_runs) pictures.push_back(fmt::format("![{}]({})", c.label, picture_of(c)));
    out += fmt::format("{}\n\n", fmt::join(pictures, " "));
  }
  out += "## Per row\n\n| row | sigma3 MPa | measured | sigma | base | z | final | z | base (DEM) | final (DEM) |\n"
         "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t k = 0; k < r.observations.size(); ++k) {
    const auto& o = r.observations[k];
    out += fmt::format("| {} | {} | {} | {} | {} | {:+.1f} | {} | {:+.1f} | {} | {} |\n", o.label, g4(o.x), g4(o.value), g4(o.sigma),
                       g4(d.base_responses[k]), z(d.base_responses[k], o), g4(d.final_responses[k]), z(d.final_responses[k], o),
                       g4(dem_at(r.dem_base_responses, k)), g4(dem_at(r.dem_final_responses, k)));
  }
  out += fmt::format("\nThe final model as material overrides: `{}`\n", fmt::join(r.final_overrides, "` `"));
  return out;
}

std::vector<std::string> dem_diagnosis_report_files(bool with_plot) {
  std::vector<std::string> f{"diagnosis.md", "diagnosis.json", "disagreement.csv", "diagnosis.gp", "cracks.gp"};
  for (const char* label : {"base", "final"}) {
    f.push_back(fmt::format("cracks_{}.dat", label));
    f.push_back(fmt::format("cracks_{}_grains.dat", label));
    if (with_plot) f.push_back(fmt::format("cracks_{}.png", label));
  }
  if (with_plot) f.push_back("diagnosis.png");
  return f;
}

void add_dem_diagnosis_report(OutputSet& out, const DemDiagnosis& r, bool with_plot) {
  out.add("diagnosis.md", dem_diagnosis_markdown(r));
  out.add("diagnosis.json", gbmlab::json_text(to_json(r)) + "\n");
  std::string csv = csv_line({"row", "group", "sigma3_MPa", "measured_MPa", "sigma_MPa", "base_MPa", "final_MPa", "line",
                              "base_dem_MPa", "final_dem_MPa"});
  for (std::size_t k = 0; k < r.observations.size(); ++k) {
    const auto& o = r.observations[k];
    auto dem = [&](const std::vector<double>& v) { return k < v.size() ? csv_number(v[k]) : std::string(); };
    csv += csv_line({o.label, o.group, csv_number(o.x), csv_number(o.value), csv_number(o.sigma),
                     csv_number(r.diagnosis.base_responses[k]), csv_number(r.diagnosis.final_responses[k]), std::to_string(o.line),
                     dem(r.dem_base_responses), dem(r.dem_final_responses)});
  }
  out.add("disagreement.csv", csv);
  const std::string added = r.diagnosis.added.empty() ? std::string("nothing added") : fmt::format("{}", fmt::join(r.diagnosis.added, " + "));
  out.add("diagnosis.gp", "# gnuplot script written by gbmlab diagnose --model dem-gbm; re-run with `gnuplot diagnosis.gp` here.\n" +
                              gnuplot_preamble("diagnosis.png", 1000, 700) + fmt::format(R"(set datafile separator ','
set xlabel 'σ_3 (MPa)'
set ylabel 'σ_1 at peak (MPa)'
set key left top box opaque
set grid
set title 'DEM diagnosis: lab data, base simulation and base + {}' noenhanced
comp(c) = strcol(2) eq "tension" ? NaN : c
plot 'disagreement.csv' skip 1 using 3:(comp($4)):5 with yerrorbars pt 7 ps 1.2 lc rgb '#333333' title 'lab (± σ used)', \
     '' skip 1 using 3:(comp($6)) with linespoints pt 4 lw 2 lc rgb '#c0392b' title 'base (surrogate)', \
     '' skip 1 using 3:(comp($7)) with linespoints pt 6 lw 2 lc rgb '#27ae60' title 'final (surrogate)', \
     '' skip 1 using 3:(comp($9)) with points pt 5 ps 1.3 lc rgb '#c0392b' title 'base, run by the DEM', \
     '' skip 1 using 3:(comp($10)) with points pt 7 ps 1.3 lc rgb '#27ae60' title 'final, run by the DEM'
unset output
)",
                                      added));
  if (with_plot) out.reserve("diagnosis.png");
  if (r.crack_runs.empty()) return;
  out.add("cracks.gp", cracks_script(r));
  for (const auto& c : r.crack_runs) {
    out.add(fmt::format("cracks_{}.dat", c.label), c.cracks_dat);
    out.add(fmt::format("cracks_{}_grains.dat", c.label), c.grains_dat);
    if (with_plot) out.reserve(picture_of(c));
  }
}

std::vector<std::string> crack_pictures(const DemDiagnosis& r) {
  std::vector<std::string> f;
  for (const auto& c : r.crack_runs) f.push_back(picture_of(c));
  return f;
}

}  // namespace gbmlab::reports
