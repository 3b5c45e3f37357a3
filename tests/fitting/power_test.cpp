// The power of the discrepancy engine's test: in closed form, and from the noise-free twin of a
// file against the rate at which the workflow names the effect on noisy files.
#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_randist.h>

#include "common/error.hpp"
#include "fitting/power.hpp"
#include "tests/fitting/flat_base.hpp"

using namespace gbmlab::fitting;

namespace {

// y = a + b x, with candidate effects "bend" (+ c x^2) and "step" (+ d for x > 5).
class Toy : public DiscrepancyModel {
public:
  std::string name() const override { return "toy"; }
  std::vector<Parameter> base_parameters() const override { return {{"a", 0.0}, {"b", 1.0}}; }
  std::vector<Effect> effects() const override {
    return {{"bend", "curvature", {{"c", 0.0, -0.5, 0.5, {0.05, -0.05}}}}, {"step", "offset", {{"d", 0.0, -5, 5, {0.5, -0.5}}}}};
  }
  bool predict(std::span<const Observation> obs, std::span<const double> p, std::span<double> out) const override {
    for (std::size_t k = 0; k < obs.size(); ++k) {
      const double x = obs[k].x;
      out[k] = p[0] + p[1] * x + p[2] * x * x + (x > 5 ? p[3] : 0);
    }
    return true;
  }
};

constexpr double kSigma = 0.1;

// n rows evenly over x in [0, 10].
std::vector<Observation> rows(double c, std::mt19937* rng, int n = 21) {
  std::normal_distribution<double> e(0, kSigma);
  std::vector<Observation> obs;
  for (int k = 0; k < n; ++k) {
    Observation o;
    o.group = "all";
    o.x = 10.0 * k / (n - 1);
    o.value = 1 + 2 * o.x + c * o.x * o.x + (rng ? e(*rng) : 0);
    o.sigma = kSigma;
    o.sigma_given = true;
    o.label = "x=" + std::to_string(o.x);
    obs.push_back(o);
  }
  return obs;
}

// The noncentrality of the bend's test in closed form: the part of c x^2 the null (a + b x)
// cannot take up, ||(I - H) c x^2||^2 / sigma^2, H the hat matrix of [1 x].
double bend_lambda(double c, int n_rows = 21) {
  const auto obs = rows(0, nullptr, n_rows);
  const auto n = static_cast<Eigen::Index>(obs.size());
  Eigen::MatrixXd X(n, 2);
  Eigen::VectorXd q(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double x = obs[static_cast<std::size_t>(i)].x;
    X(i, 0) = 1, X(i, 1) = x, q(i) = c * x * x;
  }
  const Eigen::VectorXd r = q - X * (X.transpose() * X).ldlt().solve(X.transpose() * q);
  return r.squaredNorm() / (kSigma * kSigma);
}

std::vector<double> truth(double c) { return {1, 2, c, 0}; }

// The rows with the model's prediction at p in place of their values.
std::vector<Observation> twin_rows_of(const DiscrepancyModel& model, std::vector<Observation> obs, std::vector<double> p) {
  std::vector<double> y(obs.size());
  REQUIRE(model.predict(obs, p, y));
  for (std::size_t i = 0; i < obs.size(); ++i) obs[i].value = y[i];
  return obs;
}

}  // namespace

TEST_CASE("power: a candidate's test in closed form") {
  // At no effect a test rejects at its level; chi-square with one dof has the normal closed form.
  CHECK(test_power(0, 1, 0, false, 0.01) == approx(0.01).epsilon(1e-6));
  CHECK(test_power(0, 2, 9, true, 0.01) == approx(0.01).epsilon(1e-6));
  const double c = gsl_cdf_chisq_Qinv(0.01, 1), z = 3;
  CHECK(test_power(z * z, 1, 0, false, 0.01) ==
        approx(gsl_cdf_ugaussian_P(z - std::sqrt(c)) + gsl_cdf_ugaussian_P(-z - std::sqrt(c))).epsilon(1e-6));
  // Noncentral F as its Poisson mixture of beta tails (Johnson, Kotz & Balakrishnan, ch. 30).
  const double d1 = 2, d2 = 10, lambda = 16, f = gsl_cdf_fdist_Qinv(0.01, d1, d2), x = d1 * f / (d1 * f + d2);
  double mixture = 0;
  for (unsigned j = 0; j < 200; ++j) mixture += gsl_ran_poisson_pdf(j, lambda / 2) * gsl_cdf_beta_Q(x, d1 / 2 + j, d2 / 2);
  CHECK(test_power(lambda, 2, d2, true, 0.01) == approx(mixture).epsilon(1e-6));
  // Estimating the noise costs power, the less the more rows; two dof less than one at the same size.
  CHECK(test_power(9, 1, 5, true, 0.01) < test_power(9, 1, 50, true, 0.01));
  CHECK(test_power(9, 1, 50, true, 0.01) < test_power(9, 1, 0, false, 0.01));
  CHECK(test_power(9, 2, 0, false, 0.01) < test_power(9, 1, 0, false, 0.01));
  CHECK(std::isnan(test_power(-1, 1, 0, false, 0.01)));
  // A bar above the critical value (the AICc rule on few rows) is the one the statistic must clear.
  const double bar = 2 * c;
  CHECK(test_power(z * z, 1, 0, false, 0.01, bar) ==
        approx(gsl_cdf_ugaussian_P(z - std::sqrt(bar)) + gsl_cdf_ugaussian_P(-z - std::sqrt(bar))).epsilon(1e-6));
  CHECK(test_power(0, 1, 0, false, 0.01, bar) == approx(gsl_cdf_chisq_Q(bar, 1)).epsilon(1e-6));
  CHECK(test_power(z * z, 1, 0, false, 0.01, c / 2) == test_power(z * z, 1, 0, false, 0.01));
}

TEST_CASE("power: the noise-free twin's noncentrality is the closed form, and its power the rate the workflow names the effect") {
  const Toy toy;
  const auto obs = rows(0, nullptr);
  const double c = 0.008;
  const auto twin = noise_free_twin(toy, obs, truth(c), "bend");
  CHECK(twin.lambda == approx(bend_lambda(c)).epsilon(1e-4));
  // Before the base refits, the whole bend: sum (c x^2 / sigma)^2; the line takes up the rest.
  double whole = 0;
  for (const auto& o : obs) whole += std::pow(c * o.x * o.x / kSigma, 2);
  CHECK(twin.lambda_unfitted == approx(whole).epsilon(1e-9));
  CHECK(twin.lambda < 0.2 * twin.lambda_unfitted);
  CHECK(twin.extra == 1);
  CHECK(twin.fitted_delta_chi2 == approx(twin.lambda).epsilon(1e-4));  // the bend's fit finds the truth
  CHECK(twin.power == approx(test_power(bend_lambda(c), 1, 0, false, 0.05 / 2)).epsilon(1e-3));
  CHECK(twin.power > 0.3);  // a size where the rate below means something
  CHECK(twin.power < 0.9);
  CHECK(twin.named == (twin.power > 0.5 ? "bend" : "none"));
  // Noisy files at that truth: the workflow names the bend about as often as the power says.
  std::mt19937 rng(7);
  const int files = 300;
  int named = 0;
  for (int k = 0; k < files; ++k) {
    const auto d = diagnose(toy, rows(c, &rng));
    named += !d.added.empty() && d.added.front() == "bend";
  }
  const double rate = static_cast<double>(named) / files, sd = std::sqrt(twin.power * (1 - twin.power) / files);
  CAPTURE(rate);
  CAPTURE(twin.power);
  CHECK(std::abs(rate - twin.power) < 3.5 * sd + 0.03);  // 0.03: a rival taking a few

  // On 6 rows the AICc rule's bar (2 + the small-sample terms: 10) is above the test's (5.0): the
  // power is the chance of clearing it, and the rate on noisy files follows that, not the test.
  const double c6 = 0.013;
  const auto few = noise_free_twin(toy, rows(0, nullptr, 6), truth(c6), "bend");
  CHECK(few.lambda == approx(bend_lambda(c6, 6)).epsilon(1e-4));
  CHECK(few.threshold == approx(10.0).epsilon(1e-6));
  CHECK(few.power == approx(test_power(few.lambda, 1, 0, false, 0.025, 10.0)).epsilon(1e-9));
  CHECK(few.power < test_power(few.lambda, 1, 0, false, 0.025) - 0.1);
  int named_few = 0;
  for (int k = 0; k < files; ++k) {
    const auto d = diagnose(toy, rows(c6, &rng, 6));
    named_few += !d.added.empty() && d.added.front() == "bend";
  }
  const double rate_few = static_cast<double>(named_few) / files, sd_few = std::sqrt(few.power * (1 - few.power) / files);
  CAPTURE(rate_few);
  CAPTURE(few.power);
  CHECK(std::abs(rate_few - few.power) < 3.5 * sd_few + 0.03);
}

TEST_CASE("power: curves grow with the effect, as its square for an effect linear in its parameter") {
  const Toy toy;
  const auto curves = power_curves(toy, rows(0, nullptr), truth(0), {}, 5);
  REQUIRE(curves.size() == 2);
  const auto& bend = curves.front();
  CHECK(bend.effect == "bend");
  CHECK(bend.parameter == "c");
  CHECK(bend.level == approx(0.025));
  REQUIRE(bend.points.size() == 5);
  for (std::size_t k = 0; k < 5; ++k) {
    CHECK(bend.points[k].value == approx(0.1 * static_cast<double>(k + 1)));
    CHECK(bend.points[k].twin.lambda == approx(bend_lambda(bend.points[k].value)).epsilon(1e-4));
  }
  // Here even the first point is far beyond detection: every power is 1 and value_for falls below it.
  CHECK(bend.points.front().twin.power > 0.999);
  CHECK(bend.value_for(0.8) < bend.points.front().value);
  // A finer curve near absent: the value at 80 % power has that power, to the interpolation.
  DiagnoseDef only_bend;
  only_bend.candidates = {"bend"};
  auto fine = power_curves(toy, rows(0, nullptr), truth(0), only_bend, 1).front();
  CHECK(fine.level == approx(0.05));
  fine.points.clear();
  for (double v : {0.004, 0.008, 0.012, 0.016}) fine.points.push_back({v, noise_free_twin(toy, rows(0, nullptr), truth(v), "bend", only_bend)});
  for (std::size_t k = 1; k < fine.points.size(); ++k) CHECK(fine.points[k].twin.power > fine.points[k - 1].twin.power);
  const double v80 = fine.value_for(0.8);
  REQUIRE(std::isfinite(v80));
  CHECK(noise_free_twin(toy, rows(0, nullptr), truth(v80), "bend", only_bend).power == approx(0.8).epsilon(0.01));
  CHECK(std::isnan(fine.value_for(0.99999999)));
}

namespace {
// y = a + b x + g h x^2: a bend that needs both of its parts (h in [0, 2], absent 0), h moving
// with g when with_first.
class Composite : public DiscrepancyModel {
public:
  explicit Composite(bool with_first) : with_first_(with_first) {}
  std::string name() const override { return "composite"; }
  std::vector<Parameter> base_parameters() const override { return {{"a", 0.0}, {"b", 1.0}}; }
  std::vector<Effect> effects() const override {
    return {{"bend", "curvature of two parts", {{"g", 0.0, 0, 0.5, {0.1}}, {"h", 0.0, 0, 2, {1}, "", with_first_}}}};
  }
  bool predict(std::span<const Observation> obs, std::span<const double> p, std::span<double> out) const override {
    for (std::size_t k = 0; k < obs.size(); ++k) out[k] = p[0] + p[1] * obs[k].x + p[2] * p[3] * obs[k].x * obs[k].x;
    return true;
  }

private:
  bool with_first_;
};
}  // namespace

TEST_CASE("power: a composite effect's curve moves its with_first parts with the first parameter") {
  // Alone the first part does nothing (the other absent): no power at any value.
  const auto alone = power_curves(Composite(false), rows(0, nullptr), truth(0), {}, 2).front();
  for (const auto& pt : alone.points) CHECK(pt.twin.lambda == approx(0).scale(1));
  // Together, at fraction k/2 of both ways: g = 0.25 k, h = k, a bend of c = g h.
  const auto both = power_curves(Composite(true), rows(0, nullptr), truth(0), {}, 2).front();
  REQUIRE(both.points.size() == 2);
  CHECK(both.points[0].value == approx(0.25));
  CHECK(both.points[0].twin.lambda == approx(bend_lambda(0.25 * 1)).epsilon(1e-4));
  CHECK(both.points[1].twin.lambda == approx(bend_lambda(0.5 * 2)).epsilon(1e-4));
}

TEST_CASE("power: the twin's null is fitted from several starts, not only where a flat base begins") {
  const gbmlab::testing::FlatBase model(-1, true, 0.5);  // starts at a = -1, the bend as the effect
  const auto obs = rows(0, nullptr);
  const double c = 0.005;
  const auto twin = noise_free_twin(model, obs, std::vector<double>{-1.0, c}, "bend");
  // From a = -1 the fit cannot move; from inside (0, 2) it takes up the bend's mean.
  double mean = 0, whole = 0, about_mean = 0;
  for (const auto& o : obs) mean += c * o.x * o.x / static_cast<double>(obs.size());
  for (const auto& o : obs)
    whole += std::pow(c * o.x * o.x / kSigma, 2), about_mean += std::pow((c * o.x * o.x - mean) / kSigma, 2);
  REQUIRE(mean < 2);
  CHECK(twin.lambda_unfitted == approx(whole).epsilon(1e-9));
  CHECK(twin.lambda == approx(about_mean).epsilon(1e-4));
  CHECK(twin.lambda < 0.5 * twin.lambda_unfitted);
  CHECK(fit_null(model, twin_rows_of(model, obs, {-1.0, c})).rss == approx(twin.lambda).epsilon(1e-9));  // the same null
}

TEST_CASE("power: a twin needs every row's sigma and a candidate effect") {
  const Toy toy;
  auto obs = rows(0, nullptr);
  DiagnoseDef only_step;
  only_step.candidates = {"step"};
  CHECK_THROWS_WITH_AS(noise_free_twin(toy, obs, truth(0.01), "bend", only_step), doctest::Contains("not among the candidates"),
                       gbmlab::InputError);
  obs[3].sigma_given = false;
  CHECK_THROWS_WITH_AS(noise_free_twin(toy, obs, truth(0.01), "bend"), doctest::Contains("every row's sigma given"), gbmlab::InputError);
}

TEST_CASE("power: a rate's exact interval is the one whose binomial tails are 2.5 % each") {
  for (const auto& [k, n] : {std::pair<std::size_t, std::size_t>{0, 5}, {5, 5}, {1, 10}, {2, 35}, {20, 27}, {3, 5}}) {
    const auto r = rate_interval(k, n);
    CHECK(r.lower < static_cast<double>(k) / static_cast<double>(n) + 1e-12);
    CHECK(r.upper > static_cast<double>(k) / static_cast<double>(n) - 1e-12);
    const auto kk = static_cast<unsigned>(k), nn = static_cast<unsigned>(n);
    if (k > 0) CHECK(gsl_cdf_binomial_Q(kk - 1, r.lower, nn) == approx(0.025).epsilon(1e-6));  // P(X >= k) at the lower end
    else CHECK(r.lower == 0.0);
    if (k < n) CHECK(gsl_cdf_binomial_P(kk, r.upper, nn) == approx(0.025).epsilon(1e-6));  // P(X <= k) at the upper end
    else CHECK(r.upper == 1.0);
  }
  // Closed forms at the ends: 0 of n up to 1 - 0.025^(1/n), n of n from 0.025^(1/n).
  CHECK(rate_interval(0, 5).upper == approx(1 - std::pow(0.025, 0.2)));
  CHECK(rate_interval(5, 5).lower == approx(std::pow(0.025, 0.2)));
  CHECK(rate_text(2, 35) == "2/35 (1–19 %)");  // 0.70-19.2 %
  CHECK(rate_text(5, 5) == "5/5 (48–100 %)");
  CHECK(rate_text(18, 600).rfind("18/600 (1.", 0) == 0);  // tenths of a percent from 100 trials
  CHECK(rate_text(0, 0) == "0/0");
  CHECK_THROWS_AS(rate_interval(3, 2), std::invalid_argument);
}
