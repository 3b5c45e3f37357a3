#include "fitting/power.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <boost/math/distributions/non_central_chi_squared.hpp>
#include <boost/math/distributions/non_central_f.hpp>
#include <fmt/format.h>
#include <gsl/gsl_cdf.h>

#include "common/error.hpp"

namespace gbmlab::fitting {

double test_power(double lambda, std::size_t extra, double dof, bool estimated, double alpha_per, double min_statistic) {
  namespace bm = boost::math;
  const double k = static_cast<double>(extra);
  if (!(lambda >= 0) || extra == 0) return std::numeric_limits<double>::quiet_NaN();
  if (estimated && !(dof > 0)) return std::numeric_limits<double>::quiet_NaN();
  const double quantile = estimated ? gsl_cdf_fdist_Qinv(alpha_per, k, dof) : gsl_cdf_chisq_Qinv(alpha_per, k);
  const double critical = std::max(quantile, min_statistic);
  // The central tail at lambda = 0 (Boost 1.74's noncentral F gives -0.99 there): alpha_per at the test's own bar.
  if (lambda == 0) return critical == quantile ? alpha_per : estimated ? gsl_cdf_fdist_Q(critical, k, dof) : gsl_cdf_chisq_Q(critical, k);
  if (estimated) return bm::cdf(bm::complement(bm::non_central_f_distribution<double>(k, dof, lambda), critical));
  return bm::cdf(bm::complement(bm::non_central_chi_squared_distribution<double>(k, lambda), critical));
}

TwinOutcome noise_free_twin(const DiscrepancyModel& model, std::span<const Observation> observations,
                            std::span<const double> truth, const std::string& effect, const DiagnoseDef& def) {
  for (const auto& o : observations)
    if (!o.sigma_given)
      throw_input_error("", o.line, "sigma",
                        "row '{}': a noise-free twin needs every row's sigma given (an error model fitted to it would be zero)",
                        o.label);
  if (!def.candidates.empty() && std::find(def.candidates.begin(), def.candidates.end(), effect) == def.candidates.end())
    throw_input_error("", 0, "effects", "effect '{}' is not among the candidates", effect);
  std::vector<Observation> twin(observations.begin(), observations.end());
  std::vector<double> y(twin.size());
  if (!model.predict(twin, truth, y) || !std::all_of(y.begin(), y.end(), [](double v) { return std::isfinite(v); }))
    throw NumericalFailure(fmt::format("{}: no prediction at the twin's parameters", model.name()));
  for (std::size_t i = 0; i < twin.size(); ++i) twin[i].value = y[i];
  std::vector<double> off(truth.begin(), truth.end()), y_off(twin.size());
  std::size_t at = model.base_parameters().size();
  for (const auto& e : model.effects())
    for (const auto& p : e.parameters) off.at(at++) = p.absent;
  if (!model.predict(twin, off, y_off)) throw NumericalFailure(fmt::format("{}: no prediction at the twin's base", model.name()));
  for (std::size_t i = 0; i < twin.size(); ++i) y_off[i] = (y_off[i] - y[i]) / twin[i].sigma;
  decorrelate(twin, y_off);
  auto d_def = def;
  d_def.outlier_alpha = 0;  // a noise-free file has no outlier
  const auto d = diagnose(model, twin, d_def);  // its null from the model's base_starts() too
  TwinOutcome out;
  for (double r : y_off) out.lambda_unfitted += r * r;
  if (!d.added.empty()) out.named = d.added.front();
  const auto& ranking = d.rounds.front().ranking;
  const auto s = std::find_if(ranking.begin(), ranking.end(), [&](const CandidateScore& c) { return c.effect == effect; });
  if (s == ranking.end()) throw_input_error("", 0, "effects", "effect '{}' is not among the candidates", effect);
  out.lambda = std::max(d.rounds.front().null_chi2, 0.0);
  out.fitted_delta_chi2 = s->delta_chi2;
  out.extra = s->extra;
  const double alpha_per = def.alpha / static_cast<double>(ranking.size());
  const double aicc_bar = s->delta_aicc + s->delta_chi2;  // known sigmas: delta AICc = penalty - delta chi2
  out.threshold = std::max(gsl_cdf_chisq_Qinv(alpha_per, static_cast<double>(s->extra)), aicc_bar);
  out.power = test_power(out.lambda, s->extra, 0, false, alpha_per, aicc_bar);
  return out;
}

double PowerCurve::value_for(double power) const {
  // Power ~ Phi(sqrt(lambda) - sqrt(critical)) for one dof, and sqrt(lambda) is linear in the
  // value for an effect linear in it: interpolated in probit(power), the value comes out exact.
  auto probit = [](double p) { return gsl_cdf_ugaussian_Pinv(std::clamp(p, 1e-12, 1 - 1e-12)); };
  if (points.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto& first = points.front().twin;
  double v0 = absent, p0 = test_power(0, first.extra, 0, false, level, first.threshold);
  for (const auto& p : points) {
    if (p.twin.power >= power) {
      const double t = p.twin.power > p0 ? (probit(power) - probit(p0)) / (probit(p.twin.power) - probit(p0)) : 1;
      return v0 + std::clamp(t, 0.0, 1.0) * (p.value - v0);
    }
    v0 = p.value, p0 = p.twin.power;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

std::vector<PowerCurve> power_curves(const DiscrepancyModel& model, std::span<const Observation> observations,
                                     std::span<const double> base, const DiagnoseDef& def, std::size_t points) {
  if (points < 1) throw_input_error("", 0, "points", "a power curve needs at least one point");
  const auto base_parameters = model.base_parameters();
  const auto effects = model.effects();
  std::vector<double> absent(base.begin(), base.end());
  std::vector<std::size_t> offset;
  std::size_t at = base_parameters.size();
  for (const auto& e : effects) {
    offset.push_back(at);
    for (const auto& p : e.parameters) {
      if (at >= absent.size()) throw std::logic_error("power_curves: the base vector is shorter than the model's parameters");
      absent[at++] = p.absent;
    }
  }
  const auto candidates = def.candidates.empty() ? effects.size() : def.candidates.size();
  const double level = def.alpha / static_cast<double>(candidates);
  std::vector<PowerCurve> out;
  for (std::size_t e = 0; e < effects.size(); ++e) {
    const auto& effect = effects[e];
    if (!def.candidates.empty() && std::find(def.candidates.begin(), def.candidates.end(), effect.name) == def.candidates.end())
      continue;
    const auto& q = effect.parameters.front();
    PowerCurve c{effect.name, q.name, q.unit, q.absent, level, {}};
    for (std::size_t k = 1; k <= points; ++k) {
      auto truth = absent;
      const double fraction = static_cast<double>(k) / static_cast<double>(points);
      for (std::size_t j = 0; j < effect.parameters.size(); ++j)
        if (const auto& r = effect.parameters[j]; j == 0 || r.with_first) {
          const double far = std::abs(r.upper - r.absent) >= std::abs(r.lower - r.absent) ? r.upper : r.lower;
          truth[offset[e] + j] = r.absent + fraction * (far - r.absent);
        }
      c.points.push_back({truth[offset[e]], noise_free_twin(model, observations, truth, effect.name, def)});
    }
    out.push_back(std::move(c));
  }
  return out;
}

RateInterval rate_interval(std::size_t k, std::size_t n, double level) {
  if (k > n || !(level > 0 && level < 1)) throw std::invalid_argument("rate_interval: k <= n and 0 < level < 1");
  if (n == 0) return {};
  const double tail = (1 - level) / 2, kk = static_cast<double>(k), nn = static_cast<double>(n);
  return {k == 0 ? 0.0 : gsl_cdf_beta_Pinv(tail, kk, nn - kk + 1), k == n ? 1.0 : gsl_cdf_beta_Pinv(1 - tail, kk + 1, nn - kk)};
}

std::string rate_text(std::size_t k, std::size_t n) {
  if (n == 0) return "0/0";
  const auto r = rate_interval(k, n);
  const int digits = n >= 100 ? 1 : 0;  // hundreds of files resolve tenths of a percent
  return fmt::format("{}/{} ({:.{}f}–{:.{}f} %)", k, n, 100 * r.lower, digits, 100 * r.upper, digits);
}

}  // namespace gbmlab::fitting
