// gbmlab dem calibrate: the paper's four-step calibration loop as one command.
#include <filesystem>
#include <memory>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "app/command.hpp"
#include "app/options.hpp"
#include "calibration/calibration.hpp"
#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/output_files.hpp"
#include "ensemble/runner.hpp"
#include "reports/gnuplot.hpp"

namespace gbmlab::app {
namespace {

namespace fs = std::filesystem;

struct CalibrateOptions {
  std::vector<std::string> material, targets, free, set, extra_targets, steps;
  std::string out, size_mm = "10x25", confirm_size_mm, confinement = "walls";
  std::size_t budget = 24, design = 0, max_confinements = 3;
  unsigned seeds = 1, confirm_seeds = 3;
  int jobs = 0;
  std::optional<int> threads;
  bool no_confined = false, confined = false, force = false, no_plot = false, as_json = false;
};

calibration::Calibration run_step(const CalibrateOptions& o, std::size_t k, const std::string& step,
                                  const std::vector<std::string>& base, const fs::path& out, const std::atomic<bool>* stop) {
  calibration::CalibrationDef def;
  def.material = o.material.at(k);
  def.overrides = base;
  calibration::TargetDef td;
  td.max_confinements = o.max_confinements;
  const auto p = step.empty() ? std::optional<calibration::Step>() : calibration::preset(step);
  td.confined = o.no_confined ? false : o.confined ? true : p ? p->confined : true;
  if (p) td.relative_tolerance = p->relative_tolerance, td.modulus_is_target = p->modulus_is_target;
  for (const auto& e : o.extra_targets) {
    const auto eq = e.find('=');
    const auto v = eq == std::string::npos ? std::nullopt : parse_finite(e.substr(eq + 1));
    if (!v) throw_input_error("", 0, "--target", "expected NAME=VALUE (nu=0.3, ci_ratio=0.4), got '{}'", e);
    td.extra[e.substr(0, eq)] = *v;
  }
  def.targets = calibration::read_targets(o.targets.at(k), td);
  const auto free = !o.free.empty() ? o.free : p ? p->free : std::vector<std::string>{};
  for (const auto& f : free) def.free.push_back(calibration::parse_free_key(f, def.material, def.overrides));
  def.budget = o.budget, def.design = o.design, def.seeds = o.seeds, def.confirm_seeds = o.confirm_seeds, def.jobs = o.jobs;
  std::tie(def.width, def.height) = parse_size_mm(o.size_mm, "--size-mm");
  if (!o.confirm_size_mm.empty()) std::tie(def.confirm_width, def.confirm_height) = parse_size_mm(o.confirm_size_mm, "--confirm-size-mm");
  def.confinement = confinement_of(o.confinement);
  def.out = out;
  def.stop = stop;
  def.log = [](const std::string& line) { fmt::print(stderr, "gbmlab calibrate: {}\n", line); };
  std::vector<std::string> names;
  for (const auto& t : def.targets)
    names.push_back(t.reported ? fmt::format("{} = {:.4g} (reported)", t.name, t.value)
                               : fmt::format("{} = {:.4g} ± {:.3g}", t.name, t.value, t.tolerance));
  def.log(fmt::format("{}{}: {} free key(s), targets {}", def.material.string(), step.empty() ? "" : " (step " + step + ")",
                      def.free.size(), fmt::join(names, "; ")));
  return calibration::calibrate(def);
}

void run_calibrate(const CalibrateOptions& o) {
  apply_threads(o.threads);
  if (o.material.size() != o.targets.size())
    throw_input_error("", 0, "--targets", "one targets file per material: {} material(s), {} targets file(s)", o.material.size(),
                      o.targets.size());
  if (!o.steps.empty() && o.steps.size() != o.material.size())
    throw_input_error("", 0, "--steps", "one material and one targets file per step: {} step(s), {} material(s)", o.steps.size(),
                      o.material.size());
  if (o.steps.empty() && o.material.size() != 1) throw_input_error("", 0, "--material", "several materials need --steps");
  const bool with_plot = !o.no_plot && reports::gnuplot_available();
  const fs::path root = o.out;
  if (fs::exists(root / "calibration.json") && !o.force)
    throw_input_error(root.string(), 0, "", "holds a finished calibration: --force replaces it (finished tests are kept)");
  InterruptScope interrupt;
  std::vector<std::string> base = o.set;
  nlohmann::json summary = nlohmann::json::array();
  const std::size_t n = std::max<std::size_t>(1, o.steps.size());
  for (std::size_t k = 0; k < n; ++k) {
    const std::string step = o.steps.empty() ? std::string() : o.steps[k];
    const fs::path out = n > 1 ? root / step : root;
    const auto c = run_step(o, k, step, base, out, interrupt.flag());
    if (ensemble::is_root()) write_calibration(c);
    if (ensemble::is_root() && with_plot) reports::run_gnuplot(out, "convergence.gp", {"convergence.png"});
    const auto& best = c.evaluations.at(*c.best);
    summary.push_back({{"step", step}, {"out", out.string()}, {"met", c.met}, {"confirmed", c.confirmed},
                       {"evaluations", c.evaluations.size()}, {"worst_in_tolerances", best.worst}, {"overrides", c.overrides},
                       {"wall_time_s", c.wall_seconds}});
    // The next step (granulated) keeps the grains of this one: its contact and bond keys.
    for (const auto& a : c.overrides)
      if (a.rfind("smooth_joint.", 0) != 0) base.push_back(a);
  }
  print(o.as_json ? summary.dump(2)
                  : fmt::format("calibration written to {}/ (calibration.md, calibration.json, evaluations.csv, sensitivity.md, "
                                "calibrated.toml{})",
                                root.string(), with_plot ? ", convergence.png" : ""));
}

}  // namespace

void add_calibrate_command(CLI::App& dem) {
  auto o = std::make_shared<CalibrateOptions>();
  auto* c = dem.add_subcommand("calibrate", "Calibrate a grain-based material's micro-properties to lab macro-properties");
  c->add_option("--material", o->material, "starting material TOML (one per --steps entry, comma-separated)")
      ->required()->delimiter(',')->check(CLI::ExistingFile);
  c->add_option("--targets", o->targets,
                "lab CSV of the macro-properties (tension -> sigma_t, ucs -> UCS and E, triaxial -> sigma1 at sigma3), one per step")
      ->required()->delimiter(',')->check(CLI::ExistingFile);
  c->add_option("--free", o->free, "KEY[+KEY]=LOWER:UPPER, repeatable (default: the --steps preset's)");
  c->add_option("--steps,--step", o->steps, "intact and/or granulated: the paper's steps with their default free keys and targets")
      ->delimiter(',')->check(CLI::IsMember({"intact", "granulated"}));
  c->add_option("--set", o->set, "a material key held at a value, TABLE.KEY=VALUE (repeatable)");
  c->add_option("--target", o->extra_targets, "an extra target, nu=0.3 or ci_ratio=0.4 (repeatable)");
  c->add_option("--out", o->out, "output folder (every test of every evaluation is kept in it)")->required();
  c->add_option("--budget", o->budget, "DEM evaluations of the search (a suite each)")->capture_default_str();
  c->add_option("--design", o->design, "design points (default max(2 d + 2, 6))");
  c->add_option("--size-mm", o->size_mm, "search specimens WIDTHxHEIGHT")->capture_default_str();
  c->add_option("--seeds", o->seeds, "search seeds, common to every evaluation")->capture_default_str();
  c->add_option("--confirm-seeds", o->confirm_seeds, "fresh seeds that confirm the result (0: none)")->capture_default_str();
  c->add_option("--confirm-size-mm", o->confirm_size_mm, "confirmation specimens (default: the search size), e.g. 20x50");
  c->add_option("--max-confinements", o->max_confinements, "sigma1 targets from at most this many sigma3 levels of the file")
      ->capture_default_str();
  c->add_flag("--confined", o->confined, "take the file's triaxial rows as targets (default for step intact)");
  c->add_flag("--no-confined", o->no_confined, "leave them out (default for step granulated)");
  add_confinement_option(c, o->confinement);
  c->add_option("--jobs", o->jobs, "tests at a time, one thread each (default: the cores)");
  add_threads_option(c, o->threads);
  c->add_flag("--force", o->force, "replace a finished calibration's report (finished tests are kept)");
  c->add_flag("--no-plot", o->no_plot, "no gnuplot picture");
  c->add_flag("--json", o->as_json, "print the result as JSON");
  c->footer("Example: gbmlab dem calibrate --material data/dem/marble_intact.toml --targets data/lab/wombeyan_intact.csv "
            "--step intact --budget 24 --out runs/calibrate_intact\n"
            "The paper's loop: --steps intact,granulated --material data/dem/marble_intact.toml,data/dem/marble_granulated.toml "
            "--targets data/lab/wombeyan_intact.csv,data/lab/wombeyan_granulated.csv");
  c->callback([o] { run_calibrate(*o); });
}

}  // namespace gbmlab::app
