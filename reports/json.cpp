#include "reports/json.hpp"

#include <cmath>

namespace gbmlab::reports {

nlohmann::json number_or_null(double value) {
  if (!std::isfinite(value)) return nullptr;
  return value;
}

nlohmann::json number_or_null(const std::optional<double>& value) {
  return value ? number_or_null(*value) : nlohmann::json(nullptr);
}

nlohmann::json fit_to_json(const fitting::FitResult& fit) {
  nlohmann::json params = nlohmann::json::object();
  for (std::size_t k = 0; k < fit.names.size(); ++k)
    params[fit.names[k]] = {{"value", number_or_null(fit.values[k])}, {"std_err", number_or_null(fit.std_err[k])}};
  return {{"converged", fit.converged}, {"message", fit.message},           {"n", fit.n},
          {"rms_MPa", number_or_null(fit.rms)}, {"r2", number_or_null(fit.r2)}, {"parameters", params}};
}

// The parameters of the effects a fit switched on (those not fixed), plus the base ones.
nlohmann::json fitted_parameters(const fitting::FitResult& fit) {
  nlohmann::json out = nlohmann::json::object();
  // The covariance of fixed parameters is zero; that is how a fit marks what it held.
  for (std::size_t k = 0; k < fit.names.size(); ++k) {
    if (fit.covariance_ok && fit.covariance[k * fit.names.size() + k] == 0.0) continue;
    out[fit.names[k]] = {{"value", number_or_null(fit.values[k])}, {"std_err", number_or_null(fit.std_err[k])}};
  }
  return out;
}

nlohmann::json points_json(std::span<const fitting::Observation> observations, const fitting::Diagnosis& d) {
  nlohmann::json points = nlohmann::json::array();
  for (std::size_t k = 0; k < observations.size(); ++k) {
    const auto& o = observations[k];
    const double sigma = k < d.sigma.size() ? d.sigma[k] : o.sigma;
    auto z = [&](double pred) { return (pred - o.value) / sigma; };
    points.push_back({{"label", o.label}, {"group", o.group}, {"sigma3_MPa", o.x}, {"measured_MPa", o.value},
                      {"sigma_MPa", sigma}, {"base_MPa", d.base_responses[k]}, {"base_z", z(d.base_responses[k])},
                      {"final_MPa", d.final_responses[k]}, {"final_z", z(d.final_responses[k])}, {"line", o.line}});
  }
  return points;
}

namespace {
// A candidate's profile-likelihood intervals by parameter name.
nlohmann::json profile_json(const fitting::CandidateScore& s) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& i : s.intervals) {
    out[i.parameter] = {{"lower", number_or_null(i.lower)}, {"upper", number_or_null(i.upper)}, {"lower_at_bound", i.lower_at_bound},
                        {"upper_at_bound", i.upper_at_bound}};
    if (!i.message.empty()) out[i.parameter]["message"] = i.message;
  }
  return out;
}
}  // namespace

nlohmann::json rounds_json(const fitting::Diagnosis& d) {
  using nlohmann::json;
  json rounds = json::array();
  for (const auto& round : d.rounds) {
    json ranking = json::array();
    for (const auto& s : round.ranking) {
      ranking.push_back({{"effect", s.effect},
                         {"delta_chi2", number_or_null(s.delta_chi2)},
                         {"extra_parameters", s.extra},
                         {"p_value", number_or_null(s.p_value)},
                         {"F", s.F > 0 ? json(s.F) : json(nullptr)},
                         {"F_residual_dof", s.F > 0 ? json(s.dof) : json(nullptr)},
                         {"delta_aicc", number_or_null(s.delta_aicc)},
                         {"delta_bic", number_or_null(s.delta_bic)},
                         {"significant", s.significant},
                         {"parameters", fitted_parameters(s.fit)}});
      if (!s.intervals.empty()) ranking.back()["profile_95"] = profile_json(s);  // when the diagnosis computed them
    }
    json ranges = json::array();
    for (const auto& g : round.where.ranges)
      ranges.push_back({{"group", g.group}, {"sigma3_from_MPa", g.x_from}, {"sigma3_to_MPa", g.x_to}, {"n", g.n},
                        {"mean_z", g.mean_z}});
    rounds.push_back({{"active", round.active},
                      {"null_chi2", round.null_chi2},
                      {"disagreeing_ranges", ranges},
                      {"trend_z_per_MPa", round.where.trend_slope},
                      {"trend_t", round.where.trend_t},
                      {"ranking", ranking},
                      {"chosen", round.chosen ? json(*round.chosen) : json(nullptr)}});
  }
  return rounds;
}

}  // namespace gbmlab::reports
