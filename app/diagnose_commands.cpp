// gbmlab diagnose | diagnose-trials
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
  unsigned seeds = 10;
  double alpha = 0.05;
  bool force = false, as_json = false;
};

void run_trials(const TrialsOptions& o) {
  if (o.seeds < 1) throw_input_error("", 0, "--seeds", "must be at least 1");
  OutputSet out(o.out.empty() ? "." : o.out, o.force);
  if (!o.out.empty()) {
    out.reserve("confusion.md");
    out.reserve("trials.csv");
    out.check_writable();
  }
  const auto s = rockmass::run_hidden_effect_trials(o.seeds, diagnose_def(o.alpha, {}));
  const auto md = fmt::format(
      "# Hidden-effect trials: {} seeds per row, alpha = {}\n\nSynthetic rock-mass data with one effect switched on at "
      "a value the workflow is not told (or none), 6-12 confinement levels, lab-size noise (3 % of sigma1, 10 % of "
      "sigma_t). Rows: the hidden effect; columns: the first effect the workflow named.\n\n{}",
      o.seeds, o.alpha, rockmass::confusion_markdown(s));
  std::string csv = "truth,seed,named,named_right,recovered,value,estimate,std_err\n";
  nlohmann::json trials = nlohmann::json::array();
  std::map<std::string, unsigned> seed_of;
  for (const auto& t : s.outcomes) {
    csv += fmt::format("{},{},{},{},{},{},{},{}\n", t.truth, ++seed_of[t.truth], t.named, t.named_right ? 1 : 0,
                       t.recovered ? 1 : 0, t.value, t.estimate, t.std_err);
    trials.push_back({{"truth", t.truth}, {"seed", seed_of[t.truth]}, {"named", t.named}, {"named_right", t.named_right},
                      {"recovered", t.recovered}, {"value", reports::number_or_null(t.value)},
                      {"estimate", reports::number_or_null(t.estimate)}, {"std_err", reports::number_or_null(t.std_err)}});
  }
  print(o.as_json ? gbmlab::json_text(nlohmann::json{{"model", o.model}, {"seeds", o.seeds}, {"alpha", o.alpha}, {"trials", trials}}) : md);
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
  d->footer("Effects of hb-gsi: interlock, disturbance, curvature, tension_cutoff. Measurement sigma: a sigma1_sd_MPa "
            "column, else replicates, else 3 % of sigma1 (10 % of a tensile strength).\n"
            "Example: gbmlab diagnose --model hb-gsi --intact data/lab/wombeyan_intact.csv "
            "--measured data/lab/wombeyan_granulated.csv --out /tmp/diagnose");
  d->callback([o] { run_diagnose(*o); });

  auto t = std::make_shared<TrialsOptions>();
  auto* tr = app.add_subcommand("diagnose-trials", "Hidden-effect trials of the diagnosis: the confusion matrix");
  tr->add_option("--model", t->model, "the model")->check(CLI::IsMember(kModels))->capture_default_str();
  tr->add_option("--seeds", t->seeds, "trials per hidden effect")->capture_default_str();
  tr->add_option("--alpha", t->alpha, "as for diagnose")->capture_default_str();
  tr->add_option("--out", t->out, "write confusion.md and trials.csv into this folder");
  tr->add_flag("--force", t->force, "overwrite");
  tr->add_flag("--json", t->as_json, "print every trial as JSON (default: the confusion matrix in Markdown)");
  tr->footer("Example: gbmlab diagnose-trials --seeds 20 --out reports/diagnose");
  tr->callback([t] { run_trials(*t); });
}

}  // namespace gbmlab::app
