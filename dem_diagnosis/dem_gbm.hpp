#pragma once
// The grain-based DEM as a diagnosable model (fitting/discrepancy.hpp): where do virtual tests and
// lab data disagree, which grain-scale mechanism is missing, how much of the gap does it close.
// The seed paper's step 4 automated: the granulated marble calibrated on E, sigma_t and UCS with
// phi_b = 35 deg misses the confined strength; Bahrani et al. raised phi_b to 75 deg by hand.
//
// Base parameters: free material keys (the calibration's, e.g. smooth_joint.c_b_Pa), refitted in
// the null and in every candidate; log-scaled keys are fitted as log10 of their value.
// Effects (each with its absent value; catalogue below) switch on grain-scale mechanisms through
// the material TOML. Responses: sigma_t of a tension row, the UCS of a ucs row, sigma1 of a
// triaxial row at its sigma3 (biaxial virtual tests; at most max_confinements levels, the rows
// at other levels are reported as not simulated) [MPa].
//
// A DEM suite costs minutes, so the fits run on surrogates: for the null and for every candidate,
// a Sobol design over its parameters (the null's points, with the effect absent, join every
// candidate's), each point a suite on the same specimens and seeds (common random numbers),
// Gaussian processes of every response. The noise of an observation is estimated, not assumed:
// sd^2 = (cv y)^2 + (cv y)^2 / n_seeds + sd_surrogate^2, with y the row's expected
// value under the null (its fit's prediction, from a first pass scaled by the measured values:
// Pearson's chi-square, not Neyman's, whose sigma grows with the data and so hides an effect that
// strengthens the rock; the fitted parameters' intervals are at that scale too), cv the seed-to-seed
// coefficient of variation per test kind over the material as given on the model's seeds and the
// scatter seeds (independent packings; the measured specimen is one draw of that scatter; its
// square times nu / (nu - 2), the variance of a Student-t of the estimate's nu dof), n_seeds the
// model's seeds, sd_surrogate the RMS leave-one-out error of that response's surrogates over every
// model built (where the surrogate has not seen a run). A row that gives its sigma1_sd_MPa (the
// scatter of its measured value) has that in place of the first term, the virtual specimen's
// draw, which stands in for the measured specimen's only when the file says nothing. Two of
// these errors are shared between rows (fitting::Observation::shared), so the fits weigh the rows
// by their generalised chi-square: the model's packings (every design point runs the same seeds, so
// the leave-one-out error cannot see their draw) are one draw behind every prediction, correlated
// between responses as the seeds are (seed_correlation: a strong packing is strong at every
// confinement), and a surrogate's error is shared by the replicate rows of its response. Rows
// measured on one specimen (Observation::specimen: a virtual specimen tested at every confinement)
// share its draw in the same way. Independent rows would let replicates average the model's error
// away, and would count one packing's draw once per confinement, as if it were a trend with sigma3.
// Every test of every point is kept on disk
// (calibration::evaluate_points): an interrupted diagnosis resumes without redoing a run.
//
// Catalogue (parameter, absent value; mechanism):
//   boundary_roughness   rough grain boundaries, Patton with the asperities sheared above sigma_T
//                        (dem/engine/models/rough_joint.hpp), phi_r = the base phi_b:
//                        i_deg (0), sigma_T_Pa (1e9, never sheared at these stresses)
//   boundary_friction    the paper's fix: an apparent friction angle phi_b above the base (base)
//   boundary_damage      grain boundaries unbonded before the test (heating damage): fraction (0)
//   boundary_opening     boundaries the heating left unbonded and open: their fraction (0) and
//                        aperture_m (0, up to 4 um); they carry load only once closed; not a
//                        default candidate: at a zero aperture it is boundary_damage
//   boundary_closure     boundaries the heating opened, closed by confinement onto rough faces:
//                        open_fraction (0), aperture_m (0, up to 2 um) and their friction phi_b
//                        (the base's) together; not a default candidate: it holds boundary_damage,
//                        boundary_opening and boundary_friction
//   grain_size           the number fraction of the smaller grains (the base's); not a default
//                        candidate: its points cannot share specimens (new grains at each)
//   grain_heterogeneity  intra-grain bond strengths x Weibull factors of mean 1: their coefficient
//                        of variation (0)
#include <array>
#include <atomic>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "calibration/calibration.hpp"
#include "fitting/discrepancy.hpp"
#include "fitting/power.hpp"
#include "fitting/surrogate.hpp"
#include "rockmass/lab_data.hpp"

namespace gbmlab::dem_diagnosis {

struct DemEffectParameter {
  calibration::FreeKey key;  // the TOML key(s) and the bounds
  std::string name, unit;
  double absent = 0;
  bool with_first = false;  // fitting::EffectParameter::with_first: a part the effect is not itself without
};

struct DemEffect {
  std::string name;
  std::string meaning;    // one line of physics
  std::string mechanism;  // what it does at the grain scale, in words, for the report
  std::vector<DemEffectParameter> parameters;
};

std::vector<std::string> effect_names();

// The catalogue for a material, restricted to `names` (empty: every effect but grain_size,
// boundary_opening and boundary_closure). InputError for a name not in the catalogue or an effect
// the material cannot take (rough boundaries already, one grain size, heterogeneous bonds already,
// a friction with no room above it, damaged or open boundaries already).
std::vector<DemEffect> dem_effects(const std::filesystem::path& material, const std::vector<std::string>& overrides,
                                   const std::vector<std::string>& names);

// The responses an observation set needs: "sigma_t_MPa", "UCS_MPa", "sigma1_MPa@<sigma3>".
std::string response_name(const fitting::Observation& o);

struct DemModelDef {
  std::filesystem::path material;
  std::vector<std::string> overrides;         // --set, before the free keys
  std::vector<calibration::FreeKey> free;     // base parameters
  std::vector<std::string> effects;           // empty: the whole catalogue
  std::vector<calibration::Target> responses; // what the surrogates model (values unused)
  std::size_t budget = 0;                     // DEM points for the null and the round-1 candidates; 0: the minimum
  double width = 0.01, height = 0.025;        // specimens [m]
  unsigned seeds = 2;                         // replicate seeds of every point (>= 2: the scatter is estimated)
  unsigned first_seed = 1;                    // they are first_seed .. first_seed + seeds - 1
  // The material as given also runs on this many further seeds (scatter_first_seed()): with the
  // model's own, the independent packings whose spread is the seed-to-seed scatter. The design
  // points all run the model's seeds, so their spread is one draw of it however many points.
  unsigned scatter_seeds = 8;
  int jobs = 0;
  dem::Confinement confinement = dem::Confinement::walls;  // of the biaxial tests
  std::filesystem::path out;                  // runs/ under it
  const std::atomic<bool>* stop = nullptr;
  std::function<void(const std::string&)> log;
};

// The first of the scatter seeds, far from the model's and the measured files' (1001+):
// 100001 + (first_seed - 1) scatter_seeds, so that seed sets of a trial run never share one.
unsigned scatter_first_seed(const DemModelDef& def);

// Points per design of d parameters: max(2 d + 2, 6); the budget must hold them all.
std::size_t minimum_budget(std::size_t base_keys, const std::vector<DemEffect>& effects);

// One test of a point on the model's first seed and specimen, kept with the data of its crack
// picture (how the specimen broke). It replays that seed's test of the design or confirmation
// runs: the same specimen, material and loading, so the same strength.
struct CrackRun {
  std::string label;                 // base | final
  std::string response;              // the row's: sigma1_MPa@35, UCS_MPa, sigma_t_MPa
  std::string test;                  // its folder: biaxial_35MPa, ucs, tension
  unsigned seed = 0;
  double width_m = 0, height_m = 0;  // the specimen
  double value_MPa = 0;              // what the test measured
  std::map<std::string, int> cracks; // at the end of the test: inter_tensile, inter_shear, intra_tensile, intra_shear, total
  std::string grains_dat, cracks_dat;  // the picture's data (dem/lab/lab_output.hpp)
};

class DemGbmModel : public fitting::DiscrepancyModel {
public:
  // Checks everything (keys, bounds, budget) before any run. Designs run on first use (the null
  // and the candidates with build()).
  explicit DemGbmModel(DemModelDef def);
  ~DemGbmModel() override;
  std::string name() const override { return "dem-gbm"; }
  std::vector<fitting::Parameter> base_parameters() const override;
  std::vector<fitting::Effect> effects() const override;
  bool predict(std::span<const fitting::Observation> observations, std::span<const double> parameters,
               std::span<double> responses) const override;

  // Runs the designs of the null and of every single candidate (the diagnosis' first round).
  void build() const;
  // The seed-to-seed scatter, from the material as given on the model's seeds and the scatter
  // seeds: its coefficient of variation per test kind (tension | ucs | triaxial; the mean of the
  // kind's responses' cv^2), and between responses the correlation of the packings' deviations
  // (one packing is strong or weak in every test). Per response, the RMS leave-one-out error of
  // the surrogates built so far.
  std::map<std::string, double> seed_cv() const;
  std::map<std::string, std::map<std::string, double>> seed_correlation() const;
  std::size_t scatter_sample() const;  // packings behind them
  std::map<std::string, double> surrogate_error() const;
  // The points a built model's surrogates learn from (its design's, the learned ones and those of
  // every model nested in it: the null's, and in boundary_closure boundary_damage's and
  // boundary_friction's, whose keys it sets too); `model` as in the runs folder ("null",
  // "boundary_closure"); 0 for a model not built.
  std::size_t surrogate_points(const std::string& model) const;
  // A vector of values (base keys then effect parameters, as in the parameter vector) as the
  // material overrides it stands for.
  std::vector<std::string> overrides_of(std::span<const double> parameters) const;
  const std::vector<DemEffect>& catalogue() const { return effects_; }
  const DemModelDef& def() const { return def_; }
  std::size_t dem_points() const;  // points run (or kept) so far: the designs' and simulate()'s
  // Of their tests, the compression tests still hardening at the strain limit: their strength is
  // the largest stress within it (a ductile specimen read as a lab reads one), for the designs and
  // the simulated points alike, so that no seed is dropped for being ductile.
  std::size_t tests_at_strain_limit() const;
  // Every test kept under out/runs/ (this diagnosis' and any earlier run's in the folder) and
  // their own wall times summed [s, one thread each]: the cost of the runs behind a resumed diagnosis.
  std::pair<std::size_t, double> kept_tests() const;
  // Runs one point on other seeds (the measured data of a hidden-effect trial, a confirmation).
  std::map<std::string, double> simulate(std::span<const double> parameters, unsigned first_seed, unsigned n_seeds,
                                         const std::string& label) const;
  // Runs a fitted point, which the surrogates only predicted, on the model's own seeds and
  // specimens (common random numbers: its difference from the null design's runs is the point's,
  // not the packings'). The material as given is the null design's first point: no new run.
  std::map<std::string, double> confirm(std::span<const double> parameters, const std::string& label) const;
  // Adds a point confirm() ran under `label` to the training of its model's surrogates and of every
  // model that contains it, and refits them: where the surrogates were wrong, the fits now see the
  // DEM. Not while fits run.
  void learn(std::span<const double> parameters, const std::string& label) const;
  // The test of one row at a point, with its crack data, in runs/cracks_<label>/ (kept: a rerun
  // with the same point reads it; another point's material differs, so it runs again).
  CrackRun crack_run(std::span<const double> parameters, const fitting::Observation& row, const std::string& label) const;

private:
  struct Subspace;
  // One point's tests in runs/<label>/ with its subspace's definition, `adjust`ed (tests kept
  // there are reused), counted in dem_points() unless a replay of tests already counted;
  // Interrupted when stopped, NumericalFailure naming the label when a run failed.
  calibration::Evaluation run_point(std::span<const double> parameters, unsigned first_seed, unsigned n_seeds,
                                    const std::string& label, bool replay,
                                    const std::function<void(calibration::CalibrationDef&)>& adjust) const;
  Subspace& subspace(const std::vector<std::size_t>& active) const;
  void train(Subspace& s) const;
  DemModelDef def_;
  std::vector<DemEffect> effects_;
  std::vector<double> base_initial_;  // in fit coordinates
  std::vector<std::size_t> offset_;   // per effect: where its parameters start in the parameter vector
  std::vector<const DemEffectParameter*> parameter_at_;  // per position (null for the base keys)
  std::size_t per_design_extra_ = 0;
  mutable std::atomic<std::size_t> simulated_ = 0, simulated_at_limit_ = 0;
  mutable std::mutex mutex_;
  mutable std::map<std::vector<std::size_t>, std::unique_ptr<Subspace>> subspaces_;
};

// A noise other than the run's, for power: the model's mean over model_seeds packings (0: its
// own seeds) and each row a mean of specimens_per_row measured specimens (their scatter / sqrt).
struct NoiseDesign {
  unsigned model_seeds = 0;
  unsigned specimens_per_row = 1;
};

// The designs a report weighs: as run (seeds, 1), then 4 times the seeds, 4 specimens per row,
// both, and 16 times both.
std::vector<NoiseDesign> power_designs(unsigned seeds);

struct DemDiagnoseDef {
  DemModelDef model;
  fitting::DiagnoseDef diagnose{.max_rounds = 1};  // 1 here: every further round runs new designs
  std::size_t max_confinements = 4;   // triaxial levels simulated, spread over the file's
  double confined_ratio = 0.08;       // the confined range: sigma3 > ratio x the measured UCS
  // The final fit is run by the DEM; where the surrogates miss it by more than refine_z times their
  // leave-one-out error on some row, the point is learned (DemGbmModel::learn) and the diagnosis
  // rerun, at most `refinements` times (0: never). A fit goes where the surrogates promise most,
  // and at the edge of a design that is often where they are wrong.
  std::size_t refinements = 3;
  double refine_z = 2;
};

// How far a model is from the measured rows, at the base as given (before) and the final fit (after).
struct Gaps {
  double before_MPa = 0, after_MPa = 0;                    // RMS of response - measured over every row
  double confined_before_MPa = 0, confined_after_MPa = 0;  // ... over the triaxial rows above the threshold
  double chi2_before = 0, chi2_after = 0;                  // generalised chi-square with the noise the tests used [-]
  double confined_shrink() const { return confined_before_MPa > 0 ? 1 - confined_after_MPa / confined_before_MPa : 0; }
};

struct DemDiagnosis {
  std::vector<fitting::Observation> observations;  // their sigmas as the tests used them
  std::vector<double> noise_scale_MPa;      // per observation: the y of its sigma, the null fit's prediction
  std::vector<std::size_t> not_simulated;  // lines of rows at levels not simulated
  fitting::Diagnosis diagnosis;
  std::vector<DemEffect> catalogue;
  std::map<std::string, double> seed_cv;
  std::map<std::string, std::map<std::string, double>> seed_correlation;
  std::size_t scatter_sample = 0;  // packings of the material as given they come from
  std::map<std::string, double> surrogate_error_MPa;  // per response
  std::vector<std::string> final_overrides;  // the final model as material overrides
  double ucs_MPa = 0, confined_threshold_MPa = 0;
  std::size_t confined_n = 0;  // rows in the confined range
  Gaps surrogate;              // the surrogates' predictions
  // The same run by the DEM: the base as given and the final fit as suites on the model's seeds
  // (DemGbmModel::confirm). Empty responses and dem_error set when the final point's run failed.
  std::vector<double> dem_base_responses, dem_final_responses;  // per observation [MPa]
  Gaps dem;
  std::string dem_error;
  // A final fit the surrogates missed (DemDiagnoseDef::refinements), learned before the diagnosis reran.
  struct Refinement {
    std::vector<double> values;                    // the point, in fit coordinates
    std::vector<std::string> overrides;            // the same, as material overrides
    std::string run;                               // the runs/ folder of its DEM suite
    std::vector<std::string> added;                // what that pass named
    std::string row;                               // the row missed most
    double surrogate_MPa = 0, dem_MPa = 0, z = 0;  // there: predicted, run, (run - predicted) / the surrogates' error
    double chi2_surrogate = 0, chi2_dem = 0;       // the fit's generalised chi-square, predicted and run
  };
  std::vector<Refinement> refinements;
  // The same for the final fit reported (|z| <= refine_z: confirmed, or refinements ran out); its
  // run is set even when the DEM could not run it.
  Refinement final_check;
  double refine_z = 2;
  // How the base and the final model break: their tests at the highest simulated confinement (the
  // UCS without a triaxial row) on the model's first seed. Empty when dem_error is set.
  std::vector<CrackRun> crack_runs;
  // What these rows with this noise can show (fitting/power.hpp): per candidate, noise-free twins
  // at 5 values of its first parameter from absent to its far bound (with it the parameters that
  // move with it: boundary_closure's aperture and friction), the base at the null's fit;
  // where its test reaches 50 % and 80 % power, and what the workflow names there. The first
  // design is the noise as run; the others what more model seeds and specimens per row would buy
  // (the same surrogates: their error stays). Empty when a twin could not be evaluated.
  struct PowerDesign {
    NoiseDesign noise;
    std::vector<fitting::PowerCurve> curves;
  };
  std::vector<PowerDesign> power;
  std::size_t dem_points = 0, tests_at_strain_limit = 0;
  std::size_t tests_kept = 0;  // DemGbmModel::kept_tests()
  double test_seconds = 0;
  unsigned seeds = 0;
  double wall_seconds = 0;     // this run's (a resumed one reuses the kept tests)
};

// Observations from a lab file, the rows the DEM can simulate: tension, ucs and up to
// max_confinements triaxial levels. InputError naming the file when none is left (only
// true-triaxial rows, say) or no ucs row (the confined range is relative to it).
std::vector<fitting::Observation> dem_observations(const rockmass::LabData& measured, std::size_t max_confinements,
                                                   std::vector<std::size_t>* not_simulated = nullptr);

// Loadings of unit-variance factors per response whose products give the correlation between
// responses, rho = F F', from its eigenvectors: the smallest eigenvalues held at 1 % of the
// largest (an estimate from few packings may be nearly singular), each row rescaled to unit norm.
std::map<std::string, std::vector<double>> correlation_factors(const std::map<std::string, std::map<std::string, double>>& rho);

// The sigmas the workflow tests with (see the header comment), y a row's expected value
// (`expected`, one per row: the null fit's prediction) or, without it, its measured value; needs
// build(). It reads a row's own sigma as sigma1_sd_MPa, so it runs on rows as measured.
void set_noise(const DemGbmModel& model, std::vector<fitting::Observation>& observations,
               std::span<const double> expected = {}, NoiseDesign design = {});

DemDiagnosis diagnose_dem_gbm(const rockmass::LabData& measured, DemDiagnoseDef def);

// ---------------------------------------------------------------- hidden-effect trials

struct DemTrialsDef {
  DemModelDef model;                  // its responses are set from sigma3_MPa
  std::vector<double> sigma3_MPa{0, 5, 10, 20};  // 0: a UCS test; tension always
  unsigned trials = 5;                // per effect, plus as many with no effect
  unsigned replicates = 1;            // specimens per row of a trial file (a lab's replicates)
  unsigned model_seed_sets = 1;       // independent draws of the model's packings (model_seed_first)
  // The files' truths: "none" and candidates of the catalogue (empty: none, then every candidate).
  std::vector<std::string> hidden;
  // Where a hidden value lies on the way from absent to the far bound, spread evenly over the
  // trials from the first to the second (their middle for one trial).
  std::array<double, 2> hidden_fraction{0.4, 0.9};
  fitting::DiagnoseDef diagnose{.max_rounds = 1};
};

// The model's first seed in trial t (1-based) of K sets of n seeds each: set (t - 1) mod K, seeds
// 1 + k n .. (k + 1) n. Every model seed is a draw that all the trials on it share (their false
// alarms are not independent on one set), so K sets give K independent draws of the model.
unsigned model_seed_first(unsigned trial, unsigned sets, unsigned n_seeds);

struct DemTrial {
  std::string truth, named;          // "none" when no effect; named "failed" when no replicate ran
  double value = 0;                  // the hidden effect's first parameter (fit coordinates)
  double estimate = std::numeric_limits<double>::quiet_NaN(), std_err = estimate;  // fitted; NaN when its effect was not named
  // Its 95 % profile-likelihood interval (fitting::profile_interval; NaN when not named or a held
  // fit failed), which within_ci tests: held at a bound, the standard error is conditional on it.
  double ci_lower = estimate, ci_upper = estimate;
  bool named_right = false, within_ci = false;
  unsigned seed = 0;                 // of the first replicate
  unsigned model_first_seed = 1;     // the model's seeds: model_first_seed .. + its seeds - 1
  unsigned replicates = 0;           // in the trial file: a replicate whose run failed is left out
  std::size_t at_strain_limit = 0;   // its tests read at the strain limit (DemGbmModel::tests_at_strain_limit)
  std::string failure;               // the first failed replicate's error
  bool null_restarted = false;       // its null fit went lower from another start than the given base (fitting::Diagnosis)
  // The trial file's noise-free twin (fitting/power.hpp): the surrogates' prediction at the hidden
  // point with the trial's sigmas. Its test's noncentrality and power, and the effect it names:
  // the rate a perfect workflow would reach, and whether a rival mimics the hidden effect. NaN and
  // empty for "none" and when the twin could not be evaluated.
  double lambda = std::numeric_limits<double>::quiet_NaN(), power = lambda;
  double lambda_unfitted = lambda;   // its size before the base refits (fitting::TwinOutcome)
  double twin_fitted = lambda;       // the hidden effect's delta chi-square as fitted on the twin (<= lambda)
  std::string twin_named;
  // The twin's power at each of power_designs(the model's seeds); the first is `power`.
  std::vector<std::pair<NoiseDesign, double>> power_by_design;
};

// "Measured" data by the DEM with one effect on at a value the workflow is not told (its first
// parameter, and those that move with it, at hidden_fraction of their ways), on seeds the model
// does not use (trial t, replicate r of R: 1000 + (t - 1) R + r), each replicate its own row of
// the trial file, then the diagnosis on them by the model on trial t's seed set (its designs built
// once per set). InputError before any run when the sets would reach seed 1001, a hidden truth is
// not none or a candidate, or a fraction is outside (0, 1]. A replicate whose run fails (no peak
// before the strain limit, say) is left out of its file, as a lab leaves out a specimen that gave
// no strength; a trial with none left is "failed", reported and not counted.
std::vector<DemTrial> run_dem_trials(const DemTrialsDef& def);
// Rows: the hidden effect; columns: the first effect named (effects, then any other that named a
// file), named right, the parameter in its 95 % interval, and beside them what the rows could
// show: the sum of the twins' test powers (the count a workflow that names every significant
// effect right would reach on average) and how many twins named the hidden effect (a rival that
// mimics it wins on the twin too). Then the expected count at every power design: what more seeds
// and specimens per row would buy.
std::string dem_confusion_markdown(const std::vector<DemTrial>& trials, const std::vector<std::string>& effects);

}  // namespace gbmlab::dem_diagnosis
