// Space-filling designs and the Gaussian-process surrogate, against what they must do.
#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include <cmath>

#include "fitting/design.hpp"
#include "fitting/surrogate.hpp"

using namespace gbmlab::fitting;

TEST_CASE("design: Sobol points fill the cube evenly, bounds map both ways, log where asked") {
  const auto pts = sobol_unit(64, 3);
  REQUIRE(pts.size() == 64);
  for (std::size_t d = 0; d < 3; ++d) {
    int low = 0;
    for (const auto& p : pts) {
      CHECK(p[d] >= 0.0);
      CHECK(p[d] < 1.0);
      low += p[d] < 0.5;
    }
    CHECK(low == 32);  // a (0, m, s)-net: every half of every axis holds exactly half the points
  }
  const DesignBound lin{2, 6, false}, lg{1e6, 1e8, true};
  CHECK(to_value(lin, 0.25) == approx(3));
  CHECK(to_value(lg, 0.5) == approx(1e7));
  CHECK(to_unit(lg, to_value(lg, 0.3)) == approx(0.3));
}

TEST_CASE("surrogate: a Gaussian process reproduces a smooth response and knows where it is unsure") {
  auto f = [](const std::vector<double>& u) { return 10 + 3 * std::sin(3 * u[0]) + 2 * u[1] * u[1]; };
  const auto xs = sobol_unit(24, 2);
  std::vector<double> ys;
  for (const auto& x : xs) ys.push_back(f(x));
  const auto gp = fit_gaussian_process(xs, ys);
  double worst = 0;
  for (const auto& u : sobol_unit(50, 2, 100)) worst = std::max(worst, std::abs(gp.predict(u).first - f(u)));
  CHECK(worst < 0.15);  // 5 % of the response's range
  CHECK(gp.predict(xs[3]).second < 0.05);                         // sure at an evaluated point
  CHECK(gp.predict({1.6, 1.6}).second > gp.predict(xs[3]).second);  // less sure far outside
  // Noisy responses: the fitted noise absorbs the scatter instead of interpolating it.
  std::vector<double> noisy = ys;
  for (std::size_t k = 0; k < noisy.size(); ++k) noisy[k] += (k % 2 ? 0.3 : -0.3);
  const auto smooth = fit_gaussian_process(xs, noisy);
  CHECK(smooth.noise_var * smooth.scale * smooth.scale > 0.01);
}

TEST_CASE("surrogate: the closed-form leave-one-out residuals equal refitting without each point") {
  auto f = [](const std::vector<double>& u) { return 5 + std::cos(4 * u[0]) + u[1]; };
  const auto xs = sobol_unit(10, 2);
  std::vector<double> ys;
  for (std::size_t i = 0; i < xs.size(); ++i) ys.push_back(f(xs[i]) + 0.05 * std::sin(17.0 * static_cast<double>(i)));  // some noise
  const auto gp = fit_gaussian_process(xs, ys, 1e-4);
  const auto loo = gp.loo_residuals();
  REQUIRE(loo.size() == xs.size());
  auto k = [&](const std::vector<double>& a, const std::vector<double>& b) {
    double r2 = 0;
    for (std::size_t d = 0; d < a.size(); ++d) r2 += std::pow((a[d] - b[d]) / gp.length[d], 2);
    return gp.signal_var * std::exp(-0.5 * r2);
  };
  for (std::size_t i = 0; i < xs.size(); ++i) {  // the same hyperparameters, point i left out
    std::vector<std::size_t> rest;
    for (std::size_t j = 0; j < xs.size(); ++j)
      if (j != i) rest.push_back(j);
    const auto m = static_cast<Eigen::Index>(rest.size());
    Eigen::MatrixXd K(m, m);
    Eigen::VectorXd r(m), kv(m);
    for (Eigen::Index a = 0; a < m; ++a) {
      for (Eigen::Index b = 0; b < m; ++b) K(a, b) = k(xs[rest[a]], xs[rest[b]]) + (a == b ? gp.noise_var : 0.0);
      r(a) = ys[rest[a]] / gp.scale - gp.mean;
      kv(a) = k(xs[i], xs[rest[a]]);
    }
    const double pred = (gp.mean + kv.dot(K.ldlt().solve(r))) * gp.scale;
    CHECK(loo[i] == approx(pred - ys[i]).epsilon(1e-6));
  }
}

TEST_CASE("design: spread picks take the first, the last and evenly between, each once") {
  CHECK(spread_indices(11, 4) == std::vector<std::size_t>{0, 3, 6, 10});
  CHECK(spread_indices(5, 3) == std::vector<std::size_t>{0, 2, 4});
  CHECK(spread_indices(3, 10) == std::vector<std::size_t>{0, 1, 2});  // fewer than asked: all
  CHECK(spread_indices(7, 1) == std::vector<std::size_t>{6});
  CHECK(spread_indices(0, 3).empty());
}
