#pragma once
// How large must an effect be before diagnose() can name it, on these rows with this noise? The
// noise-free twin of a file (the "Asimov data set", Cowan, Cranmer, Gross & Vitells 2011, Eur.
// Phys. J. C 71:1554): the model's own prediction at the true parameters in place of every
// measured value, each row keeping its sigma. On it the null misses by the noncentrality lambda of
// the candidate's likelihood-ratio test (its median statistic on noisy files), and the test's
// power follows from the noncentral chi-square (or F). What the twin's diagnosis names is what the
// workflow names on a typical file: a rival effect that mimics the true one wins there too.
//
// For a model whose runs are dear (the DEM) this is the power analysis before any trial is run,
// and for the trials the reference that says whether a miss was the noise's or the workflow's.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "fitting/discrepancy.hpp"

namespace gbmlab::fitting {

// P(reject) of a candidate's test at noncentrality lambda and level alpha_per: F(extra, dof) when
// the error model is estimated, chi-square(extra) when every row gives its sigma (Boost.Math's
// noncentral distributions). lambda = 0 gives alpha_per; NaN for a negative lambda or no extra dof.
// min_statistic: a further bar the statistic must clear (diagnose() also asks delta AICc < 0, on
// few rows a higher bar than the test's): the power is then P(statistic > max(critical, it)).
double test_power(double lambda, std::size_t extra, double dof, bool estimated, double alpha_per, double min_statistic = 0);

struct TwinOutcome {
  std::string named = "none";  // the first effect the twin's diagnosis adds
  // The null's chi-square on the twin (the candidate at the truth meets it exactly): the
  // noncentrality of the candidate's test, what the data can show.
  double lambda = 0;
  // The candidate's delta chi-square as the workflow fitted it on the twin: lambda when its fit
  // finds the truth, less when it stops short (a surrogate's ripples, a start far from it).
  double fitted_delta_chi2 = 0;
  // The twin's chi-square against the truth with every effect switched off and the base not
  // refitted: the effect's whole size. 1 - lambda / lambda_unfitted is the share of it that the
  // refitted base parameters mimic (an effect they can reproduce cannot be told from them).
  double lambda_unfitted = 0;
  // The delta chi-square the effect must beat to be named: the larger of its test's critical value
  // (alpha / candidates) and of the AICc rule's (its penalty for the extra parameters on these rows).
  double threshold = 0;
  double power = 0;            // P(chi-square(extra, lambda) > threshold): the chance a file like it names the effect significant
  std::size_t extra = 0;       // the effect's parameters
};

// The twin of `observations` (their sigmas given, as the diagnosis used them; shared errors kept)
// at the parameter vector `truth`, and its first round's test of `effect`. Its diagnosis, like
// every one, fits the null from the given base and from the model's base_starts(): a fit from the
// given values alone can stop where a surrogate is flat and so overstate lambda up to
// lambda_unfitted. InputError when a row's sigma is not given (an error model estimated on
// noise-free residuals would be zero) or the effect is not a candidate; NumericalFailure when the
// model cannot be evaluated at `truth`.
TwinOutcome noise_free_twin(const DiscrepancyModel& model, std::span<const Observation> observations,
                            std::span<const double> truth, const std::string& effect, const DiagnoseDef& def = {});

struct PowerPoint {
  double value = 0;     // the effect's first parameter (its others absent, or with it: EffectParameter::with_first)
  TwinOutcome twin;
};

struct PowerCurve {
  std::string effect, parameter, unit;
  double absent = 0;
  double level = 0;                // the test's alpha / candidates
  std::vector<PowerPoint> points;  // from absent towards the far bound
  // The smallest value at which the test has the given power (interpolated linearly in the
  // power's normal quantile between the points around it: exact for a one-parameter effect
  // linear in its value); NaN when even the far bound falls short.
  double value_for(double power) const;
};

// Per candidate effect (DiagnoseDef::candidates, all when empty): twins at `points` values of its
// first parameter, evenly from absent to its far bound (the upper on a tie; absent excluded), its
// with_first parameters at the same fractions of their ways, the base at `base` (a parameter
// vector; its effects are set absent). The rows as for noise_free_twin.
std::vector<PowerCurve> power_curves(const DiscrepancyModel& model, std::span<const Observation> observations,
                                     std::span<const double> base, const DiagnoseDef& def = {}, std::size_t points = 5);

// The exact (Clopper-Pearson) interval of a rate seen k times in n trials, at `level`: the rates
// under which k or more (for the lower end) or k or fewer (the upper) would be seen with
// probability (1 - level) / 2; 0 at k = 0, 1 at k = n. On the 5-10 files of a confusion matrix's
// row it bounds the rate rather than measures it (5 of 5: 48-100 %).
struct RateInterval {
  double lower = 0, upper = 1;
};
RateInterval rate_interval(std::size_t k, std::size_t n, double level = 0.95);
// "k/n (lower-upper %)", the 95 % interval in whole percents (tenths from 100 trials); "0/0" with none.
std::string rate_text(std::size_t k, std::size_t n);

}  // namespace gbmlab::fitting
