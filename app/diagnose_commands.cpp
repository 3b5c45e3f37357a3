// gbmlab diagnose | diagnose-trials
#include <algorithm>
#include <map>
#include <memory>

#include <fmt/format.h>

#include "app/command.hpp"
#include "common/error.hpp"
#include "common/json_text.hpp"
#include "common/output_files.hpp"
#include "reports/diagnose_report.hpp"
#include "reports/gnuplot.hpp"
#include "reports/json.hpp"
#include "rockmass/hidden_effects.hpp"

namespace gbmlab::app {
namespace {

struct DiagnoseOptions {
  std::string model = "hb-gsi", intact, measured, out;
  std::vector<std::string> effects;
  double alpha = 0.05, confined_ratio = 0.08;
  bool as_json = false, force = false, no_plot = false;
};

fitting::DiagnoseDef diagnose_def(double alpha, const std::vector<std::string>& effects) {
  if (!(alpha > 0 && alpha < 1)) throw_input_error("", 0, "--alpha", "must lie in (0, 1), got {}", alpha);
  return {.alpha = alpha, .candidates = effects};
}

const std::vector<std::string> kModels{"hb-gsi"};

void run_diagnose(const DiagnoseOptions& o) {
  const auto def = diagnose_def(o.alpha, o.effects);
  require_range(o.confined_ratio, 0, 10, "--confined-ratio");
  const bool write = !o.out.empty(), with_plot = write && !o.no_plot;
  OutputSet pre(o.out, o.force);
  if (write) {
    if (with_plot && !reports::gnuplot_available())
      throw_input_error("", 0, "gnuplot", "not found; install it (the README's set-up does) or pass --no-plot");
    for (const auto& name : reports::diagnosis_report_files(with_plot)) pre.reserve(name);
    pre.check_writable();
  }
  const auto result = rockmass::diagnose_hb_gsi(rockmass::read_lab_csv(o.intact), rockmass::read_lab_csv(o.measured),
                                                def, o.confined_ratio);
  if (write) {
    OutputSet files(o.out, o.force);
    reports::add_diagnosis_report(files, result, with_plot);
    files.commit();
    if (with_plot) reports::render_diagnosis_plot(files);
    fmt::print(stderr, "gbmlab: diagnosis written to {}/ (diagnosis.md, diagnosis.json, disagreement.csv{})\n", o.out,
               with_plot ? ", diagnosis.png" : "");
  }
  print(o.as_json ? gbmlab::json_text(reports::to_json(result)) : reports::diagnosis_markdown(result));
}

struct TrialsOptions {
  std::string model = "hb-gsi", out;
  std::vector<std::string> variants{"known-sigma"};
  unsigned seeds = 10;
  double alpha = 0.05;
  bool force = false, as_json = false;
};

std::string variant_text(const rockmass::TrialVariant& v) {
  std::string noise = v.absolute > 0 && v.relative > 0 ? fmt::format("{} MPa + {:g} % of sigma1", v.absolute, 100 * v.relative)
                      : v.absolute > 0 ? fmt::format("{} MPa", v.absolute)
                                       : fmt::format("{:g} % of sigma1", 100 * v.relative);
  return fmt::format("noise {} ({:g} % of sigma_t); sd {}; UCS rows x{}, one confined level x{}; {}-{} {} levels{}{}{}",
                     noise, 100 * v.tension_relative, v.sd_in_file ? "given in the file" : "not given (estimated)",
                     v.ucs_replicates, v.confined_replicates, v.min_levels, v.max_levels, v.uneven ? "uneven" : "even",
                     v.outlier ? "; one row 6 sd off" : "", v.robust ? "; Huber loss" : "",
                     v.wide_effects ? "; effect sizes from nearly absent to large" : "");
}

void run_trials(const TrialsOptions& o) {
  if (o.seeds < 1) throw_input_error("", 0, "--seeds", "must be at least 1");
  std::vector<rockmass::TrialVariant> chosen;
  const auto all = rockmass::trial_variants();
  for (const auto& name : o.variants) {
    if (name == "all") {
      chosen = all;
      break;
    }
    const auto it = std::find_if(all.begin(), all.end(), [&](const auto& v) { return v.name == name; });
    if (it == all.end()) {
      std::vector<std::string> names;
      for (const auto& v : all) names.push_back(v.name);
      throw_input_error("", 0, "--variants", "unknown variant '{}' (all, {})", name, fmt::join(names, ", "));
    }
    chosen.push_back(*it);
  }
  OutputSet out(o.out.empty() ? "." : o.out, o.force);
  if (!o.out.empty()) {
    out.reserve("confusion.md");
    out.reserve("trials.csv");
    out.check_writable();
  }
  std::string md = fmt::format(
      "# Hidden-effect trials: {} seeds per effect and variant, alpha = {}\n\nSynthetic rock-mass data with one effect "
      "switched on at a value the workflow is not told (or none). Rows: the hidden effect; columns: the first effect the "
      "workflow named. False alarm: an effect named on data with none.\n",
      o.seeds, o.alpha);
  std::string csv = "variant,truth,seed,named,named_right,recovered,value,estimate,std_err,size_z\n";
  nlohmann::json variants = nlohmann::json::array();
  for (const auto& v : chosen) {
    const auto s = rockmass::run_hidden_effect_trials(o.seeds, diagnose_def(o.alpha, {}), v);
    const int none = s.trials.count("none") ? s.trials.at("none") : 0;
    const int alarms = none - (s.named_right.count("none") ? s.named_right.at("none") : 0);
    md += fmt::format("\n## {}\n\n{}. False alarms {}/{} ({:.1f} %).\n\n{}", v.name, variant_text(v), alarms, none,
                      none ? 100.0 * alarms / none : 0.0, rockmass::confusion_markdown(s));
    if (v.wide_effects)
      md += "\nNamed right against the hidden effect's size in units of its standard error:\n\n" + rockmass::power_markdown(s);
    nlohmann::json trials = nlohmann::json::array();
    std::map<std::string, unsigned> seed_of;
    for (const auto& t : s.outcomes) {
      csv += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", v.name, t.truth, ++seed_of[t.truth], t.named,
                         t.named_right ? 1 : 0, t.recovered ? 1 : 0, t.value, t.estimate, t.std_err, t.size_z);
      trials.push_back({{"truth", t.truth}, {"seed", seed_of[t.truth]}, {"named", t.named}, {"named_right", t.named_right},
                        {"recovered", t.recovered}, {"value", reports::number_or_null(t.value)},
                        {"estimate", reports::number_or_null(t.estimate)}, {"std_err", reports::number_or_null(t.std_err)},
                        {"size_z", reports::number_or_null(t.size_z)}});
    }
    variants.push_back({{"variant", v.name}, {"description", variant_text(v)}, {"false_alarms", alarms},
                        {"trials_without_effect", none}, {"trials", trials}});
  }
  print(o.as_json ? gbmlab::json_text(nlohmann::json{{"model", o.model}, {"seeds", o.seeds}, {"alpha", o.alpha}, {"variants", variants}}) : md);
  if (o.out.empty()) return;
  out.add("confusion.md", md);
  out.add("trials.csv", csv);
  out.commit();
}

}  // namespace

void add_diagnose_commands(CLI::App& app) {
  auto o = std::make_shared<DiagnoseOptions>();
  auto* d = app.add_subcommand("diagnose", "Find where a model misses the data, name the missing effect, show the gap shrink");
  d->add_option("--model", o->model, "the model to diagnose")->check(CLI::IsMember(kModels))->capture_default_str();
  d->add_option("--intact", o->intact, "intact-rock lab CSV (sets sigma_ci, m_i)")->required()->check(CLI::ExistingFile);
  d->add_option("--measured", o->measured, "measured rock-mass (damaged) lab CSV")->required()->check(CLI::ExistingFile);
  d->add_option("--effects", o->effects, "candidate effects to try (default: all the model offers)")->delimiter(',');
  d->add_option("--alpha", o->alpha, "family-wise false-alarm rate for accepting an effect")->capture_default_str();
  d->add_option("--confined-ratio", o->confined_ratio, "confined range: sigma3 > ratio * sigma_ci")->capture_default_str();
  d->add_option("--out", o->out, "write the report (Markdown, JSON, CSV, plot) into this folder");
  d->add_flag("--json", o->as_json, "print JSON (effect, parameters, gap_before, gap_after, ranking)");
  d->add_flag("--force", o->force, "overwrite existing report files");
  d->add_flag("--no-plot", o->no_plot, "no gnuplot picture");
  d->footer("Effects of hb-gsi: interlock, disturbance, curvature, tension_cutoff, intermediate_stress (true-triaxial "
            "rows). Measurement scatter: a sigma1_sd_MPa column is taken as given (chi-square tests); without one it is "
            "estimated with every fit, sd^2 = sd_abs^2 + (c sigma1)^2, and effects are tested by F tests.\n"
            "Example: gbmlab diagnose --model hb-gsi --intact data/lab/wombeyan_intact.csv "
            "--measured data/lab/wombeyan_granulated.csv --out /tmp/diagnose");
  d->callback([o] { run_diagnose(*o); });

  auto t = std::make_shared<TrialsOptions>();
  auto* tr = app.add_subcommand("diagnose-trials", "Hidden-effect trials of the diagnosis: the confusion matrix");
  tr->add_option("--model", t->model, "the model")->check(CLI::IsMember(kModels))->capture_default_str();
  tr->add_option("--seeds", t->seeds, "trials per hidden effect and variant")->capture_default_str();
  tr->add_option("--variants", t->variants,
                 "how the trial files look: all, or some of known-sigma, proportional-2%, proportional-5%, proportional-10%, "
                 "absolute-2MPa, replicates-2.5%, few-uneven-levels, outlier, outlier-robust, mix, power-curve-3%")
      ->delimiter(',')
      ->capture_default_str();
  tr->add_option("--alpha", t->alpha, "as for diagnose")->capture_default_str();
  tr->add_option("--out", t->out, "write confusion.md and trials.csv into this folder");
  tr->add_flag("--force", t->force, "overwrite");
  tr->add_flag("--json", t->as_json, "print every trial as JSON (default: the confusion matrix in Markdown)");
  tr->footer("Example: gbmlab diagnose-trials --seeds 20 --out reports/diagnose");
  tr->callback([t] { run_trials(*t); });
}

}  // namespace gbmlab::app
