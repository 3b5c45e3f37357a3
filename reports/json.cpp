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

}  // namespace gbmlab::reports
