#pragma once
// Where do a model and measurements disagree, which missing effect explains it, and how much of
// the gap does adding it close? A model-agnostic engine: the model is a black box that predicts
// one response per observation from a parameter vector, and declares a catalogue of candidate
// effects it can switch on. The engine never needs derivatives, caches every evaluation, and fits
// independent candidates in parallel, so it also serves expensive models (DEM runs).
//
// The workflow (diagnose):
//  1. evaluate the base model as given and normalise the residuals by the measurement sigma;
//  2. localise the disagreement: per group, per contiguous range of the ordering coordinate x
//     (e.g. sigma3), and its trend with x;
//  3. fit the null model (the base with its free parameters refitted, from the given values and
//     from the model's base_starts()) and every candidate effect together with those free base
//     parameters, from the null's fit (Ceres, bounds, covariance);
//  4. score each candidate against the null: with the given sigmas (and the rows' shared errors:
//     the generalised chi-square), the chi-square drop and its
//     likelihood-ratio p-value; with an estimated error model (ErrorModel), an F test with the
//     null and the candidate both weighted by the error model refitted on the candidate's
//     residuals (the null's own takes the effect's misfit in as noise), whose scale is the
//     candidate's residual variance; Bonferroni over the candidates, AICc and BIC; the winner
//     is the significant candidate with the lowest AICc, or none;
//  5. add it and refit, reporting the gap per point before and after;
//  6. repeat with the remaining candidates until none is significant;
//  7. test every row against the final model (with the last round's best candidate) refitted
//     without it: its externally studentized residual, Bonferroni over the rows at outlier_alpha.
//     A row beyond chance is flagged; steps 1-6 rerun without it, and that result is taken when
//     it names other effects (the row hid or faked one), else the row stays; at most one row in
//     ten is set aside.
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "fitting/least_squares.hpp"

namespace gbmlab::fitting {

struct Observation {
  std::string label;   // for tables, e.g. "triaxial sigma3=10"
  std::string group;   // e.g. tension | ucs | triaxial
  double x = 0;        // ordering coordinate for ranges and trends (e.g. sigma3 [MPa])
  double x2 = 0;       // a second one (e.g. sigma2 - sigma3 of a true-triaxial row [MPa]); 0 when none
  double value = 0;    // measured response
  double sigma = 0;    // measurement standard deviation, > 0: given, or a start the error model refines
  bool sigma_given = false;  // from the data (a sd column): kept; else estimated with the model
  // A row of a kind too rare to estimate its own scatter (one tension test among triaxial ones)
  // does not inform the error model; its sigma is max(relative, min_relative) |y|, y its expectation.
  bool informs_error = true;
  double min_relative = 0;   // [-]
  std::size_t line = 0;
  // Errors this row shares with other rows, per source: this row's part of it as an sd [response
  // units], included in sigma (one specimen tested at several confinements; a model's own packings
  // behind all its predictions). Rows that share a source are correlated, and the fits minimise
  // the generalised chi-square of their residuals; independent rows would count one shared draw
  // once per row. Only for rows whose sigma is given.
  std::vector<std::pair<std::string, double>> shared;
  // The specimen the row was measured on when others were too (a multistage test, a virtual
  // specimen tested at every confinement); empty: its own. Read by a model's error model.
  std::string specimen;
};

// The measurement error of the observations that do not give theirs: sigma_i^2 = sigma_abs^2 +
// (relative y_i)^2, estimated by maximum likelihood on the residuals of each null fit (with the
// degrees-of-freedom correction n / (n - k)), replicates included. Lab scatter is roughly
// proportional to strength, so one absolute sigma for rows that differ tenfold would call
// ordinary scatter at high confinement a disagreement. y_i is the row's expectation, the fit's
// prediction (Pearson's chi-square), not its measured value (Neyman's): scaled by the data, a row
// measured high gets the larger sigma and so hides the effect that put it there.
struct ErrorModel {
  bool estimated = false;       // false: every observation gave its sigma (chi-square tests)
  double sigma_abs = 0;         // [response units]
  double relative = 0;          // [-]
  std::size_t n_estimated = 0;  // observations whose sigma it sets
  std::size_t replicate_groups = 0;  // (group, x) with more than one observation
};

struct EffectParameter {
  std::string name;
  double absent = 0;          // the value that switches the effect off
  double lower = 0, upper = 0;
  std::vector<double> starts; // where fits start (several: the engine tries each, keeps the best)
  std::string unit;
  // A part of a composite effect, which is itself only with its parts on together: where one value
  // stands for the effect (power curves, hidden-effect trials) it moves with the first parameter,
  // at the same fraction of its way from absent to its far bound.
  bool with_first = false;
};

struct Effect {
  std::string name;
  std::string meaning;        // one line of physics
  std::vector<EffectParameter> parameters;
};

// A model the workflow can diagnose. The parameter vector is the base parameters followed by
// every effect's parameters in catalogue order; an effect is off when its parameters are absent.
class DiscrepancyModel {
public:
  virtual ~DiscrepancyModel() = default;
  virtual std::string name() const = 0;
  // Base parameters at their given values; free ones are refitted in the null and every candidate.
  virtual std::vector<Parameter> base_parameters() const = 0;
  // Other points the null fit starts from (each a value per base parameter): the fit from the
  // given base is kept unless one of these goes lower. By default 5 points across the ranges of
  // the free, bounded base parameters (the fractions 0.1, 0.3, ... 0.9 of each): a surrogate or a
  // table can be flat where the base starts, and a fit from there stops at once.
  virtual std::vector<std::vector<double>> base_starts() const;
  virtual std::vector<Effect> effects() const = 0;
  // One response per observation; return false outside the model's domain. Must be thread safe.
  virtual bool predict(std::span<const Observation> observations, std::span<const double> parameters,
                       std::span<double> responses) const = 0;
};

// A parameter's profile-likelihood interval (profile_interval() below).
struct ProfileInterval {
  std::string parameter;  // its name in the fit (FitResult::names), e.g. "boundary_friction.phi_b_deg"
  double lower = kNaN, upper = kNaN;
  bool lower_at_bound = false, upper_at_bound = false;
  std::string message;
};

struct DiagnoseDef {
  double alpha = 0.05;       // family-wise false-alarm rate for accepting an effect (Bonferroni)
  int max_rounds = 3;
  double z_flag = 2.0;       // |normalised residual| counted as beyond noise
  bool parallel = true;      // fit the candidates of a round concurrently
  Loss loss = Loss::squared;  // huber/cauchy: an outlier row weighs less (loss_scale in units of sigma)
  double loss_scale = 2.0;
  std::vector<std::string> candidates;  // effects to consider (names from the catalogue); empty: all
  double outlier_alpha = 0.01;  // step 7 below: family-wise over the rows (gross errors only); 0: no outlier step
  // Every candidate's effect parameters get their 95 % profile-likelihood interval
  // (CandidateScore::intervals), where the sigmas are given: a few dozen refits per parameter.
  bool profile_intervals = false;
};

struct RangeDisagreement {
  std::string group;
  double x_from = 0, x_to = 0;
  std::size_t n = 0;
  double mean_z = 0;         // sign says over- (+) or under-prediction (-)
};

struct Localisation {
  struct Group {
    std::string group;
    std::size_t n = 0;
    double mean_z = 0, rms_z = 0;
    std::size_t beyond_noise = 0;
  };
  std::vector<Group> groups;
  std::vector<RangeDisagreement> ranges;  // contiguous runs of same-sign |z| > z_flag
  double trend_slope = 0;                 // d z / d x, least squares
  double trend_t = 0;                     // its t statistic
  bool has_x2 = false;                    // some observation has a second coordinate
  double trend2_slope = 0, trend2_t = 0;  // d z / d x2 and its t, over the observations with x2 != 0 or in their groups
};

struct CandidateScore {
  std::string effect;
  FitResult fit;
  double chi2 = 0;
  double delta_chi2 = 0;     // null - candidate (>= 0 is better); estimated: in the candidate's error model
  std::size_t extra = 0;     // parameters added
  double p_value = 1;        // known sigmas: likelihood ratio (chi-square, `extra` dof); estimated: F test
  double F = 0;              // the F statistic when the error model is estimated
  double dof = 0;            // its residual degrees of freedom (the error model's constants paid for)
  double delta_aicc = 0;     // candidate - null (< 0 is better)
  double delta_bic = 0;
  bool significant = false;
  std::vector<ProfileInterval> intervals;  // per parameter of the effect, with DiagnoseDef::profile_intervals
};

struct Round {
  std::vector<std::string> active;        // effects already in the model
  ErrorModel error_model;                 // as estimated on this round's null fit
  FitResult null_fit;
  double null_chi2 = 0;
  Localisation where;                     // of the null fit's residuals
  std::vector<CandidateScore> ranking;    // best (lowest AICc) first
  std::optional<std::string> chosen;
};

// A row the final model fails beyond chance (step 7).
struct FlaggedRow {
  std::size_t index = 0;     // in the observations given
  std::string label;
  std::size_t line = 0;
  double value = 0, predicted = 0;  // measured, and the final model's prediction when it was tested
  double statistic = 0;      // externally studentized residual: (prediction of the fit without it - value) / its sd
  double p_value = 1;        // two-sided (Student's t with an estimated error model, else normal), before Bonferroni
  bool set_aside = false;    // the search without it named other effects, and its result is the one reported
};

struct Diagnosis {
  std::string model;
  std::vector<double> base_responses, final_responses;
  std::vector<double> base_z;             // normalised residuals of the base model as given
  Localisation base_where;
  std::vector<Round> rounds;
  std::vector<std::string> added;         // effects the workflow added, in order
  bool null_restarted = false;            // the null fit went lower from one of base_starts() than from the given base
  FitResult final_fit;                    // all parameters (base + every effect), names included
  double gap_before_rms = 0;              // RMS of (prediction - value) over every row, base as given [response units]
  double gap_after_rms = 0;               // same, final model
  std::size_t evaluations = 0;            // distinct model evaluations
  ErrorModel error_model;                 // of the final fit
  std::vector<double> sigma;              // per observation, as the final tests used it
  std::vector<FlaggedRow> flagged;        // rows beyond chance under the final model, set aside or kept (step 7)
  double outlier_alpha = 0;               // the family-wise level they were tested at (DiagnoseDef's)
  std::string verdict;
};

// Throws InputError when the data cannot discriminate (fewer observations than the largest
// candidate needs plus two, a non-positive sigma) or the catalogue is malformed.
Diagnosis diagnose(const DiscrepancyModel& model, std::span<const Observation> observations,
                   const DiagnoseDef& def = {});

// The first round's null fit of diagnose() on the same rows: the base refitted with every effect
// absent, from its given values or the model's base_starts() (with an estimated error model, until
// its sigmas settle), the same bits. For a caller that scales the rows' noise by the null's
// prediction before diagnosing.
FitResult fit_null(const DiscrepancyModel& model, std::span<const Observation> observations, const DiagnoseDef& def = {});

// The profile-likelihood interval of one parameter of a fit with the effects `active` on (a
// Diagnosis' final_fit and added): the values at which the best fit with the parameter held there,
// every other free parameter refitted from `fit`, has a chi-square within the chi-square quantile
// (1 dof, `level`) of the fit's own; an end is the parameter's bound when the rise stays within it
// there. The rows carry the sigmas the fit used. The standard error's interval assumes a quadratic
// chi-square, which fails where the fit holds a parameter at a bound (the others' errors are then
// conditional on it) or the model is strongly curved; this one does not. NaN ends, and `message`,
// when a held fit fails.
ProfileInterval profile_interval(const DiscrepancyModel& model, std::span<const Observation> observations, const FitResult& fit,
                                 std::span<const std::string> active, std::string_view parameter, const DiagnoseDef& def = {},
                                 double level = 0.95);

// The error model that best explains residuals e (prediction - value) of the observations whose
// sigma is not given, after a fit with k free parameters; their sigma is set from it, at their
// prediction value + e. With a robust loss (huber, cauchy at loss_scale sigmas) the scale is that
// loss's M-estimate, made consistent at normal scatter: an outlier row inflates every sigma far
// less before the loss can down-weight it.
ErrorModel fit_error_model(std::vector<Observation>& observations, std::span<const double> residuals, std::size_t k,
                           Loss loss = Loss::squared, double loss_scale = 2.0);

// The model as given: base parameters at their values, every effect absent.
std::vector<double> given_parameters(const DiscrepancyModel& model);

// An observation's sigma under an error model: its own when given, else the model's at its
// expectation (a prediction; without one, its measured value).
double sigma_of(const ErrorModel& m, const Observation& o, std::optional<double> expected = {});

// Normalised residuals (prediction - value) / sigma of the observations, decorrelated in place:
// r <- L^-1 r with L L' the rows' error correlation (from `shared`), so that their sum of squares
// is the generalised chi-square; unchanged when no row shares an error. InputError when a row's
// shared parts exceed its sigma or its sigma is not given.
void decorrelate(std::span<const Observation> observations, std::span<double> r);

// Localisation of a residual vector (used for the base model and every null fit).
Localisation localise(std::span<const Observation> observations, std::span<const double> z, double z_flag);

}  // namespace gbmlab::fitting
