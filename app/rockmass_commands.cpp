// gbmlab rockmass analyze | report
#include <filesystem>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "app/command.hpp"
#include "app/options.hpp"
#include "common/error.hpp"
#include "common/json_text.hpp"
#include "common/output_files.hpp"
#include "reports/degradation_report.hpp"
#include "reports/gnuplot.hpp"

namespace gbmlab::app {
namespace {

using namespace gbmlab::rockmass;

struct AnalyzeOptions {
  std::string intact, measured, out;
  LossOptions loss;
  double D = 0, confined_ratio = 0.08;
  std::optional<double> C_m, C_s;
  bool as_json = false, force = false, no_plot = false, intact_tension = false;
};

void add_analysis_options(CLI::App* cmd, AnalyzeOptions& o) {
  cmd->add_option("--D", o.D, "disturbance factor of the GSI envelopes")->capture_default_str();
  cmd->add_option("--Cm", o.C_m, "C_m of the GSI envelopes (default 28 - 14 D)");
  cmd->add_option("--Cs", o.C_s, "C_s of the GSI envelopes (default 9 - 3 D)");
  cmd->add_option("--confined-ratio", o.confined_ratio, "confined range: sigma3 > ratio * sigma_ci")->capture_default_str();
  add_loss_options(cmd, o.loss, "for every fit");
  cmd->add_flag("--intact-tension", o.intact_tension,
                "include tension rows in the intact fit (off: with a = 0.5 they pull sigma_ci, m_i off the triaxial data)");
  cmd->add_flag("--force", o.force, "overwrite existing report files");
  cmd->add_flag("--no-plot", o.no_plot, "write the tables only (no gnuplot needed)");
}

void run_analysis(const AnalyzeOptions& o, bool write_report) {
  DegradationDef def{.D = o.D, .C_m = o.C_m, .C_s = o.C_s, .confined_ratio = o.confined_ratio,
                     .intact_tension = o.intact_tension, .fit = fit_def(o.loss)};
  const bool with_plot = write_report && !o.no_plot;
  // Everything that can refuse is checked before anything is computed or written.
  OutputSet out(o.out, o.force);
  if (write_report) {
    if (with_plot && !reports::gnuplot_available())
      throw_input_error("", 0, "gnuplot", "not found; install it (the README's set-up does) or pass --no-plot");
    for (auto& name : reports::degradation_report_files(with_plot)) out.reserve(name);
    out.check_writable();
  }
  const auto intact = read_lab_csv(o.intact);
  const auto damaged = read_lab_csv(o.measured);
  const auto analysis = analyze_degradation(intact, damaged, def);
  if (!analysis.usable())
    throw NumericalFailure(fmt::format("the analysis is not usable, nothing was written: {}",
                                       fmt::join(analysis.failures, "; ")));
  if (write_report) {
    OutputSet files(o.out, o.force);
    reports::add_degradation_report(files, analysis, with_plot);
    files.commit();
    if (with_plot) reports::render_degradation_plot(files);
  }
  print(o.as_json ? gbmlab::json_text(reports::to_json(analysis)) : reports::summary_markdown(analysis));
  if (write_report)
    fmt::print(stderr, "gbmlab: report written to {}/ (summary.md, figure12_points.csv, {}summary.json)\n", o.out,
               with_plot ? "figure12.png, " : "");
}

}  // namespace

void add_rockmass_commands(CLI::App& app) {
  auto* rm = app.add_subcommand("rockmass", "Rock-mass analyses on intact and damaged data");
  rm->require_subcommand(1);
  auto analyze = std::make_shared<AnalyzeOptions>();
  auto* a = rm->add_subcommand(
      "analyze", "Section-4 analysis: intact fit, equivalent GSI, per-point s_a / apparent GSI / C_s, Patton fit");
  require_options(a, {a->add_option("--intact", analyze->intact, "intact-rock lab CSV")->check(CLI::ExistingFile),
                      add_renamed_option(a, "--measured", "--damaged", analyze->measured,
                                         "measured rock-mass (damaged, jointed-analogue) lab CSV")
                          ->check(CLI::ExistingFile)});
  a->add_option("--out", analyze->out, "write the Figure-12 report (tables, JSON, plot) into this folder");
  a->add_flag("--json", analyze->as_json, "print the full analysis as JSON (default: the Markdown summary)");
  add_analysis_options(a, *analyze);
  a->footer("Example: gbmlab rockmass analyze --intact data/lab/wombeyan_intact.csv "
            "--measured data/lab/wombeyan_granulated.csv --out /tmp/marble");
  a->callback([analyze] { run_analysis(*analyze, !analyze->out.empty()); });

  // The shipped data, by a relative path when run from the checkout (reports then name
  // data/lab/..., not this machine's absolute path), else where the build found it.
  auto shipped = [](const char* name) {
    const auto relative = std::filesystem::path("data/lab") / name;
    return std::filesystem::exists(relative) ? relative.string() : std::string(GBMLAB_DATA_DIR "/lab/") + name;
  };
  auto report = std::make_shared<AnalyzeOptions>();
  report->intact = shipped("wombeyan_intact.csv");
  report->measured = shipped("wombeyan_granulated.csv");
  report->out = "reports/marble";
  auto* r = app.add_subcommand("report", "The Figure-12 report on the shipped Wombeyan marble data");
  r->add_option("--intact", report->intact, "intact-rock lab CSV")->check(CLI::ExistingFile)->capture_default_str();
  add_renamed_option(r, "--measured", "--damaged", report->measured, "measured rock-mass (damaged) lab CSV")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  r->add_option("--out", report->out, "output folder")->capture_default_str();
  r->add_flag("--json", report->as_json, "print the analysis as JSON instead of the Markdown summary");
  add_analysis_options(r, *report);
  r->footer("Example: gbmlab report --force   (rewrites reports/marble/)");
  r->callback([report] { run_analysis(*report, true); });
}

}  // namespace gbmlab::app
