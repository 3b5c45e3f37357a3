#include "fitting/surrogate.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <limits>

#include "common/error.hpp"
#include "fitting/minimize.hpp"

namespace gbmlab::fitting {
namespace {

double kernel(const std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& length, double var) {
  double r2 = 0;
  for (std::size_t k = 0; k < a.size(); ++k) r2 += (a[k] - b[k]) * (a[k] - b[k]) / (length[k] * length[k]);
  return var * std::exp(-0.5 * r2);
}

// Factorises K for the given hyperparameters; returns -log marginal likelihood (inf on failure).
double condition(GaussianProcess& gp, const Eigen::VectorXd& y) {
  const auto n = static_cast<Eigen::Index>(gp.x.size());
  Eigen::MatrixXd K(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j <= i; ++j)
      K(i, j) = K(j, i) = kernel(gp.x[static_cast<std::size_t>(i)], gp.x[static_cast<std::size_t>(j)], gp.length, gp.signal_var) +
                          (i == j ? gp.noise_var : 0.0);
  Eigen::LLT<Eigen::MatrixXd> llt(K);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  gp.L = llt.matrixL();
  const Eigen::VectorXd r = y.array() - gp.mean;
  gp.alpha = llt.solve(r);
  return 0.5 * r.dot(gp.alpha) + gp.L.diagonal().array().log().sum() + 0.5 * static_cast<double>(n) * std::log(2 * M_PI);
}

}  // namespace

std::pair<double, double> GaussianProcess::predict(const std::vector<double>& u) const {
  const auto n = static_cast<Eigen::Index>(x.size());
  Eigen::VectorXd k(n);
  for (Eigen::Index i = 0; i < n; ++i) k(i) = kernel(u, x[static_cast<std::size_t>(i)], length, signal_var);
  const double m = mean + k.dot(alpha);
  const Eigen::VectorXd v = L.triangularView<Eigen::Lower>().solve(k);
  const double var = std::max(0.0, signal_var - v.squaredNorm());
  return {m * scale, std::sqrt(var) * scale};
}

GaussianProcess fit_gaussian_process(const std::vector<std::vector<double>>& x, const std::vector<double>& y,
                                     double noise_floor, double min_length) {
  if (x.size() < 2 || x.size() != y.size()) throw_input_error("", 0, "surrogate", "a surrogate needs at least 2 evaluated points");
  const std::size_t d = x.front().size();
  GaussianProcess gp;
  gp.x = x;
  double m = 0;
  for (double v : y) m += v / static_cast<double>(y.size());
  double var = 0;
  for (double v : y) var += (v - m) * (v - m) / static_cast<double>(y.size());
  gp.scale = std::sqrt(var) > 0 ? std::sqrt(var) : std::max(std::abs(m), 1.0);
  Eigen::VectorXd ys(static_cast<Eigen::Index>(y.size()));
  for (std::size_t k = 0; k < y.size(); ++k) ys(static_cast<Eigen::Index>(k)) = y[k] / gp.scale;
  gp.mean = m / gp.scale;
  // Hyperparameters: log length scales, log signal variance, log noise variance.
  auto unpack = [&](std::span<const double> h, GaussianProcess& g) {
    g.length.resize(d);
    for (std::size_t k = 0; k < d; ++k) g.length[k] = std::exp(std::clamp(h[k], std::log(min_length), std::log(10.0)));
    g.signal_var = std::exp(std::clamp(h[d], std::log(1e-3), std::log(1e3)));
    g.noise_var = std::exp(std::clamp(h[d + 1], std::log(noise_floor), std::log(1.0)));
  };
  auto nll = [&](std::span<const double> h) {
    GaussianProcess g = gp;
    unpack(h, g);
    return condition(g, ys);
  };
  std::vector<double> h0(d + 2, std::log(0.5));
  h0[d] = 0, h0[d + 1] = std::log(std::max(noise_floor, 1e-2));
  auto best = minimize_simplex(nll, h0, std::vector<double>(d + 2, 1.0), 1e-6, 3000);
  for (double l0 : {0.2, 1.5}) {  // other starts: short and long correlation
    std::vector<double> h = h0;
    for (std::size_t k = 0; k < d; ++k) h[k] = std::log(std::max(l0, min_length));
    auto r = minimize_simplex(nll, h, std::vector<double>(d + 2, 1.0), 1e-6, 3000);
    if (r.f < best.f) best = r;
  }
  unpack(best.x, gp);
  condition(gp, ys);
  return gp;
}

std::vector<double> GaussianProcess::loo_residuals() const {
  const auto n = L.rows();
  const Eigen::MatrixXd K_inv = L.transpose().triangularView<Eigen::Upper>().solve(
      L.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(n, n)));
  std::vector<double> r(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) r[static_cast<std::size_t>(i)] = -alpha(i) / K_inv(i, i) * scale;
  return r;
}

}  // namespace gbmlab::fitting
