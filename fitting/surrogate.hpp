#pragma once
// A Gaussian-process surrogate of one expensive response over the unit cube: the mean and the
// standard deviation of the prediction anywhere, from a handful of evaluated points. Squared-
// exponential kernel with one length scale per dimension, a constant mean, a noise variance
// (the response's own scatter: seed-to-seed, for DEM responses); the hyperparameters maximise
// the marginal likelihood (GSL's simplex over their logs). Linear algebra: Eigen.
//
//   auto gp = fit_gaussian_process(xs, ys);   // xs in [0, 1]^d
//   auto [mean, sd] = gp.predict(x);
#include <utility>
#include <vector>

#include <Eigen/Dense>

namespace gbmlab::fitting {

struct GaussianProcess {
  std::vector<std::vector<double>> x;  // training points (unit cube)
  Eigen::VectorXd alpha;               // K^-1 (y - mean)
  Eigen::MatrixXd L;                   // Cholesky factor of K
  std::vector<double> length;          // per dimension (unit-cube units)
  double signal_var = 1, noise_var = 1e-6, mean = 0;
  double scale = 1;                    // responses were divided by this (their spread)

  // Mean and standard deviation of the latent response (noise excluded) at u.
  std::pair<double, double> predict(const std::vector<double>& u) const;
  // Leave-one-out residuals (prediction without point i - y_i), in closed form:
  // alpha_i / [K^-1]_ii (Rasmussen & Williams 2006, eq. 5.12). Their RMS is how far off the
  // surrogate is where it has not seen a run, the training points' own noise included.
  std::vector<double> loo_residuals() const;
};

// Needs at least 2 points. noise_floor: the smallest noise variance allowed, relative to the
// responses' variance (a deterministic response still gets a little jitter). min_length: the
// shortest length scale allowed; a response that jumps between neighbouring points (a DEM peak
// whose failure path changes) is then scatter for the noise variance, not a wiggle to follow.
GaussianProcess fit_gaussian_process(const std::vector<std::vector<double>>& x, const std::vector<double>& y,
                                     double noise_floor = 1e-6, double min_length = 0.03);

}  // namespace gbmlab::fitting
