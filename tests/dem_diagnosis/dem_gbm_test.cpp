// The DEM-level diagnosis: the catalogue and its refusals before any run, the rows the DEM can
// simulate, the effects' TOML mappings in closed form, and tiny hidden-effect trials on coarse
// specimens: no effect must name none; boundary damage, the paper's 75 deg boundary friction,
// rough boundaries and boundaries opened and closed again must each be named on one file (friction
// halfway to 75 deg is reported, not required: at this size friction is named in 7 of 25 trial
// files, reports/dem_diagnosis/README.md); and the diagnosis of the damage file with its crack
// pictures.
#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>

#include <fmt/format.h>

#include "common/error.hpp"
#include "common/files.hpp"
#include "common/output_files.hpp"
#include "tests/input_error_of.hpp"
#include "dem/lab/lab_output.hpp"
#include "dem/lab/material.hpp"
#include "dem_diagnosis/dem_gbm.hpp"
#include "reports/dem_diagnosis_report.hpp"
#include "reports/gnuplot.hpp"
#include "rockmass/lab_data.hpp"

using namespace gbmlab;
using namespace gbmlab::dem_diagnosis;

namespace {
const std::string kGranulated = GBMLAB_SOURCE_DIR "/data/dem/marble_granulated.toml";

const auto& error_of = gbmlab::testing::input_error_of;

const DemEffect& find(const std::vector<DemEffect>& c, const std::string& name) {
  for (const auto& e : c)
    if (e.name == name) return e;
  throw std::runtime_error("no " + name);
}

// Coarse particles and small grains: a tiny specimen with enough grains, seconds per test.
const std::vector<std::string> kCoarse{"smooth_joint.phi_b_deg=35", "particles.R_min_m=0.2e-3", "grains.diameters_m=[0.8e-3, 1.6e-3]"};

// The value a run's material label gives a key (its last assignment: later overrides win).
double assigned(const std::string& material, const std::string& key) {
  const auto at = material.rfind(key + "=");
  if (at == std::string::npos) throw std::runtime_error("no " + key + " in " + material);
  return std::stod(material.substr(at + key.size() + 1));
}

DemModelDef tiny(const std::string& out, const std::vector<std::string>& effects) {
  DemModelDef d;
  d.material = kGranulated;
  d.overrides = kCoarse;
  d.free.push_back(calibration::parse_free_key("smooth_joint.c_b_Pa=1e5:5e7", d.material, d.overrides));
  d.effects = effects;
  d.width = 0.005, d.height = 0.012;
  d.seeds = 2;
  d.out = std::filesystem::temp_directory_path() / "gbmlab_tests" / out;
  return d;
}
// One trial file of one hidden effect, two specimens per row, its value 8/9 of the way to the far
// bound, in the model's folder made afresh.
DemTrial one_strong_trial(const DemModelDef& model, const std::vector<double>& sigma3_MPa, const std::string& effect) {
  DemTrialsDef t;
  t.model = model;
  std::filesystem::remove_all(t.model.out);
  t.sigma3_MPa = sigma3_MPa;
  t.trials = 1;
  t.replicates = 2;
  t.hidden = {effect};
  t.hidden_fraction = {8.0 / 9, 8.0 / 9};
  const auto trials = run_dem_trials(t);
  REQUIRE(trials.size() == 1);  // that effect only, no file without one
  CHECK(trials.front().truth == effect);
  return trials.front();
}
}  // namespace

TEST_CASE("dem-gbm: an unknown effect, an effect the material cannot take, too small a budget, one seed or too few packings are "
          "errors before any run") {
  CHECK(error_of([] { dem_effects(kGranulated, {}, {"asperity_magic"}); }).find("not in the dem-gbm catalogue") != std::string::npos);
  CHECK(error_of([] { dem_effects(kGranulated, {"smooth_joint.roughness.i_deg=10"}, {"boundary_roughness"}); })
            .find("rough already") != std::string::npos);
  CHECK(error_of([] { dem_effects(kGranulated, {"smooth_joint.phi_b_deg=88"}, {"boundary_friction"}); }).find("no room") !=
        std::string::npos);
  CHECK(error_of([] { dem_effects(kGranulated, {"grains.diameters_m=[1e-3]", "grains.fractions=[1]"}, {"grain_size"}); })
            .find("two grain diameters") != std::string::npos);
  CHECK(error_of([] { dem_effects(kGranulated, {"parallel_bond.weibull_modulus=3"}, {"grain_heterogeneity"}); })
            .find("set already") != std::string::npos);
  CHECK(error_of([] { dem_effects(kGranulated, {"smooth_joint.damage_fraction=0.2"}, {"boundary_opening"}); })
            .find("set already") != std::string::npos);
  CHECK(error_of([] { dem_effects(kGranulated, {"smooth_joint.aperture_m=1e-6"}, {"boundary_closure"}); })
            .find("set already") != std::string::npos);
  CHECK(error_of([] { dem_effects(kGranulated, {"smooth_joint.phi_b_deg=84"}, {"boundary_closure"}); }).find("no room") !=
        std::string::npos);
  auto d = tiny("dem_gbm_refusals", {"boundary_damage", "boundary_friction"});
  d.responses = {{"UCS_MPa", 1, 1, 0, ""}};
  d.budget = 17;  // null 6 + two candidates of 2 parameters, 6 each = 18
  CHECK(error_of([&] { DemGbmModel m(d); }).find("at least 18") != std::string::npos);
  CHECK(minimum_budget(1, dem_effects(kGranulated, kCoarse, {"boundary_damage", "boundary_friction"})) == 18);
  d.budget = 0, d.seeds = 1;
  CHECK(error_of([&] { DemGbmModel m(d); }).find("at least 2") != std::string::npos);
  d.seeds = 2, d.scatter_seeds = 1;  // 3 packings: too few for their scatter
  CHECK(error_of([&] { DemGbmModel m(d); }).find("at least 4 are needed") != std::string::npos);
  d.scatter_seeds = 8;
  d.free = {calibration::parse_free_key("smooth_joint.c_b_Pa=1e6:5e7", d.material, d.overrides)};  // the material's 0.5 MPa is outside
  CHECK(error_of([&] { DemGbmModel m(d); }).find("outside the free bounds") != std::string::npos);
  DemTrialsDef t;
  t.model = tiny("dem_gbm_refusals", {"boundary_damage"});
  t.model_seed_sets = 501;  // seeds 1-1002 would take the measured files' 1001 and 1002
  CHECK(error_of([&] { run_dem_trials(t); }).find("reach seed 1001") != std::string::npos);
  // A second round would add boundary_closure to boundary_damage: both set damage_fraction.
  t.model = tiny("dem_gbm_refusals", {"boundary_damage", "boundary_closure"});
  t.model_seed_sets = 1;
  t.diagnose.max_rounds = 2;
  CHECK(error_of([&] { run_dem_trials(t); }).find("boundary_damage and boundary_closure both set smooth_joint.damage_fraction") !=
        std::string::npos);
  CHECK(!std::filesystem::exists(d.out / "runs"));  // nothing ran
}

TEST_CASE("dem-gbm: the scatter seeds of one seed set never meet another's, the model's or the measured files'") {
  DemModelDef d;
  d.seeds = 2, d.scatter_seeds = 8;
  d.first_seed = 1;
  CHECK(scatter_first_seed(d) == 100001);
  d.first_seed = model_seed_first(2, 5, 2);  // the second set: seeds 3-4
  CHECK(scatter_first_seed(d) == 100017);    // after the first set's 100001-100008
}

TEST_CASE("dem-gbm: the packings' correlation is rebuilt from its factors, a singular one held positive definite") {
  const std::map<std::string, std::map<std::string, double>> rho{
      {"a", {{"a", 1}, {"b", 0.8}, {"c", -0.3}}}, {"b", {{"a", 0.8}, {"b", 1}, {"c", 0.1}}}, {"c", {{"a", -0.3}, {"b", 0.1}, {"c", 1}}}};
  auto product = [](const std::vector<double>& x, const std::vector<double>& y) {
    double p = 0;
    for (std::size_t k = 0; k < x.size(); ++k) p += x[k] * y[k];
    return p;
  };
  const auto f = correlation_factors(rho);
  for (const auto& [a, row] : rho)
    for (const auto& [b, v] : row) CHECK(product(f.at(a), f.at(b)) == approx(v));
  // Two packings make every correlation +-1 (rank one): the factors keep unit variances, the
  // correlations within 3 % of the estimate (0.99 / 1.02 for eigenvalues 3, 0.03, 0.03), and
  // the matrix they make is invertible.
  const std::map<std::string, std::map<std::string, double>> two{
      {"a", {{"a", 1}, {"b", 1}, {"c", -1}}}, {"b", {{"a", 1}, {"b", 1}, {"c", -1}}}, {"c", {{"a", -1}, {"b", -1}, {"c", 1}}}};
  const auto g = correlation_factors(two);
  for (const auto& [a, row] : two)
    for (const auto& [b, v] : row) {
      CHECK(product(g.at(a), g.at(b)) == approx(v).epsilon(0.03));
      if (a != b) CHECK(std::abs(product(g.at(a), g.at(b))) < 1 - 1e-4);
    }
}

TEST_CASE("dem-gbm: trials cycle through the model's seed sets, each set its own seeds") {
  // 3 sets of 2: trials 1, 2, 3 on seeds 1-2, 3-4, 5-6; trial 4 on 1-2 again.
  CHECK(model_seed_first(1, 3, 2) == 1);
  CHECK(model_seed_first(2, 3, 2) == 3);
  CHECK(model_seed_first(3, 3, 2) == 5);
  CHECK(model_seed_first(4, 3, 2) == 1);
  CHECK(model_seed_first(7, 1, 4) == 1);  // one set: every trial on seeds 1-4
}

TEST_CASE("dem-gbm: with the membrane every biaxial run of the model is confined by the membrane") {
  auto d = tiny("dem_gbm_membrane", {"boundary_friction"});
  std::filesystem::remove_all(d.out);
  d.responses = {{"sigma1_MPa@3", 0, 0, 3, "test"}};
  d.confinement = dem::Confinement::membrane;
  d.scatter_seeds = 2;  // the fewest: the model runs its null's design and scatter before any point
  const DemGbmModel model(d);
  const auto r = model.simulate(fitting::given_parameters(model), 1, 1, "membrane");
  CHECK(r.at("sigma1_MPa@3") > 3);
  const auto summary = dem::load_lab_summary(d.out / "runs" / "membrane" / "evaluations" / "e000" / "seed1" / "biaxial_3MPa" / "summary.json");
  CHECK(summary.at("confinement") == "membrane");
  const auto null = dem::load_lab_summary(d.out / "runs" / "null" / "evaluations" / "e000" / "seed1" / "biaxial_3MPa" / "summary.json");
  CHECK(null.at("confinement") == "membrane");  // the design's runs too
}

TEST_CASE("dem-gbm: the rows the DEM simulates, and no simulable row is an error naming the file") {
  const auto lab = rockmass::parse_lab_csv(
      "test,sigma3_MPa,sigma1_MPa\ntension,-0.5,0\nucs,0,20\ntriaxial,1,30\ntriaxial,2,40\ntriaxial,5,60\ntriaxial,10,90\ntriaxial,20,120\n",
      "lab.csv");
  std::vector<std::size_t> skipped;
  const auto obs = dem_observations(lab, 3, &skipped);
  REQUIRE(obs.size() == 5);  // tension, ucs and 3 of the 5 levels: first, middle, last
  CHECK(obs[0].group == "tension");
  CHECK(obs[0].value == approx(0.5));
  CHECK(response_name(obs[0]) == "sigma_t_MPa");
  CHECK(response_name(obs[1]) == "UCS_MPa");
  CHECK(obs[2].x == 1);
  CHECK(obs[3].x == 5);
  CHECK(obs[4].x == 20);
  CHECK(response_name(obs[4]) == "sigma1_MPa@20");
  CHECK(skipped == std::vector<std::size_t>{5, 7});
  for (const auto& o : obs) CHECK_FALSE(o.sigma_given);  // the noise is then the virtual specimen's (set_noise)
  // A row's own sd, of the mean of n specimens: its error is the mean's.
  const auto with_sd = rockmass::parse_lab_csv("test,sigma3_MPa,sigma1_MPa,sigma1_sd_MPa,n_specimens\nucs,0,20,3,9\ntriaxial,5,60,2,\n", "sd.csv");
  const auto given = dem_observations(with_sd, 4);
  REQUIRE(given.size() == 2);
  CHECK(given[0].sigma_given);
  CHECK(given[0].sigma == 1.0);
  CHECK(given[1].sigma == 2.0);
  const auto polyaxial = rockmass::parse_lab_csv("test,sigma3_MPa,sigma2_MPa,sigma1_MPa\ntriaxial,5,10,80\ntriaxial,5,20,90\n", "tt.csv");
  CHECK(error_of([&] { dem_observations(polyaxial, 4); }).find("tt.csv: test: no row the 2D DEM can simulate") != std::string::npos);
  const auto no_ucs = rockmass::parse_lab_csv("test,sigma3_MPa,sigma1_MPa\ntriaxial,5,60\ntriaxial,10,90\n", "c.csv");
  CHECK(error_of([&] { dem_observations(no_ucs, 4); }).find("no ucs row") != std::string::npos);
}

TEST_CASE("dem-gbm: every effect maps onto the material TOML, absent at its absent value") {
  const auto c = dem_effects(kGranulated, kCoarse, effect_names());
  REQUIRE(c.size() == effect_names().size());
  // The default candidates leave grain_size out (it cannot share specimens between points),
  // boundary_opening (at a zero aperture it is boundary_damage) and boundary_closure (it holds
  // boundary_damage, boundary_opening and boundary_friction).
  const auto by_default = dem_effects(kGranulated, kCoarse, {});
  CHECK(by_default.size() == c.size() - 3);
  CHECK(std::none_of(by_default.begin(), by_default.end(), [](const DemEffect& e) {
    return e.name == "grain_size" || e.name == "boundary_opening" || e.name == "boundary_closure";
  }));
  const auto& opening = find(c, "boundary_opening").parameters;
  REQUIRE(opening.size() == 2);
  CHECK(opening[1].key.assignments(2e-6).front() == "smooth_joint.aperture_m=2e-06");
  // Closure: share, aperture and friction, each absent where the base is (no open boundary, the
  // base phi_b), so that at its absent point the material is the base's.
  const auto& closure = find(c, "boundary_closure").parameters;
  REQUIRE(closure.size() == 3);
  CHECK(closure[0].key.keys.front() == "smooth_joint.damage_fraction");
  CHECK(closure[1].key.keys.front() == "smooth_joint.aperture_m");
  CHECK(closure[2].key.keys.front() == "smooth_joint.phi_b_deg");
  CHECK(closure[0].absent == 0);
  CHECK(closure[1].absent == 0);
  CHECK(closure[2].absent == 35);
  CHECK(closure[2].key.upper == 80);
  // A closure with no aperture is damage, and with no open share friction: its trials and power
  // curves move both with the share; boundary_opening's aperture too.
  CHECK(!closure[0].with_first);
  CHECK(closure[1].with_first);
  CHECK(closure[2].with_first);
  CHECK(opening[1].with_first);
  for (const auto& e : c)  // both corners of every effect's box are materials the reader accepts
    for (const bool upper : {false, true}) {
      auto o = kCoarse;
      for (const auto& p : e.parameters)
        for (auto& a : p.key.assignments(upper ? p.key.upper : p.key.lower)) o.push_back(a);
      CHECK_NOTHROW(dem::load_material(kGranulated, o));
    }
  // Heterogeneity: the coefficient of variation becomes a Weibull modulus with that CV,
  // sqrt(G(1 + 2/m) / G(1 + 1/m)^2 - 1) (m = 3.714 for 0.3).
  const auto& h = find(c, "grain_heterogeneity").parameters.front();
  const auto a = h.key.assignments(0.3).front();
  const double m = std::stod(a.substr(a.find('=') + 1));
  CHECK(std::sqrt(std::tgamma(1 + 2 / m) / std::pow(std::tgamma(1 + 1 / m), 2) - 1) == approx(0.3).epsilon(1e-6));
  CHECK(m == approx(3.714).epsilon(1e-3));
  CHECK(h.key.assignments(0).front() == "parallel_bond.weibull_modulus=0");
  // Grain size: two fractions summing to 1; a key that changes the specimen.
  const auto& g = find(c, "grain_size").parameters.front();
  CHECK(g.key.assignments(0.3).front() == "grains.fractions=[0.3, 0.7]");
  CHECK(g.key.changes_specimen());
  CHECK(g.absent == 0.5);
  // Friction: absent at the base phi_b; roughness absent at i = 0, its sigma_T fitted in decades.
  CHECK(find(c, "boundary_friction").parameters.front().absent == 35);
  const auto& r = find(c, "boundary_roughness").parameters;
  CHECK(r[0].absent == 0);
  CHECK(r[1].key.log_scale);
  CHECK(r[1].absent == 9);
}

TEST_CASE("dem-gbm: the confusion matrix counts the trials that ran, lists those with no replicate left with why, and counts the restarted nulls") {
  std::vector<DemTrial> trials(4);
  trials[0].truth = "none", trials[0].named = "none", trials[0].named_right = true;
  trials[1].truth = "none", trials[1].named = "failed", trials[1].seed = 1004, trials[1].failure = "no peak before the strain limit";
  trials[2].truth = "boundary_damage", trials[2].named = "boundary_damage", trials[2].named_right = true, trials[2].within_ci = true;
  trials[3].truth = "boundary_damage", trials[3].named = "none";
  trials[2].power = 0.9, trials[2].twin_named = "boundary_damage";
  trials[3].power = 0.45, trials[3].twin_named = "none", trials[3].null_restarted = true;
  const auto md = dem_confusion_markdown(trials, {"boundary_damage"});
  CHECK(md.find("in 1 of 3 files") != std::string::npos);
  // Named right with its exact 95 % interval (1 of 1: 2.5-100 %; 1 of 2: 1.3-98.7 %).
  CHECK(md.find("| none | 1 | 0 | 1/1 (3–100 %) | - | - | - |") != std::string::npos);
  CHECK(md.find("| boundary_damage | 1 | 1 | 1/2 (1–99 %) | 1/2 | 1.4/2 | 1/2 |") != std::string::npos);
  CHECK(md.find("1 trial(s) not counted") != std::string::npos);
  CHECK(md.find("- none from seed 1004: no peak before the strain limit") != std::string::npos);
  // A rival that was not hidden (diagnose-trials --hidden) but named a file has its column.
  trials[3].named = "boundary_closure";
  const auto rival = dem_confusion_markdown(trials, {"boundary_damage"});
  CHECK(rival.find("| hidden \\ named | none | boundary_damage | boundary_closure | named right |") != std::string::npos);
  CHECK(rival.find("| boundary_damage | 0 | 1 | 1 | 1/2 (1–99 %) |") != std::string::npos);
}

TEST_CASE("dem-gbm: hidden-effect trials on tiny specimens, two per row, name the hidden boundary damage, the paper's 75 deg "
          "boundary friction and nothing where there is none, and the diagnosis of the damage trial's data runs its final fit by the DEM, which is nearer the data there") {
  DemTrialsDef t;
  t.model = tiny("dem_gbm_trials", {"boundary_damage", "boundary_friction"});
  std::filesystem::remove_all(t.model.out);
  t.sigma3_MPa = {0, 3, 10};
  t.trials = 1;
  t.replicates = 2;
  const auto trials = run_dem_trials(t);
  REQUIRE(trials.size() == 3);  // none, then the catalogue's order: friction, damage
  // Replicate r of trial 1 on seed 1000 + r, each its own run.
  CHECK(trials.front().seed == 1001);
  CHECK(std::filesystem::exists(t.model.out / "runs" / "trial_boundary_damage_1_r2" / "evaluations" / "e000" / "seed1002"));
  auto of = [&](const std::string& truth) {
    for (const auto& x : trials)
      if (x.truth == truth) return x;
    throw std::runtime_error("no trial of " + truth);
  };
  CHECK(of("none").named == "none");
  CHECK(std::isnan(of("none").estimate));  // nothing hidden, nothing fitted
  const auto damage = of("boundary_damage");
  CHECK(damage.named == "boundary_damage");
  // Clearly damaged, and the hidden value within the estimate's 95 % interval. The noise is
  // scaled by the null's prediction, whose tensile strength is four times the damaged one's, so
  // the interval is wide on so few, so small specimens (0.78 +- 0.25 for 0.52);
  // scripts/dem_trials.sh reports the coverage.
  CHECK(damage.estimate > 0.2);
  CHECK(damage.within_ci);
  // The interval within_ci tests is the profile likelihood's, around the estimate.
  CHECK(damage.ci_lower <= damage.estimate);
  CHECK(damage.estimate <= damage.ci_upper);
  CHECK(damage.ci_lower <= damage.value);
  CHECK(damage.value <= damage.ci_upper);
  MESSAGE("damage ", damage.value, " estimated ", damage.estimate, " +- ", damage.std_err, "; friction named ", of("boundary_friction").named);
  // Its noise-free twin: the test's power at the hidden value, and the twin names the damage too.
  CHECK(damage.lambda > 0);
  CHECK(damage.power > 0.05 / 2);
  CHECK(damage.power <= 1);
  CHECK(damage.twin_named == "boundary_damage");
  // And at more seeds and specimens per row: as run first (the same power, to the bit), then more.
  REQUIRE(damage.power_by_design.size() == 5);
  CHECK(damage.power_by_design.front().first.model_seeds == 2);
  CHECK(damage.power_by_design.front().second == damage.power);
  CHECK(damage.power_by_design.back().first.specimens_per_row == 16);
  CHECK(damage.power_by_design.back().second >= damage.power);
  CHECK(dem_confusion_markdown(trials, {"boundary_friction", "boundary_damage"}).find("| hidden | 2 seeds, x1 | 8 seeds, x1 |") !=
        std::string::npos);
  CHECK(std::isnan(of("none").power));
  CHECK(of("none").twin_named.empty());
  MESSAGE("damage twin: lambda ", damage.lambda, ", power ", damage.power, "; friction twin: lambda ", of("boundary_friction").lambda,
          ", power ", of("boundary_friction").power, ", named ", of("boundary_friction").twin_named);
  // One round only: no model with both effects was built.
  CHECK(!std::filesystem::exists(t.model.out / "runs" / "boundary_friction+boundary_damage"));
  CHECK(std::filesystem::exists(t.model.out / "runs" / "null" / "evaluations" / "e000" / "seed2" / "ucs" / "summary.json"));

  // The damage trial's "measured" specimen as a lab file, diagnosed by diagnose_dem_gbm on the
  // same designs (kept on disk: only the confirmation runs are new).
  auto md = t.model;
  md.responses = {{"sigma_t_MPa", 1, 1, 0, ""}, {"UCS_MPa", 1, 1, 0, ""}, {"sigma1_MPa@3", 1, 1, 3, ""}, {"sigma1_MPa@10", 1, 1, 10, ""}};
  const DemGbmModel model(md);
  auto hidden = fitting::given_parameters(model);
  std::size_t at = md.free.size();
  for (const auto& e : model.catalogue()) {
    if (e.name == "boundary_damage") hidden[at] = damage.value;
    at += e.parameters.size();
  }
  // The scatter: the material as given on the model's 2 seeds and 8 more (100001-100008, kept by
  // the trial), less any whose test failed; one packing's deviations correlate between tests.
  CHECK(std::filesystem::exists(t.model.out / "runs" / "scatter" / "evaluations" / "e000" / "seed100008" / "ucs" / "summary.json"));
  CHECK(model.scatter_sample() >= 8);
  CHECK(model.scatter_sample() <= 10);
  const auto rho = model.seed_correlation();
  REQUIRE(rho.size() == 4);
  for (const auto& [a, row] : rho)
    for (const auto& [b, v] : row) {
      CHECK(v == approx(rho.at(b).at(a)));
      CHECK(std::abs(v) <= 1 + 1e-12);
      if (a == b) CHECK(v == 1);
    }
  MESSAGE("seed correlation sigma1@3 - sigma1@10: ", rho.at("sigma1_MPa@3").at("sigma1_MPa@10"), ", cv triaxial ", model.seed_cv().at("triaxial"));
  const auto r = model.simulate(hidden, damage.seed, 1, "trial_boundary_damage_1");  // kept by the trial
  const auto lab = rockmass::parse_lab_csv(
      fmt::format("test,sigma3_MPa,sigma1_MPa\ntension,{},0\nucs,0,{}\ntriaxial,3,{}\ntriaxial,10,{}\n", -r.at("sigma_t_MPa"),
                  r.at("UCS_MPa"), r.at("sigma1_MPa@3"), r.at("sigma1_MPa@10")),
      "damage trial");
  DemDiagnoseDef dd;
  dd.model = t.model;
  const auto d = diagnose_dem_gbm(lab, dd);
  REQUIRE(d.diagnosis.added == std::vector<std::string>{"boundary_damage"});
  REQUIRE(d.dem_error.empty());
  REQUIRE(d.dem_final_responses.size() == d.observations.size());
  // The base as given is the null design's first point, not run again; the final fit is run.
  CHECK(!std::filesystem::exists(t.model.out / "runs" / "confirm_base"));
  CHECK(std::filesystem::exists(t.model.out / "runs" / d.final_check.run / "evaluations" / "e000" / "seed2" / "ucs" / "summary.json"));
  // The final fit reported is the DEM's within twice the surrogates' error on every row, or the
  // refinements ran out; each refinement was a fit the surrogates missed by more, and it ran again.
  CHECK((std::abs(d.final_check.z) <= 2 || d.refinements.size() == dd.refinements));
  CHECK(d.final_check.run == (d.refinements.empty() ? "confirm_final" : fmt::format("confirm_final_{}", d.refinements.size() + 1)));
  for (const auto& f : d.refinements) {
    CHECK(std::abs(f.z) > 2);
    CHECK(f.run != d.final_check.run);
  }
  MESSAGE("refinements ", d.refinements.size(), "; the final fit's largest miss ", d.final_check.row, " z = ", d.final_check.z);
  CHECK(d.dem_base_responses.front() == approx(model.confirm(fitting::given_parameters(model), "unused").at("sigma_t_MPa")));
  // Run by the DEM, the final fit is nearer the data than the base in the fit's own measure (the
  // generalised chi-square with the rows' noise), and on the row damage acts on: the tensile strength comes down to the
  // damaged specimen's. (The RMS gap in MPa need not shrink: it is dominated by the confined rows'
  // seed scatter, which no effect here explains.)
  CHECK(d.dem.chi2_after < d.dem.chi2_before);

  // The noise: a row's scatter is cv times the value it is scaled by (its square, less the
  // surrogate's error, four times as large at twice the value), and the diagnosis scaled it by
  // the null fit's prediction, not by the measured value.
  model.build();  // every candidate's surrogates, as the diagnosis had them (their leave-one-out error is in sigma)
  for (const auto& f : d.refinements) model.learn(f.values, f.run);
  const auto as_measured = dem_observations(lab, 4);
  auto measured_scale = as_measured, doubled = as_measured, rebuilt = as_measured;
  set_noise(model, measured_scale);
  std::vector<double> twice;
  for (const auto& o : as_measured) twice.push_back(2 * o.value);
  set_noise(model, doubled, twice);
  const auto loo = model.surrogate_error();
  for (std::size_t i = 0; i < as_measured.size(); ++i) {
    const double l2 = std::pow(loo.at(response_name(as_measured[i])), 2);
    CHECK(std::pow(doubled[i].sigma, 2) - l2 == approx(4 * (std::pow(measured_scale[i].sigma, 2) - l2)));
  }
  // A row that gives its own sd (a lab's scatter): it replaces the virtual specimen's draw, the
  // model's packings stay. Without a given sd the specimen's part is n_seeds times the packings'.
  const double seeds = model.def().seeds, lab_sd = 1.5;
  for (const unsigned per_row : {1u, 4u}) {
    auto given_sd = as_measured;
    for (auto& o : given_sd) o.sigma = lab_sd, o.sigma_given = true;
    set_noise(model, given_sd, {}, {.model_seeds = 0, .specimens_per_row = per_row});
    for (std::size_t i = 0; i < as_measured.size(); ++i) {
      const double l2 = std::pow(loo.at(response_name(as_measured[i])), 2);
      const double packings2 = (std::pow(measured_scale[i].sigma, 2) - l2) / (1 + seeds);
      CHECK(std::pow(given_sd[i].sigma, 2) == approx(lab_sd * lab_sd / per_row + packings2 + l2));
    }
  }
  REQUIRE(d.noise_scale_MPa.size() == d.observations.size());
  set_noise(model, rebuilt, d.noise_scale_MPa);
  double moved = 0;
  for (std::size_t i = 0; i < rebuilt.size(); ++i) {
    CHECK(d.observations[i].sigma == rebuilt[i].sigma);
    moved = std::max(moved, std::abs(d.noise_scale_MPa[i] / as_measured[i].value - 1));
  }
  CHECK(moved > 1e-6);  // the null does not pass through every measured row
  REQUIRE(d.observations.front().group == "tension");
  const double measured_sigma_t = d.observations.front().value;
  CHECK(std::abs(d.dem_final_responses.front() - measured_sigma_t) < std::abs(d.dem_base_responses.front() - measured_sigma_t));

  // How base and final break: the highest confinement's test on the model's first seed, a replay
  // of that seed's test in the null design and in the final fit's confirmation (the same
  // strength to the bit), with its crack data. The damage unbonds boundaries before the test, so
  // fewer boundaries are left to crack.
  REQUIRE(d.crack_runs.size() == 2);
  auto strength_of = [&](const std::string& run) {
    return dem::load_lab_summary(t.model.out / "runs" / run / "evaluations" / "e000" / "seed1" / "biaxial_10MPa" / "summary.json")
        .at("sigma1_MPa")
        .get<double>();
  };
  const auto &base_cracks = d.crack_runs[0], &final_cracks = d.crack_runs[1];
  CHECK(base_cracks.label == "base");
  CHECK(base_cracks.value_MPa == strength_of("null"));
  CHECK(final_cracks.value_MPa == strength_of(d.final_check.run));
  for (const auto& c : d.crack_runs) {
    CHECK(c.response == "sigma1_MPa@10");
    CHECK(c.test == "biaxial_10MPa");
    CHECK(c.seed == 1);
    CHECK(c.cracks.at("total") > 0);
    CHECK(c.cracks.at("total") ==
          c.cracks.at("inter_tensile") + c.cracks.at("inter_shear") + c.cracks.at("intra_tensile") + c.cracks.at("intra_shear"));
    // One line per crack under the header; grains as blank-line separated polygons.
    CHECK(std::count(c.cracks_dat.begin(), c.cracks_dat.end(), '\n') == c.cracks.at("total") + 1);
    CHECK(c.grains_dat.find("\n\n") != std::string::npos);
  }
  const int inter_base = base_cracks.cracks.at("inter_tensile") + base_cracks.cracks.at("inter_shear");
  const int inter_final = final_cracks.cracks.at("inter_tensile") + final_cracks.cracks.at("inter_shear");
  CHECK(inter_final < inter_base);
  MESSAGE("inter-grain cracks at sigma3 = 10 MPa: base ", inter_base, ", damaged ", inter_final);

  // What the rows can show: per candidate, twins from absent to the far bound; the damage's test
  // gains power with its value, and a clear damage is named on its twin.
  // As run first: its rows' noise is the diagnosis', to the bit. Then more seeds and specimens.
  REQUIRE(d.power.size() == 5);
  CHECK(d.power[0].noise.model_seeds == 2);
  CHECK(d.power[0].noise.specimens_per_row == 1);
  auto as_run = dem_observations(lab, 4);
  set_noise(model, as_run, d.noise_scale_MPa, d.power[0].noise);
  for (std::size_t i = 0; i < as_run.size(); ++i) CHECK(as_run[i].sigma == d.observations[i].sigma);
  const auto& as_run_curves = d.power[0].curves;
  REQUIRE(as_run_curves.size() == 2);  // the candidates, in catalogue order
  CHECK(as_run_curves[0].effect == "boundary_friction");
  const auto& damage_power = as_run_curves[1];
  CHECK(damage_power.effect == "boundary_damage");
  CHECK(damage_power.level == approx(0.025));
  REQUIRE(damage_power.points.size() == 5);
  for (std::size_t k = 1; k < 5; ++k) CHECK(damage_power.points[k].value > damage_power.points[k - 1].value);
  CHECK(damage_power.points.back().twin.power > damage_power.points.front().twin.power);
  CHECK(damage_power.points.back().twin.named == "boundary_damage");
  for (const auto& p : damage_power.points) MESSAGE("damage twin ", p.value, ": lambda ", p.twin.lambda, ", power ", p.twin.power, ", named ", p.twin.named);
  // Less noise, more power at every value: 16 times the seeds and 16 specimens per row.
  const auto& quiet = d.power.back();
  CHECK(quiet.noise.model_seeds == 32);
  CHECK(quiet.noise.specimens_per_row == 16);
  for (std::size_t k = 0; k < 5; ++k) CHECK(quiet.curves[1].points[k].twin.lambda > damage_power.points[k].twin.lambda);

  // Learned, the final fit's DEM suite (kept: no new run) joins the surrogates, which then predict
  // it nearer than before.
  const auto points = model.dem_points();
  model.learn(d.diagnosis.final_fit.values, d.final_check.run);
  CHECK(model.dem_points() == points);
  std::vector<double> learned(d.observations.size());
  REQUIRE(model.predict(d.observations, d.diagnosis.final_fit.values, learned));
  double miss_before = 0, miss_after = 0;
  for (std::size_t i = 0; i < learned.size(); ++i)
    miss_before += std::pow(d.diagnosis.final_responses[i] - d.dem_final_responses[i], 2),
        miss_after += std::pow(learned[i] - d.dem_final_responses[i], 2);
  CHECK(miss_after < miss_before);
  MESSAGE("the surrogates at the final fit, RMS miss of the DEM: ", std::sqrt(miss_before / static_cast<double>(learned.size())), " MPa, learned ",
          std::sqrt(miss_after / static_cast<double>(learned.size())));

  // The report: the crack table and both pictures beside the diagnosis.
  const auto report = t.model.out / "report";
  std::filesystem::remove_all(report);
  OutputSet files(report, false);
  const bool plot = reports::gnuplot_available();
  reports::add_dem_diagnosis_report(files, d, plot);
  files.commit();
  if (plot) reports::run_gnuplot(report, "cracks.gp", reports::crack_pictures(d));
  const auto text = read_file(report / "diagnosis.md");
  CHECK(text.find("## How the base and the final model break (sigma3 = 10 MPa, seed 1)") != std::string::npos);
  CHECK(text.find(fmt::format("| total | {} | {} |", base_cracks.cracks.at("total"), final_cracks.cracks.at("total"))) != std::string::npos);
  CHECK(read_file(report / "cracks_final.dat") == final_cracks.cracks_dat);
  CHECK(text.find("## What these rows can show: each candidate's test on noise-free twins") != std::string::npos);
  // The cost of the tests behind it, kept or new: every summary under runs/ (the trials' too).
  CHECK(d.tests_kept > 5 * 3 * 4);
  CHECK(d.test_seconds > 0);
  CHECK(text.find(fmt::format("the {} tests kept under runs/", d.tests_kept)) != std::string::npos);
  CHECK(text.find("| boundary_damage | damage_fraction [-] (0) |") != std::string::npos);
  for (const auto& name : reports::dem_diagnosis_report_files(plot))
    if (name != "diagnosis.png") CHECK_MESSAGE(std::filesystem::exists(report / name), name);
  MESSAGE("run by the DEM: chi-square ", d.dem.chi2_before, " -> ", d.dem.chi2_after, ", sigma_t ", d.dem_base_responses.front(), " -> ",
          d.dem_final_responses.front(), " for ", measured_sigma_t, " MPa; RMS gap ", d.dem.before_MPa, " -> ", d.dem.after_MPa,
          " MPa (surrogates ", d.surrogate.before_MPa, " -> ", d.surrogate.after_MPa, ")");

  // A refinement, forced (any miss is too large): the first pass is the diagnosis above's first
  // pass to the bit, its fit joins the design, and the second pass's fit is run by the DEM in a
  // folder of its own.
  auto forced = dd;
  forced.refine_z = 0, forced.refinements = 1;
  const auto f = diagnose_dem_gbm(lab, forced);
  REQUIRE(f.refinements.size() == 1);
  const auto& first = f.refinements.front();
  const auto& d_first = d.refinements.empty() ? d.final_check : d.refinements.front();
  CHECK(first.run == "confirm_final");
  CHECK(first.values == d_first.values);
  CHECK(first.z == d_first.z);
  CHECK(first.added == d_first.added);
  CHECK(f.final_check.run == "confirm_final_2");
  CHECK(f.final_check.values == f.diagnosis.final_fit.values);
  CHECK(f.final_check.values != first.values);
  CHECK(std::filesystem::exists(t.model.out / "runs" / "confirm_final_2" / "evaluations" / "e000" / "seed2" / "ucs" / "summary.json"));
  CHECK(f.dem_base_responses == d.dem_base_responses);
  // The learned point was the DEM's own run of a fit it confirmed: it does not change what is
  // named (before fits went on past their iteration cap, the damage's stopped there and lost it).
  CHECK(f.diagnosis.added == d.diagnosis.added);
  MESSAGE("forced refinement: ", f.diagnosis.added.size(), " added, largest miss ", f.final_check.row, " z = ", f.final_check.z,
          " (first pass ", first.z, ")");

  // The paper's fix hidden: an apparent boundary friction of 75 deg, 8/9 of the way from the base's
  // 35 deg to the bound of 80, on the same designs (kept: only the trial file's specimens run).
  // Named, and recovered within its interval. These rows' power there is about 0.6 (the twin), so
  // this is one trial that must name it, not a rate: scripts/dem_trials.sh measures the rate.
  auto at75 = t;
  at75.hidden = {"boundary_friction"};
  at75.hidden_fraction = {8.0 / 9, 8.0 / 9};
  const auto strong = run_dem_trials(at75);
  REQUIRE(strong.size() == 1);  // that effect only, no file without one
  const auto& friction = strong.front();
  CHECK(friction.truth == "boundary_friction");
  CHECK(friction.value == approx(75));
  CHECK(friction.seed == 1001);
  // Runs of their own: the first trial's file (at 0.65 of the way) is kept, not rerun over.
  CHECK(std::filesystem::exists(t.model.out / "runs" / "trial_boundary_friction_1_at0.889_r2" / "evaluations" / "e000" / "seed1002"));
  CHECK(std::filesystem::exists(t.model.out / "runs" / "trial_boundary_friction_1" / "evaluations" / "e000" / "seed1001"));
  CHECK(friction.named == "boundary_friction");
  CHECK(friction.estimate > 60);
  CHECK(friction.within_ci);
  CHECK(friction.twin_named == "boundary_friction");
  CHECK(friction.power > of("boundary_friction").power);  // a larger effect, more power
  REQUIRE(friction.power_by_design.size() == 5);
  CHECK(friction.power_by_design.back().second > friction.power);
  MESSAGE("friction 75 deg: estimated ", friction.estimate, " +- ", friction.std_err, " (95 %: ", friction.ci_lower, " to ",
          friction.ci_upper, "); twin power ", friction.power, ", with 8 seeds and 4 per row ", friction.power_by_design[3].second);
}

TEST_CASE("dem-gbm: hidden-effect trials on tiny specimens, two per row: rough grain boundaries hidden (i = 40 deg, asperities "
          "unsheared) are named boundary_roughness over boundary_friction, i within its interval") {
  const auto model = tiny("dem_gbm_roughness", {"boundary_roughness", "boundary_friction", "boundary_damage"});  // a folder of its own
  const auto rough = one_strong_trial(model, {0, 3, 10, 20}, "boundary_roughness");  // 6 rows: c_b, i and sigma_T need 5
  CHECK(rough.value == approx(40));  // 8/9 of the way to i = 45 deg; sigma_T stays at its absent 1 GPa
  // The trial file's specimens slid on the engine's rough-joint law at that asperity angle.
  const auto summary = dem::load_lab_summary(model.out / "runs" / "trial_boundary_roughness_1_at0.889" / "evaluations" / "e000" /
                                             "seed1001" / "biaxial_10MPa" / "summary.json");
  CHECK(assigned(summary.at("material").get<std::string>(), "smooth_joint.roughness.i_deg") == approx(40));
  // Patton's sliding branch is an apparent friction phi_b + i, and friction is the one-parameter
  // rival: the rows must prefer the rough law.
  CHECK(rough.named == "boundary_roughness");
  CHECK(rough.estimate > 20);
  CHECK(rough.within_ci);
  // The base's refit absorbs most of the effect (its cohesion lifts every row), so the twin's
  // power is low here: this file names it, a rate it is not (reports/dem_diagnosis/README.md).
  CHECK(rough.lambda < rough.lambda_unfitted);
  MESSAGE("roughness i = 40 deg: estimated ", rough.estimate, " +- ", rough.std_err, " (95 %: ", rough.ci_lower, " to ", rough.ci_upper,
          "); twin lambda ", rough.lambda, " (", rough.lambda_unfitted, " before the base refits), power ", rough.power, ", named ",
          rough.twin_named);
}

TEST_CASE("dem-gbm: hidden-effect trials on tiny specimens, two per row: boundaries the heating opened and confinement closes "
          "(80 % open) are named boundary_closure over boundary_damage and boundary_friction, its open share within its interval") {
  // The calibrated base (c_b 10.6 MPa): on the as-given one's weak boundaries closure adds too
  // little beyond damage to pay for its two more parameters (reports/dem_diagnosis/README.md).
  auto model = tiny("dem_gbm_closure", {"boundary_damage", "boundary_friction", "boundary_closure"});  // a folder of its own
  model.material = GBMLAB_SOURCE_DIR "/reports/calibration/granulated_35deg/calibrated.toml";
  model.free = {calibration::parse_free_key("smooth_joint.c_b_Pa=2e6:4e7", model.material, model.overrides)};
  const auto closure = one_strong_trial(model, {0, 1, 3, 7, 15, 35}, "boundary_closure");  // 7 rows: c_b and closure's 3 need 6
  CHECK(closure.value == approx(0.8));  // 8/9 of the way to 0.9 open, with its aperture and friction
  const auto summary = dem::load_lab_summary(model.out / "runs" / "trial_boundary_closure_1_at0.889" / "evaluations" / "e000" /
                                             "seed1001" / "biaxial_15MPa" / "summary.json");
  const auto material = summary.at("material").get<std::string>();
  CHECK(assigned(material, "smooth_joint.damage_fraction") == approx(0.8));
  CHECK(assigned(material, "smooth_joint.aperture_m") == approx(2e-6 * 8 / 9));
  CHECK(assigned(material, "smooth_joint.phi_b_deg") == approx(75));
  CHECK(closure.named == "boundary_closure");
  CHECK(closure.within_ci);
  // So open a share is far from the null (the twin's power), and the noise-free twin names closure
  // too (at 0.59 open it names damage). Damage still mimics it: this is one file that must name it,
  // not a rate (on 11 rows, one specimen each, 5 seed sets, closure at this value is named in 3 of
  // 5 files and damage in the other 2; reports/dem_diagnosis/README.md).
  CHECK(closure.power > 0.8);
  CHECK(closure.twin_named == "boundary_closure");
  MESSAGE("closure 0.8 open: estimated ", closure.estimate, " +- ", closure.std_err, " (95 %: ", closure.ci_lower, " to ", closure.ci_upper,
          "); twin lambda ", closure.lambda, ", power ", closure.power);
}

TEST_CASE("dem-gbm: boundary_closure's surrogates learn from the points of the effects nested in it, on tiny specimens") {
  // A folder of its own: ctest runs the test cases side by side.
  auto d = tiny("dem_gbm_nested", {"boundary_damage", "boundary_friction", "boundary_closure"});
  std::filesystem::remove_all(d.out);
  d.scatter_seeds = 2;  // the fewest packings the model takes: the scatter is not what is tested
  d.responses = {{"sigma_t_MPa", 1, 1, 0, ""}, {"UCS_MPa", 1, 1, 0, ""}, {"sigma1_MPa@3", 1, 1, 3, ""}, {"sigma1_MPa@10", 1, 1, 10, ""}};
  const DemGbmModel model(d);
  model.build();
  // Designs of max(2 d + 2, 6) points: the null's (c_b) in every model; damage's and friction's
  // (c_b and one key each) in closure (c_b, its open share, aperture and friction), whose keys
  // they set, at its aperture 0 and the base's friction, or at no open share; not in each other.
  CHECK(model.surrogate_points("null") == 6);
  CHECK(model.surrogate_points("boundary_damage") == 6 + 6);
  CHECK(model.surrogate_points("boundary_friction") == 6 + 6);
  CHECK(model.surrogate_points("boundary_closure") == 10 + 6 + 6 + 6);
  CHECK(model.surrogate_points("boundary_roughness") == 0);  // not built
  // So at no aperture and the base's friction closure predicts what damage does: both surrogates
  // hold the same damage runs (common random numbers), closure's own design lies elsewhere. (From
  // its own design and the null's alone, its sigma_t at a half open share was 82 % below damage's.)
  std::vector<fitting::Observation> rows(d.responses.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    rows[i].group = i == 0 ? "tension" : i == 1 ? "ucs" : "triaxial";
    rows[i].x = d.responses[i].sigma3_MPa;
  }
  const auto loo = model.surrogate_error();
  for (const double fraction : {0.2, 0.5}) {
    auto damage = fitting::given_parameters(model), closure = damage;
    damage[2] = fraction;   // c_b, friction's phi_b, damage's fraction, closure's share, aperture, phi_b
    closure[3] = fraction;
    std::vector<double> by_damage(rows.size()), by_closure(rows.size());
    REQUIRE(model.predict(rows, damage, by_damage));
    REQUIRE(model.predict(rows, closure, by_closure));
    for (std::size_t i = 0; i < rows.size(); ++i) {
      CHECK(std::abs(by_closure[i] - by_damage[i]) <= 2 * loo.at(response_name(rows[i])) + 0.1 * by_damage[i]);
      MESSAGE(response_name(rows[i]), " at fraction ", fraction, ": damage ", by_damage[i], ", closure ", by_closure[i], " (LOO ",
              loo.at(response_name(rows[i])), ")");
    }
  }
}

TEST_CASE("dem-gbm: the report says when the DEM does not confirm the surrogates' final fit") {
  DemDiagnosis r;
  fitting::Observation o;
  o.label = "ucs", o.group = "ucs", o.value = 20, o.sigma = 4, o.sigma_given = true;
  r.observations = {o};
  r.diagnosis.base_responses = {20}, r.diagnosis.final_responses = {18};
  // A candidate with its profile interval: an end on the bound is marked as one.
  fitting::CandidateScore friction;
  friction.effect = "boundary_friction";
  friction.fit.names = {"smooth_joint.c_b_Pa", "boundary_friction.phi_b_deg"}, friction.fit.values = {7, 41.5};
  friction.fit.std_err = {0.1, 3.5};
  friction.intervals = {{.parameter = "boundary_friction.phi_b_deg", .lower = 35, .upper = 48.25, .lower_at_bound = true}};
  r.diagnosis.rounds.push_back({.ranking = {friction}});
  r.dem_base_responses = {20.2}, r.dem_final_responses = {12};
  r.surrogate.chi2_before = 3.1, r.surrogate.chi2_after = 2.2;
  r.dem.chi2_before = 3.3, r.dem.chi2_after = 6.5;
  const auto worse = gbmlab::reports::dem_diagnosis_markdown(r);
  CHECK(worse.find("The DEM does not confirm the final fit") != std::string::npos);
  CHECK(worse.find("its chi-square is 6.5 against the base's 3.3") != std::string::npos);
  CHECK(worse.find("phi_b_deg = 41.5 ± 3.5 (95 %: 35 (bound)–48.25);") != std::string::npos);
  CHECK(gbmlab::reports::to_json(r)["rounds"][0]["ranking"][0]["profile_95"]["boundary_friction.phi_b_deg"]["upper"] == 48.25);
  r.dem.chi2_after = 3.0;  // confirmed: the DEM finds the final fit better too
  CHECK(gbmlab::reports::dem_diagnosis_markdown(r).find("does not confirm") == std::string::npos);
  // A refined fit: the pass that missed, and how the final fit fares against the surrogates.
  DemDiagnosis::Refinement missed;
  // The point as applied (every digit), shown to 6 digits; a text value as it is.
  missed.overrides = {"smooth_joint.c_b_Pa=2000000.0000000002", "grains.split=\"area\""}, missed.row = "ucs", missed.surrogate_MPa = 17.7, missed.dem_MPa = 12,
  missed.z = -4.2;
  r.refinements = {missed};
  r.final_check = missed, r.final_check.z = 1.5;
  const auto refined = gbmlab::reports::dem_diagnosis_markdown(r);
  CHECK(refined.find("**The surrogates were refined 1 time:**") != std::string::npos);
  CHECK(refined.find("| 1 | `smooth_joint.c_b_Pa=2e+06 grains.split=\"area\"` | none | ucs | 17.7 | 12 | -4.2 |") != std::string::npos);
  CHECK(refined.find("z = +1.5 in units of their leave-one-out error (within 2 times it: confirmed)") != std::string::npos);
  r.final_check.z = -3;
  CHECK(gbmlab::reports::dem_diagnosis_markdown(r).find("(beyond 2 times it, after 1 refinements: not confirmed)") != std::string::npos);
  CHECK(gbmlab::reports::to_json(r)["refinements"][0]["z_surrogate_error"] == -4.2);
  CHECK(gbmlab::reports::to_json(r)["refinements"][0]["overrides"][0] == "smooth_joint.c_b_Pa=2000000.0000000002");
}
