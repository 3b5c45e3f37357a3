#pragma once
// Hidden-effect trials for the Hoek-Brown/GSI diagnosis: synthetic "measured" rock-mass data
// made with exactly one effect switched on at a value the workflow is not told (or none), with
// seeded lab-size noise, to check that the workflow names the right effect and recovers its
// parameter within its reported uncertainty. The confusion matrix is the evidence.
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rockmass/hb_gsi_model.hpp"

namespace gbmlab::rockmass {

struct HiddenEffectCase {
  std::string effect;     // "none" or a catalogue name
  std::string parameter;  // the effect parameter whose recovery is checked ("" for none)
  double value = 0;       // its hidden value
  LabData intact, measured;
  std::optional<double> outlier_sigma1_MPa;  // the planted outlier row's sigma1, if any
};

// How trial files look: the noise, replicates, confinement levels, an outlier, whether the rows
// give their sd, and the range of effect sizes. "known-sigma" is the original trial: 3 % noise on
// sigma1 (10 % on sigma_t) that every row states; the others look like lab files, which state none.
struct TrialVariant {
  std::string name = "known-sigma";
  double relative = 0.03;          // noise sd = sqrt(absolute^2 + (relative y)^2) [-]
  double absolute = 0;             // [MPa]
  double tension_relative = 0.10;  // of a tensile strength [-]
  bool sd_in_file = true;          // rows give sigma1_sd_MPa
  int ucs_replicates = 1;          // UCS rows, intact and rock mass
  int confined_replicates = 1;     // rows at one confined level of the rock mass
  int min_levels = 6, max_levels = 12;  // confined rock-mass levels
  bool uneven = false;             // levels crowded at low confinement
  bool outlier = false;            // one confined row 6 sd off
  fitting::Loss loss = fitting::Loss::squared;  // the loss the diagnosis fits with
  bool wide_effects = false;       // effect sizes from nearly absent to large (the power curve)
  bool true_triaxial = false;      // half the confined rows with sigma2 > sigma3 (always for intermediate_stress)
  bool noise_free = false;         // the same file without its noise (and outlier), each row stating its sd
};
std::vector<TrialVariant> trial_variants();  // every variant the report tables

// Seeded: sigma_ci, m_i, GSI, the effect's value, the confinement levels and the noise are all
// drawn from the seed; the variant says how.
HiddenEffectCase make_hidden_effect_case(const std::string& effect, unsigned seed, const TrialVariant& variant = {});

struct HiddenEffectOutcome {
  std::string truth, named;  // named: first effect added, or "none"
  bool named_right = false;
  bool recovered = false;    // |estimate - value| <= interval
  double estimate = 0, std_err = 0, value = 0;
  double interval = 0;       // half-width of the 95 % interval, t(0.975, n - p) std_err
  double size_z = 0;         // |value - absent| / std_err: how large the hidden effect was against its own error
  // How large it was as the workflow's test sees it: the square root of the test's noncentrality,
  // the chi-square by which the null misses the noise-free twin of the file at its rows' true sd
  // (= size_z for an effect linear in its parameter and not confounded with the base), and the
  // power that test (F or chi-square, its dof, alpha / candidates) has at that noncentrality.
  double size_lrt = std::numeric_limits<double>::quiet_NaN();
  double test_power = std::numeric_limits<double>::quiet_NaN();
  std::size_t set_aside = 0; // rows the diagnosis set aside as outliers
  bool outlier_found = false;  // the planted outlier among them
};

// noise_free: the file's twin from make_hidden_effect_case with variant.noise_free; sets size_lrt
// and test_power.
HiddenEffectOutcome run_hidden_effect_case(const HiddenEffectCase& c, const fitting::DiagnoseDef& def = {},
                                           const HiddenEffectCase* noise_free = nullptr);

struct HiddenEffectSummary {
  std::vector<std::string> labels;                        // "none" then the catalogue
  std::map<std::string, std::map<std::string, int>> confusion;  // truth -> named -> count
  std::map<std::string, int> trials, named_right, recovered;
  std::vector<HiddenEffectOutcome> outcomes;
  double alpha_per_candidate = 0;  // the level each candidate's test is held to (alpha / candidates)
};

// `seeds` trial files per hidden effect: "none" and every effect of the catalogue, or only those
// in `hidden` (e.g. {"none"} to measure false alarms on many files); an unknown name is an
// InputError. Every effect of the catalogue is a candidate either way.
HiddenEffectSummary run_hidden_effect_trials(unsigned seeds, const fitting::DiagnoseDef& def = {},
                                             const TrialVariant& variant = {}, const std::vector<std::string>& hidden = {});
// One row per hidden effect that was run.
std::string confusion_markdown(const HiddenEffectSummary& summary);
// Named right against the effect's size in units of its standard error (bins 0-1, 1-2, 2-3, 3-5, > 5),
// each cell beside a reference: the power a one-degree-of-freedom chi-square test at
// alpha_per_candidate would have on the same trials' sizes if each were exactly z standard errors
// from absent, P(chi2_1(z^2) > c) = Phi(z - sqrt c) + Phi(-z - sqrt c), averaged over the cell's
// trials. Far below it: the workflow loses power (localisation, a competing effect); above it:
// the fit's standard errors are conservative.
std::string power_markdown(const HiddenEffectSummary& summary);
// The same against size_lrt, beside test_power averaged over the cell: what the workflow's own
// test can do at that size. Below it: what the AICc rule, the localisation and the competing
// effects cost.
std::string test_power_markdown(const HiddenEffectSummary& summary);

}  // namespace gbmlab::rockmass
