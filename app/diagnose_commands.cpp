// gbmlab diagnose | diagnose-trials
#include <algorithm>
#include <map>
#include <memory>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "app/command.hpp"
#include "app/options.hpp"
#include "dem_diagnosis/dem_gbm.hpp"
#include "ensemble/runner.hpp"
#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/json_text.hpp"
#include "common/output_files.hpp"
#include "reports/dem_diagnosis_report.hpp"
#include "reports/diagnose_report.hpp"
#include "reports/gnuplot.hpp"
#include "reports/json.hpp"
#include "rockmass/hidden_effects.hpp"

namespace gbmlab::app {
namespace {

// The DEM model's own options (diagnose and diagnose-trials --model dem-gbm).
struct DemOptions {
  std::string material, size_mm = "10x25", confinement = "walls";
  std::vector<std::string> free, set;
  std::size_t budget = 0, max_confinements = 4;
  unsigned seeds = 2, scatter_seeds = 8;
  int rounds = 1, jobs = 0;
};

struct DiagnoseOptions {
  std::string model = "hb-gsi", intact, measured, out;
  std::vector<std::string> effects;
  double alpha = 0.05, confined_ratio = 0.08;
  bool as_json = false, force = false, no_plot = false;
  DemOptions dem;
  std::size_t refinements = 3;
};

// The base free keys of dem-gbm by default: the grain boundaries' strengths (sigma_t <-> sigma_b,
// UCS <-> c_b; the paper's step 3 without the stiffness, which no strength row constrains).
const std::vector<std::string> kDemFree{"smooth_joint.sigma_b_Pa=1e4:1e6", "smooth_joint.c_b_Pa=1e5:5e7"};

dem_diagnosis::DemModelDef dem_model_def(const DemOptions& o, const std::vector<std::string>& effects, const std::string& out,
                                         const std::atomic<bool>* stop) {
  if (o.material.empty()) throw_input_error("", 0, "--material", "--model dem-gbm needs the base material TOML");
  if (out.empty()) throw_input_error("", 0, "--out", "--model dem-gbm keeps every DEM run in --out: give a folder");
  dem_diagnosis::DemModelDef d;
  d.material = o.material;
  d.overrides = o.set;
  for (const auto& f : o.free.empty() ? kDemFree : o.free) d.free.push_back(calibration::parse_free_key(f, d.material, d.overrides));
  d.effects = effects;
  d.budget = o.budget, d.seeds = o.seeds, d.scatter_seeds = o.scatter_seeds, d.jobs = o.jobs;
  std::tie(d.width, d.height) = parse_size_mm(o.size_mm, "--size-mm");
  d.confinement = confinement_of(o.confinement);
  d.out = out;
  d.stop = stop;
  d.log = [](const std::string& line) { fmt::print(stderr, "gbmlab diagnose: {}\n", line); };
  return d;
}

void run_dem_diagnose(const DiagnoseOptions& o, const fitting::DiagnoseDef& def) {
  if (!o.intact.empty()) throw_input_error("", 0, "--intact", "dem-gbm takes --material (the base), not --intact");
  const bool with_plot = !o.no_plot;
  {
    OutputSet pre(o.out, o.force);
    if (with_plot && !reports::gnuplot_available())
      throw_input_error("", 0, "gnuplot", "not found; install it (the README's set-up does) or pass --no-plot");
    for (const auto& name : reports::dem_diagnosis_report_files(with_plot)) pre.reserve(name);
    pre.check_writable();
  }
  InterruptScope interrupt;
  dem_diagnosis::DemDiagnoseDef dd;
  dd.model = dem_model_def(o.dem, o.effects, o.out, interrupt.flag());
  dd.diagnose = def;
  dd.diagnose.max_rounds = o.dem.rounds;
  dd.max_confinements = o.dem.max_confinements;
  dd.confined_ratio = o.confined_ratio;
  dd.refinements = o.refinements;
  const auto result = dem_diagnosis::diagnose_dem_gbm(rockmass::read_lab_csv(o.measured), dd);
  if (!ensemble::is_root()) return;
  OutputSet files(o.out, o.force);
  reports::add_dem_diagnosis_report(files, result, with_plot);
  files.commit();
  const auto cracks = reports::crack_pictures(result);
  if (with_plot) {
    reports::run_gnuplot(o.out, "diagnosis.gp", {"diagnosis.png"});
    if (!cracks.empty()) reports::run_gnuplot(o.out, "cracks.gp", cracks);
  }
  fmt::print(stderr, "gbmlab: diagnosis written to {}/ (diagnosis.md, diagnosis.json, disagreement.csv{}{})\n", o.out,
             with_plot ? ", diagnosis.png" : "", with_plot && !cracks.empty() ? fmt::format(", {}", fmt::join(cracks, ", ")) : "");
  print(o.as_json ? gbmlab::json_text(reports::to_json(result)) : reports::dem_diagnosis_markdown(result));
}

fitting::DiagnoseDef diagnose_def(double alpha, const std::vector<std::string>& effects) {
  if (!(alpha > 0 && alpha < 1)) throw_input_error("", 0, "--alpha", "must lie in (0, 1), got {}", alpha);
  return {.alpha = alpha, .candidates = effects};
}

const std::vector<std::string> kModels{"hb-gsi", "dem-gbm"};

void run_diagnose(const DiagnoseOptions& o) {
  const auto def = diagnose_def(o.alpha, o.effects);
  require_range(o.confined_ratio, 0, 10, "--confined-ratio");
  if (o.model == "dem-gbm") return run_dem_diagnose(o, def);
  if (o.intact.empty()) throw_input_error("", 0, "--intact", "hb-gsi needs the intact-rock lab CSV");
  if (!o.dem.material.empty()) throw_input_error("", 0, "--material", "only --model dem-gbm takes a material");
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
  unsigned seeds = 10, replicates = 1, model_seed_sets = 1;
  double alpha = 0.05;
  bool force = false, as_json = false;
  DemOptions dem;
  std::vector<std::string> effects, hidden;
  std::vector<double> sigma3_MPa{0, 5, 10, 20};
  std::vector<double> hidden_fraction;
};

void run_dem_trials(const TrialsOptions& o) {
  OutputSet pre(o.out, o.force);
  pre.reserve("confusion.md");
  pre.reserve("trials.csv");
  pre.check_writable();
  InterruptScope interrupt;
  dem_diagnosis::DemTrialsDef td;
  td.model = dem_model_def(o.dem, o.effects, o.out, interrupt.flag());
  td.sigma3_MPa = o.sigma3_MPa;
  td.trials = o.seeds;
  td.replicates = o.replicates;
  td.model_seed_sets = o.model_seed_sets;
  td.hidden = o.hidden;
  if (!o.hidden_fraction.empty()) td.hidden_fraction = {o.hidden_fraction.front(), o.hidden_fraction.back()};
  td.diagnose = diagnose_def(o.alpha, o.effects);
  td.diagnose.max_rounds = o.dem.rounds;
  const auto trials = dem_diagnosis::run_dem_trials(td);
  if (!ensemble::is_root()) return;
  std::vector<std::string> effects;
  for (const auto& t : trials)
    if (t.truth != "none" && std::find(effects.begin(), effects.end(), t.truth) == effects.end()) effects.push_back(t.truth);
  std::string csv =
      "truth,trial_seed,replicates,model_first_seed,tests_at_strain_limit,named,named_right,value,estimate,std_err,ci95_lower,ci95_upper,within_95ci,"
      "twin_lambda,twin_lambda_unfitted,twin_fitted_delta_chi2,twin_power,twin_named,null_restarted\n";
  int alarms = 0, none = 0;
  std::size_t at_limit = 0;
  for (const auto& t : trials) {
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", t.truth, t.seed, t.replicates, t.model_first_seed,
                       t.at_strain_limit, t.named, t.named_right ? 1 : 0, t.value, csv_number(t.estimate), csv_number(t.std_err),
                       csv_number(t.ci_lower), csv_number(t.ci_upper), t.within_ci ? 1 : 0, csv_number(t.lambda), csv_number(t.lambda_unfitted),
                       csv_number(t.twin_fitted), csv_number(t.power), t.twin_named, t.null_restarted ? 1 : 0);
    if (t.truth == "none" && t.named != "failed") ++none, alarms += t.named != "none";
    at_limit += t.at_strain_limit;
  }
  const auto [lo, hi] = td.hidden_fraction;
  const std::string md = fmt::format(
      "# Hidden-effect trials of the DEM diagnosis\n\n{}; hidden values {} of the way from absent to the far bound; specimens {} mm, {} model seeds{}, "
      "measured data on seeds 1001+ ({} per row of a trial file); alpha = {}. Rows: the hidden effect; columns: "
      "the first effect named (named right with its exact 95 % interval). False alarms {}. Compression tests of the trial files still hardening at the strain "
      "limit, read there (the largest stress within it): {}.\n\n{}",
      o.hidden.empty() ? fmt::format("{} trials per effect and {} without one", o.seeds, o.seeds)
                       : fmt::format("{} trials of each of {}", o.seeds, fmt::join(o.hidden, ", ")),
      lo == hi ? fmt::format("at {:.3g}", lo) : fmt::format("spread from {:.3g} to {:.3g}", lo, hi), o.dem.size_mm, o.dem.seeds,
      o.model_seed_sets == 1 ? std::string(" (the same for every trial)")
                             : fmt::format(" per set, {} sets (trial t on set (t - 1) mod {}: seeds 1 + k {} ..)", o.model_seed_sets,
                                           o.model_seed_sets, o.dem.seeds),
      o.replicates == 1 ? std::string("one specimen") : fmt::format("{} specimens", o.replicates), o.alpha,
      none ? fitting::rate_text(static_cast<std::size_t>(alarms), static_cast<std::size_t>(none)) : std::string("not tried (no file without an effect)"),
      at_limit, dem_diagnosis::dem_confusion_markdown(trials, effects));
  OutputSet out(o.out, o.force);
  out.add("confusion.md", md);
  out.add("trials.csv", csv);
  out.commit();
  print(md);
}

std::string variant_text(const rockmass::TrialVariant& v) {
  std::string noise = v.absolute > 0 && v.relative > 0 ? fmt::format("{} MPa + {:g} % of sigma1", v.absolute, 100 * v.relative)
                      : v.absolute > 0 ? fmt::format("{} MPa", v.absolute)
                                       : fmt::format("{:g} % of sigma1", 100 * v.relative);
  return fmt::format("noise {} ({:g} % of sigma_t); sd {}; UCS rows x{}, one confined level x{}; {}-{} {} levels{}{}{}",
                     noise, 100 * v.tension_relative, v.sd_in_file ? "given in the file" : "not given (estimated)",
                     v.ucs_replicates, v.confined_replicates, v.min_levels, v.max_levels, v.uneven ? "uneven" : "even",
                     v.outlier ? "; one row 6 sd off" : "", v.loss == fitting::Loss::huber ? "; Huber loss" : v.loss == fitting::Loss::cauchy ? "; Cauchy loss" : "",
                     v.wide_effects ? "; effect sizes from nearly absent to large" : "");
}

void run_trials(const TrialsOptions& o) {
  if (o.seeds < 1) throw_input_error("", 0, "--seeds", "must be at least 1");
  if (o.model == "dem-gbm") return run_dem_trials(o);
  if (!o.hidden_fraction.empty()) throw_input_error("", 0, "--hidden-fraction", "is for dem-gbm");
  if (o.replicates != 1) throw_input_error("", 0, "--replicates", "is for dem-gbm; hb-gsi's replicates come with --variants");
  if (o.model_seed_sets != 1) throw_input_error("", 0, "--model-seed-sets", "is for dem-gbm");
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
      "# Hidden-effect trials: {} seeds per {} and variant, alpha = {}\n\nSynthetic rock-mass data with one effect "
      "switched on at a value the workflow is not told (or none). Rows: the hidden effect; columns: the first effect the "
      "workflow named. False alarm: an effect named on data with none.\n",
      o.seeds, o.hidden.empty() ? std::string("effect") : fmt::format("hidden effect ({})", fmt::join(o.hidden, ", ")), o.alpha);
  std::string csv = "variant,truth,seed,named,named_right,recovered,value,estimate,std_err,size_z,size_lrt,test_power,set_aside,outlier_found\n";
  nlohmann::json variants = nlohmann::json::array();
  for (const auto& v : chosen) {
    const auto s = rockmass::run_hidden_effect_trials(o.seeds, diagnose_def(o.alpha, {}), v, o.hidden);
    // A file the workflow refuses is neither an alarm nor a file diagnosed.
    int none = 0, refused = 0, alarms = 0;
    for (const auto& t : s.outcomes)
      if (t.truth == "none" && t.named == "refused") ++refused;
      else if (t.truth == "none") ++none, alarms += t.named != "none";
    const auto with_aside = std::count_if(s.outcomes.begin(), s.outcomes.end(), [](const auto& t) { return t.set_aside > 0; });
    const auto found = std::count_if(s.outcomes.begin(), s.outcomes.end(), [](const auto& t) { return t.outlier_found; });
    const auto alarm_rate = fitting::rate_interval(static_cast<std::size_t>(alarms), static_cast<std::size_t>(none));
    md += fmt::format("\n## {}\n\n{}. {}. A row set aside as an outlier in {} of {} files{}.\n\n{}", v.name, variant_text(v),
                      none ? fmt::format("False alarms {}/{} = {:.1f} % (exact 95 % interval {:.1f}–{:.1f} %){}", alarms, none, 100.0 * alarms / none,
                                         100 * alarm_rate.lower, 100 * alarm_rate.upper,
                                         refused ? fmt::format(", {} refused", refused) : "")
                           : std::string("No files without an effect diagnosed"),
                      with_aside, s.outcomes.size(),
                      v.outlier ? fmt::format(", the planted one in {}", found) : "", rockmass::confusion_markdown(s));
    if (v.wide_effects && s.outcomes.size() > static_cast<std::size_t>(none + refused))  // some files with an effect
      md += "\nNamed right against the hidden effect's size in units of its standard error:\n\n" + rockmass::power_markdown(s) +
            "\nThe same against the effect's size as the workflow's test sees it (the square root of the chi-square by which "
            "the null misses the file's noise-free twin at its rows' true sd), beside the power of that test (F or "
            "chi-square, its degrees of freedom, alpha / candidates) at that size:\n\n" + rockmass::test_power_markdown(s);
    nlohmann::json trials = nlohmann::json::array();
    std::map<std::string, unsigned> seed_of;
    for (const auto& t : s.outcomes) {
      csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", v.name, t.truth, ++seed_of[t.truth], t.named,
                         t.named_right ? 1 : 0, t.recovered ? 1 : 0, t.value, csv_number(t.estimate), csv_number(t.std_err),
                         csv_number(t.size_z),
                         csv_number(t.size_lrt), csv_number(t.test_power), t.set_aside, t.outlier_found ? 1 : 0);
      trials.push_back({{"truth", t.truth}, {"seed", seed_of[t.truth]}, {"named", t.named}, {"named_right", t.named_right},
                        {"recovered", t.recovered}, {"value", reports::number_or_null(t.value)},
                        {"estimate", reports::number_or_null(t.estimate)}, {"std_err", reports::number_or_null(t.std_err)},
                        {"size_z", reports::number_or_null(t.size_z)}, {"size_lrt", reports::number_or_null(t.size_lrt)},
                        {"test_power", reports::number_or_null(t.test_power)}, {"set_aside", t.set_aside},
                        {"outlier_found", t.outlier_found}});
    }
    variants.push_back({{"variant", v.name}, {"description", variant_text(v)}, {"false_alarms", alarms},
                        {"trials_without_effect", none}, {"refused_without_effect", refused}, {"trials", trials}});
  }
  print(o.as_json ? gbmlab::json_text(nlohmann::json{{"model", o.model}, {"seeds", o.seeds}, {"alpha", o.alpha}, {"variants", variants}}) : md);
  if (o.out.empty()) return;
  out.add("confusion.md", md);
  out.add("trials.csv", csv);
  out.commit();
}

void add_dem_options(CLI::App* c, DemOptions& o, bool seeds_flag) {
  c->add_option("--material", o.material, "dem-gbm: the base material TOML")->check(CLI::ExistingFile);
  c->add_option("--free", o.free, "dem-gbm: base key KEY=LOWER:UPPER, refitted in every model (repeatable)");
  c->add_option("--set", o.set, "dem-gbm: a material key held at a value, TABLE.KEY=VALUE (repeatable)");
  c->add_option("--budget", o.budget, "dem-gbm: DEM points for the null and the candidates (default: the minimum)");
  c->add_option("--size-mm", o.size_mm, "dem-gbm: specimens WIDTHxHEIGHT")->capture_default_str();
  c->add_option(seeds_flag ? "--seeds,--model-seeds" : "--model-seeds", o.seeds, "dem-gbm: replicate seeds of every point (>= 2: their scatter is the noise)")
      ->capture_default_str();
  c->add_option("--scatter-seeds", o.scatter_seeds,
                "dem-gbm: further seeds of the material as given, whose packings (with the model's) give the seed-to-seed "
                "scatter and its correlation between tests")
      ->capture_default_str();
  c->add_option("--max-confinements", o.max_confinements, "dem-gbm: triaxial levels simulated, spread over the file's")
      ->capture_default_str();
  c->add_option("--rounds", o.rounds, "dem-gbm: effects added at most (each round runs new designs)")->capture_default_str();
  c->add_option("--jobs", o.jobs, "dem-gbm: tests at a time, one thread each (default: the cores)");
  add_confinement_option(c, o.confinement, "dem-gbm: ");
}

}  // namespace

void add_diagnose_commands(CLI::App& app) {
  auto o = std::make_shared<DiagnoseOptions>();
  auto* d = app.add_subcommand("diagnose", "Find where a model misses the data, name the missing effect, show the gap shrink");
  d->add_option("--model", o->model, "the model to diagnose")->check(CLI::IsMember(kModels))->capture_default_str();
  d->add_option("--intact", o->intact, "hb-gsi: intact-rock lab CSV (sets sigma_ci, m_i)")->check(CLI::ExistingFile);
  d->add_option("--measured", o->measured, "measured rock-mass (damaged) lab CSV")->required()->check(CLI::ExistingFile);
  d->add_option("--effects", o->effects, "candidate effects to try (default: all the model offers)")->delimiter(',');
  d->add_option("--alpha", o->alpha, "family-wise false-alarm rate for accepting an effect")->capture_default_str();
  d->add_option("--confined-ratio", o->confined_ratio, "confined range: sigma3 > ratio x sigma_ci (hb-gsi) or x the measured UCS (dem-gbm)")->capture_default_str();
  d->add_option("--out", o->out, "write the report (Markdown, JSON, CSV, plot) into this folder");
  d->add_flag("--json", o->as_json, "print JSON (effect, parameters, gap_before, gap_after, ranking)");
  d->add_flag("--force", o->force, "overwrite existing report files");
  d->add_flag("--no-plot", o->no_plot, "no gnuplot picture");
  add_dem_options(d, o->dem, true);
  d->add_option("--refinements", o->refinements,
                "dem-gbm: times a final fit the DEM does not confirm (the surrogates off by more than twice their leave-one-out error) "
                "joins the design and the diagnosis reruns; 0: never")
      ->capture_default_str();
  d->footer("Effects of hb-gsi: interlock, disturbance, curvature, tension_cutoff, intermediate_stress (true-triaxial "
            "rows). Measurement scatter: a sigma1_sd_MPa column is taken as given (chi-square tests), over sqrt(n) with an "
            "n_specimens column (a suite's n_seeds: the row the mean of n specimens); without one it is "
            "estimated with every fit, sd^2 = sd_abs^2 + (c sigma1)^2, and effects are tested by F tests.\n"
            "Example: gbmlab diagnose --model hb-gsi --intact data/lab/wombeyan_intact.csv "
            "--measured data/lab/wombeyan_granulated.csv --out /tmp/diagnose\n"
            "Effects of dem-gbm: boundary_roughness (i_deg, log10_sigma_T_Pa), boundary_friction (phi_b_deg), boundary_damage "
            "(damage_fraction), boundary_opening (open_fraction, aperture_m), boundary_closure (open_fraction, aperture_m, "
            "phi_b_deg), grain_size (small_grain_fraction), grain_heterogeneity (bond_strength_cv); grain_size, "
            "boundary_opening and boundary_closure only when named. Base: --free keys "
            "(default the boundaries' sigma_b_Pa and c_b_Pa), refitted in every model; every DEM run is kept in --out.\n"
            "Example: gbmlab diagnose --model dem-gbm --material data/dem/marble_granulated.toml --set "
            "smooth_joint.phi_b_deg=35 --measured data/lab/wombeyan_granulated.csv --size-mm 6x15 --out runs/dem_diagnosis");
  d->callback([o] { run_diagnose(*o); });

  auto t = std::make_shared<TrialsOptions>();
  auto* tr = app.add_subcommand("diagnose-trials", "Hidden-effect trials of the diagnosis: the confusion matrix");
  tr->add_option("--model", t->model, "the model")->check(CLI::IsMember(kModels))->capture_default_str();
  tr->add_option("--seeds", t->seeds, "trials per hidden effect and variant")->capture_default_str();
  tr->add_option("--variants", t->variants,
                 "how the trial files look: all, or some of known-sigma, proportional-2%, proportional-5%, proportional-10%, "
                 "absolute-2MPa, replicates-2.5%, few-uneven-levels, proportional-3%, outlier, outlier-robust, outlier-cauchy, mix, power-curve-3%")
      ->delimiter(',')
      ->capture_default_str();
  tr->add_option("--alpha", t->alpha, "as for diagnose")->capture_default_str();
  tr->add_option("--out", t->out, "write confusion.md and trials.csv into this folder");
  tr->add_flag("--force", t->force, "overwrite");
  tr->add_flag("--json", t->as_json, "print every trial as JSON (default: the confusion matrix in Markdown)");
  add_dem_options(tr, t->dem, false);
  tr->add_option("--effects", t->effects, "dem-gbm: the effects to hide and to try (default: the catalogue)")->delimiter(',');
  tr->add_option("--hidden", t->hidden,
                 "the hidden effects of the files, none among them (default: none and all; dem-gbm: of --effects)")
      ->delimiter(',');
  tr->add_option("--hidden-fraction", t->hidden_fraction,
                 "dem-gbm: LO,HI: the hidden values from LO to HI of the way from absent to the far bound, spread over the "
                 "trials (one value: all there; default 0.4,0.9)")
      ->delimiter(',')
      ->expected(1, 2);
  tr->add_option("--replicates", t->replicates, "dem-gbm: specimens per row of a trial file, each its own row (a lab's replicates)")
      ->capture_default_str();
  tr->add_option("--model-seed-sets", t->model_seed_sets,
                 "dem-gbm: independent sets of --model-seeds seeds; trial t is fitted by the model on set (t - 1) mod K, "
                 "so the false alarms are not all one draw of the model's packings (each set runs its own designs)")
      ->capture_default_str();
  tr->add_option("--sigma3-MPa", t->sigma3_MPa, "dem-gbm: the confinements of every trial file (0: UCS; tension always)")
      ->delimiter(',')
      ->capture_default_str();
  tr->footer("Example: gbmlab diagnose-trials --seeds 20 --out reports/diagnose");
  tr->callback([t] { run_trials(*t); });
}

}  // namespace gbmlab::app
