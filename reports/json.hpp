#pragma once
// JSON building blocks shared by every report and by the CLI's --json output. A value that does
// not exist (NaN, an empty optional) is written as null, never as a number.
#include <optional>
#include <span>

#include <nlohmann/json.hpp>

#include "fitting/discrepancy.hpp"
#include "fitting/least_squares.hpp"

namespace gbmlab::reports {

nlohmann::json number_or_null(double value);
nlohmann::json number_or_null(const std::optional<double>& value);

// {"converged", "message", "n", "rms_MPa", "r2", "parameters": {name: {"value", "std_err"}}}
nlohmann::json fit_to_json(const fitting::FitResult& fit);

// The parameters a fit did not hold fixed: {name: {"value", "std_err"}}.
nlohmann::json fitted_parameters(const fitting::FitResult& fit);

// Per observation: label, group, sigma3_MPa, measured_MPa, sigma_MPa (as the diagnosis tested
// with), base and final prediction with their z, line.
nlohmann::json points_json(std::span<const fitting::Observation> observations, const fitting::Diagnosis& d);

// The rounds of a diagnosis: per round the active effects, the null's chi2, where it disagrees,
// and the candidates ranked with their scores and fitted parameters (with their profile-likelihood
// intervals, "profile_95", when the diagnosis computed them).
nlohmann::json rounds_json(const fitting::Diagnosis& d);

}  // namespace gbmlab::reports
