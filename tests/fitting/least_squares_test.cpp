#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include <cmath>
#include <random>

#include "fitting/least_squares.hpp"

using namespace gbmlab::fitting;

namespace {

struct Data {
  std::vector<double> x, y;
};

Data exponential_data(unsigned seed, double a, double b, double noise, int n = 40) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> e(0.0, noise);
  Data d;
  for (int k = 0; k < n; ++k) {
    const double x = 0.1 * k;
    d.x.push_back(x);
    d.y.push_back(a * std::exp(b * x) + e(rng));
  }
  return d;
}

LeastSquaresProblem exponential_problem(const Data& d) {
  LeastSquaresProblem p;
  p.parameters = {{"a", 1.0, 0.0, 100.0}, {"b", 0.1, -10.0, 10.0}};
  p.n_residuals = d.x.size();
  p.observed = d.y;
  p.residuals = [&d](std::span<const double> v, std::span<double> r) {
    for (std::size_t k = 0; k < d.x.size(); ++k) r[k] = v[0] * std::exp(v[1] * d.x[k]) - d.y[k];
    return true;
  };
  return p;
}

LeastSquaresProblem line_problem(const Data& d) {
  LeastSquaresProblem p;
  p.parameters = {{"intercept", 0.0}, {"slope", 0.0}};
  p.n_residuals = d.x.size();
  p.observed = d.y;
  p.residuals = [&d](std::span<const double> v, std::span<double> r) {
    for (std::size_t k = 0; k < d.x.size(); ++k) r[k] = v[0] + v[1] * d.x[k] - d.y[k];
    return true;
  };
  return p;
}

}  // namespace

TEST_CASE("least squares: recovers known parameters within the reported standard errors (seeded)") {
  const double a = 2.0, b = 0.3;
  int covered_a = 0, covered_b = 0;
  const int n_seeds = 60;
  for (int seed = 1; seed <= n_seeds; ++seed) {
    const auto d = exponential_data(static_cast<unsigned>(seed), a, b, 0.05);
    const auto fit = least_squares(exponential_problem(d));
    REQUIRE(fit.converged);
    REQUIRE(fit.covariance_ok);
    CHECK(fit.std_err[0] > 0);
    CHECK(fit.r2 > 0.99);
    covered_a += std::abs(fit.value("a") - a) < 1.96 * fit.error("a");
    covered_b += std::abs(fit.value("b") - b) < 1.96 * fit.error("b");
  }
  // Nominal 95 % coverage; 60 seeds below 85 % would mean the errors are too small.
  CHECK(covered_a >= 0.85 * n_seeds);
  CHECK(covered_b >= 0.85 * n_seeds);
  CHECK(covered_a <= n_seeds);
}

TEST_CASE("least squares: standard errors match the closed form for a straight line") {
  const auto d = exponential_data(7, 1.0, 0.0, 0.2);  // y = 1 + noise
  Data line = d;
  for (std::size_t k = 0; k < line.x.size(); ++k) line.y[k] += 0.5 * line.x[k];
  const auto fit = least_squares(line_problem(line));
  REQUIRE(fit.converged);
  // OLS: var(slope) = s^2 / Sxx, s^2 = RSS/(n-2)
  double mx = 0;
  for (double x : line.x) mx += x / static_cast<double>(line.x.size());
  double sxx = 0;
  for (double x : line.x) sxx += (x - mx) * (x - mx);
  const double s2 = fit.rss / static_cast<double>(fit.n - 2);
  CHECK(fit.error("slope") == approx(std::sqrt(s2 / sxx)).epsilon(1e-5));
  CHECK(fit.rms == approx(std::sqrt(fit.rss / static_cast<double>(fit.n))));
}

TEST_CASE("least squares: a robust loss resists outliers that pull plain least squares away") {
  auto d = exponential_data(3, 1.0, 0.0, 0.05);
  for (std::size_t k = 0; k < d.x.size(); ++k) d.y[k] += 2.0 * d.x[k];  // y = 1 + 2x
  d.y[5] += 6;
  d.y[20] += 8;
  d.y[33] -= 7;
  const auto plain = least_squares(line_problem(d));
  const auto huber = least_squares(line_problem(d), {.loss = Loss::huber, .loss_scale = 0.1});
  const auto cauchy = least_squares(line_problem(d), {.loss = Loss::cauchy, .loss_scale = 0.1});
  REQUIRE(huber.converged);
  REQUIRE(cauchy.converged);
  const double plain_err = std::abs(plain.value("slope") - 2.0) + std::abs(plain.value("intercept") - 1.0);
  const double huber_err = std::abs(huber.value("slope") - 2.0) + std::abs(huber.value("intercept") - 1.0);
  const double cauchy_err = std::abs(cauchy.value("slope") - 2.0) + std::abs(cauchy.value("intercept") - 1.0);
  CHECK(huber_err < 0.5 * plain_err);
  CHECK(cauchy_err < 0.5 * plain_err);
  CHECK(std::abs(cauchy.value("slope") - 2.0) < 0.05);
}

TEST_CASE("least squares: bounds hold, fixed parameters stay and carry no standard error") {
  const auto d = exponential_data(11, 2.0, 0.3, 0.01);
  auto p = exponential_problem(d);
  p.parameters[1].upper = 0.2;
  const auto bounded = least_squares(p);
  CHECK(bounded.value("b") <= 0.2);
  CHECK(bounded.value("b") == approx(0.2).epsilon(1e-6));

  auto q = exponential_problem(d);
  q.parameters[1] = {"b", 0.3, -10, 10, true};
  const auto fixed = least_squares(q);
  REQUIRE(fixed.converged);
  CHECK(fixed.value("b") == 0.3);
  CHECK(std::isnan(fixed.error("b")));
  CHECK(fixed.value("a") == approx(2.0).epsilon(0.01));
  CHECK(fixed.n_free == 1);
}

TEST_CASE("least squares: non-convergence and a degenerate problem are results, not crashes") {
  const auto d = exponential_data(5, 2.0, 0.3, 0.05);
  const auto short_run = least_squares(exponential_problem(d), {.max_iterations = 1});
  CHECK_FALSE(short_run.converged);
  CHECK_FALSE(short_run.message.empty());

  // y = (p + q) x: only the sum is identifiable.
  LeastSquaresProblem p;
  p.parameters = {{"p", 1.0}, {"q", 1.0}};
  p.n_residuals = d.x.size();
  p.residuals = [&d](std::span<const double> v, std::span<double> r) {
    for (std::size_t k = 0; k < d.x.size(); ++k) r[k] = (v[0] + v[1]) * d.x[k] - d.y[k];
    return true;
  };
  const auto degenerate = least_squares(p);
  CHECK_FALSE(degenerate.covariance_ok);
  CHECK(std::isnan(degenerate.error("p")));
  CHECK(degenerate.message.find("rank deficient") != std::string::npos);

  const Data two{{0.0, 1.0}, {1.0, 2.0}};
  const auto exact = least_squares(exponential_problem(two));
  CHECK(exact.message.find("no standard errors") != std::string::npos);
}

TEST_CASE("least squares: the delta method matches the linear closed form") {
  const auto d = exponential_data(9, 2.0, 0.3, 0.05);
  const auto fit = least_squares(exponential_problem(d));
  REQUIRE(fit.covariance_ok);
  const double expected = std::sqrt(4 * fit.covariance[0] + 12 * fit.covariance[1] + 9 * fit.covariance[3]);
  CHECK(propagated_std_err(fit, [](std::span<const double> v) { return 2 * v[0] + 3 * v[1]; }) ==
        approx(expected).epsilon(1e-6));
  CHECK(parse_loss("huber") == Loss::huber);
  CHECK_FALSE(parse_loss("l1").has_value());
}
