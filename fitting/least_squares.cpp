#include "fitting/least_squares.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>

#include <ceres/ceres.h>
#include <fmt/format.h>
#include <glog/logging.h>

namespace gbmlab::fitting {
namespace {

// The model is evaluated once per parameter vector for all residuals, but Ceres gets one residual
// block per observation, because a robust loss acts on a whole block: one block for all
// residuals would down-weight the data set, not the outliers. The blocks' differencing visits the
// same perturbed vectors, so a small memo turns n model calls per Jacobian column into one.
class SharedModel {
public:
  explicit SharedModel(const LeastSquaresProblem& problem) : problem_(problem) {}

  // Residuals at x, or nullptr outside the model's domain.
  const std::vector<double>* at(std::vector<double> x) {
    if (auto it = memo_.find(x); it != memo_.end()) return it->second.empty() ? nullptr : &it->second;
    if (memo_.size() > 4 * x.size() + 16) memo_.clear();
    std::vector<double> r(problem_.n_residuals);
    bool ok = problem_.residuals(x, r);
    for (double v : r) ok = ok && std::isfinite(v);
    if (!ok) r.clear();
    auto& slot = memo_[std::move(x)] = std::move(r);
    return slot.empty() ? nullptr : &slot;
  }

private:
  const LeastSquaresProblem& problem_;
  std::map<std::vector<double>, std::vector<double>> memo_;
};

struct OneResidual {
  SharedModel* model;
  std::size_t n_params, k;
  bool operator()(double const* const* params, double* residual) const {
    std::vector<double> x(n_params);
    for (std::size_t j = 0; j < n_params; ++j) x[j] = params[j][0];
    const auto* r = model->at(std::move(x));
    if (!r) return false;
    residual[0] = (*r)[k];
    return true;
  }
};

// Ceres reports through glog; gbmlab reports the same facts in FitResult::message, so glog's
// own stderr lines (rank-deficient covariance, ...) would only be noise for users.
void quiet_glog() {
  static const bool once = [] {
    FLAGS_minloglevel = google::GLOG_FATAL;
    FLAGS_logtostderr = true;
    return true;
  }();
  (void)once;
}

ceres::LossFunction* make_loss(const FitDef& def) {
  switch (def.loss) {
    case Loss::huber: return new ceres::HuberLoss(def.loss_scale);
    case Loss::cauchy: return new ceres::CauchyLoss(def.loss_scale);
    case Loss::squared: break;
  }
  return nullptr;
}

}  // namespace

std::optional<Loss> parse_loss(std::string_view name) {
  if (name == "squared" || name == "none") return Loss::squared;
  if (name == "huber") return Loss::huber;
  if (name == "cauchy") return Loss::cauchy;
  return std::nullopt;
}

std::string_view loss_name(Loss loss) {
  switch (loss) {
    case Loss::huber: return "huber";
    case Loss::cauchy: return "cauchy";
    case Loss::squared: break;
  }
  return "squared";
}

std::optional<std::size_t> FitResult::index(std::string_view name) const {
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == name) return k;
  return std::nullopt;
}

double FitResult::value(std::string_view name) const {
  if (auto k = index(name)) return values[*k];
  throw std::out_of_range(fmt::format("no fitted parameter '{}'", name));
}

double FitResult::error(std::string_view name) const {
  if (auto k = index(name)) return std_err[*k];
  throw std::out_of_range(fmt::format("no fitted parameter '{}'", name));
}

FitResult least_squares(const LeastSquaresProblem& problem, const FitDef& def) {
  quiet_glog();
  const std::size_t p = problem.parameters.size();
  FitResult fit;
  fit.n = problem.n_residuals;
  for (const auto& par : problem.parameters) {
    fit.names.push_back(par.name);
    fit.values.push_back(par.initial);
    if (!par.fixed) ++fit.n_free;
  }
  fit.std_err.assign(p, kNaN);
  fit.at_bound.assign(p, false);
  fit.covariance.assign(p * p, 0.0);
  if (fit.n == 0 || p == 0) {
    fit.message = "nothing to fit (no residuals or no parameters)";
    return fit;
  }

  SharedModel model(problem);
  ceres::Problem ceres_problem;
  std::vector<double*> blocks;
  for (auto& v : fit.values) blocks.push_back(&v);
  for (std::size_t k = 0; k < fit.n; ++k) {
    auto* cost = new ceres::DynamicNumericDiffCostFunction<OneResidual, ceres::CENTRAL>(new OneResidual{&model, p, k});
    for (std::size_t j = 0; j < p; ++j) cost->AddParameterBlock(1);
    cost->SetNumResiduals(1);
    ceres_problem.AddResidualBlock(cost, make_loss(def), blocks);
  }
  for (std::size_t k = 0; k < p; ++k) {
    const auto& par = problem.parameters[k];
    if (par.fixed) {
      ceres_problem.SetParameterBlockConstant(blocks[k]);
      continue;
    }
    if (std::isfinite(par.lower)) ceres_problem.SetParameterLowerBound(blocks[k], 0, par.lower);
    if (std::isfinite(par.upper)) ceres_problem.SetParameterUpperBound(blocks[k], 0, par.upper);
  }

  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = def.max_iterations;
  options.function_tolerance = def.tolerance;
  options.gradient_tolerance = def.tolerance;
  options.parameter_tolerance = def.tolerance;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &ceres_problem, &summary);

  fit.brief_report = summary.BriefReport();
  fit.iterations = static_cast<int>(summary.iterations.size());
  fit.converged = summary.termination_type == ceres::CONVERGENCE && summary.IsSolutionUsable();
  fit.message = summary.message;

  fit.residuals.assign(fit.n, kNaN);
  if (!problem.residuals(fit.values, fit.residuals)) {
    fit.converged = false;
    fit.message += "; the model cannot be evaluated at the final parameters";
    return fit;
  }
  fit.rss = 0;
  for (double r : fit.residuals) fit.rss += r * r;
  fit.rms = std::sqrt(fit.rss / static_cast<double>(fit.n));
  if (!std::isfinite(fit.rss) || !std::all_of(fit.values.begin(), fit.values.end(), [](double v) { return std::isfinite(v); })) {
    fit.converged = false;
    fit.message += "; the residuals or parameters are not finite at the solution";
    return fit;
  }
  if (problem.observed.size() == fit.n) {
    double mean = 0;
    for (double y : problem.observed) mean += y;
    mean /= static_cast<double>(fit.n);
    double ss_tot = 0;
    for (double y : problem.observed) ss_tot += (y - mean) * (y - mean);
    if (ss_tot > 0) fit.r2 = 1.0 - fit.rss / ss_tot;
  }

  if (fit.n <= fit.n_free) {
    fit.message += fmt::format("; no standard errors: {} residuals for {} free parameters", fit.n, fit.n_free);
    return fit;
  }
  if (fit.n_free == 0) return fit;
  for (std::size_t k = 0; k < p; ++k) {
    const auto& par = problem.parameters[k];
    auto near = [&](double b) { return std::isfinite(b) && std::abs(fit.values[k] - b) <= 1e-9 * std::max(1.0, std::abs(b)); };
    fit.at_bound[k] = !par.fixed && (near(par.lower) || near(par.upper));
  }
  // Ceres' dense SVD does not survive a non-finite Jacobian (a model undefined just beside the
  // solution, at a bound): check it first.
  {
    ceres::CRSMatrix jacobian;
    ceres::Problem::EvaluateOptions eval;
    double cost = 0;
    const bool ok = ceres_problem.Evaluate(eval, &cost, nullptr, nullptr, &jacobian);
    const bool finite = std::all_of(jacobian.values.begin(), jacobian.values.end(), [](double v) { return std::isfinite(v); });
    if (!ok || !finite) {
      fit.message += "; no standard errors: the Jacobian is not finite at the solution";
      return fit;
    }
  }
  // Covariance of the free parameters; when that is rank deficient and some parameters stopped on
  // a bound, once more with those held there (a nuisance parameter driven to its bound, where it
  // no longer changes the fit, must not cost the others their standard errors).
  std::vector<bool> held(p);
  for (std::size_t k = 0; k < p; ++k) held[k] = problem.parameters[k].fixed;
  ceres::Covariance::Options cov_options;
  cov_options.algorithm_type = ceres::DENSE_SVD;
  cov_options.null_space_rank = 0;
  ceres::Covariance covariance(cov_options);
  auto compute = [&] {
    std::vector<std::pair<const double*, const double*>> pairs;
    for (std::size_t i = 0; i < p; ++i)
      for (std::size_t j = i; j < p; ++j)
        if (!held[i] && !held[j]) pairs.emplace_back(blocks[i], blocks[j]);
    return !pairs.empty() && covariance.Compute(pairs, &ceres_problem);
  };
  bool ok = compute();
  if (!ok && std::find(fit.at_bound.begin(), fit.at_bound.end(), true) != fit.at_bound.end()) {
    std::vector<std::string> names;
    for (std::size_t k = 0; k < p; ++k)
      if (fit.at_bound[k]) {
        held[k] = true;
        names.push_back(fit.names[k]);
        ceres_problem.SetParameterBlockConstant(blocks[k]);
      }
    ok = compute();
    if (ok) fit.message += fmt::format("; held at their bounds for the standard errors: {}", fmt::join(names, ", "));
  }
  if (!ok) {
    fit.message += "; no standard errors: the Jacobian is rank deficient at the solution";
    return fit;
  }
  const double scale = def.normalized_residuals
                           ? 1.0
                           : 2.0 * summary.final_cost / static_cast<double>(fit.n - fit.n_free);
  for (std::size_t i = 0; i < p; ++i)
    for (std::size_t j = i; j < p; ++j) {
      if (held[i] || held[j]) continue;
      double c = 0;
      covariance.GetCovarianceBlock(blocks[i], blocks[j], &c);
      fit.covariance[i * p + j] = fit.covariance[j * p + i] = c * scale;
    }
  for (std::size_t i = 0; i < p; ++i)
    if (!held[i]) fit.std_err[i] = std::sqrt(std::max(0.0, fit.covariance[i * p + i]));
  fit.covariance_ok = true;
  return fit;
}

}  // namespace gbmlab::fitting

namespace gbmlab::fitting {

double propagated_std_err(const FitResult& fit, const std::function<double(std::span<const double>)>& g) {
  if (!fit.covariance_ok) return kNaN;
  const std::size_t p = fit.values.size();
  std::vector<double> grad(p, 0.0), x = fit.values;
  for (std::size_t k = 0; k < p; ++k) {
    if (fit.covariance[k * p + k] == 0.0) continue;  // fixed parameter
    const double h = 1e-6 * std::max(1.0, std::abs(x[k]));
    x[k] = fit.values[k] + h;
    const double up = g(x);
    x[k] = fit.values[k] - h;
    const double down = g(x);
    x[k] = fit.values[k];
    grad[k] = (up - down) / (2 * h);
  }
  double var = 0;
  for (std::size_t i = 0; i < p; ++i)
    for (std::size_t j = 0; j < p; ++j) var += grad[i] * fit.covariance[i * p + j] * grad[j];
  return std::sqrt(std::max(0.0, var));
}

}  // namespace gbmlab::fitting
