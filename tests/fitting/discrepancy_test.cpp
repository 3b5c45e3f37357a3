// The discrepancy engine on a toy model with a known catalogue.
#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "common/error.hpp"
#include "fitting/discrepancy.hpp"
#include "tests/fitting/flat_base.hpp"

using namespace gbmlab::fitting;

namespace {

// y = a + b x, with candidate effects "bend" (+ c x^2) and "kink" (+ d (x - x0)+).
class Toy : public DiscrepancyModel {
public:
  std::string name() const override { return "toy"; }
  std::vector<Parameter> base_parameters() const override { return {{"a", 0.0}, {"b", 1.0}}; }
  std::vector<Effect> effects() const override {
    return {{"bend", "curvature", {{"c", 0.0, -5, 5, {0.5, -0.5}}}},
            {"kink", "slope change", {{"d", 0.0, -10, 10, {1.0}}, {"x0", 5.0, 0.5, 9.5, {3.0, 7.0}}}}};
  }
  bool predict(std::span<const Observation> obs, std::span<const double> p, std::span<double> out) const override {
    for (std::size_t k = 0; k < obs.size(); ++k) {
      const double x = obs[k].x;
      out[k] = p[0] + p[1] * x + p[2] * x * x + p[3] * std::max(0.0, x - p[4]);
    }
    return true;
  }
};

std::vector<Observation> data(double c, double d, double x0, unsigned seed, double sigma = 0.1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> e(0, sigma);
  std::vector<Observation> obs;
  for (int k = 0; k <= 20; ++k) {
    const double x = 0.5 * k;
    Observation o;
    o.group = "all";
    o.x = x;
    o.value = 1 + 2 * x + c * x * x + d * std::max(0.0, x - x0) + e(rng);
    o.sigma = sigma;
    o.sigma_given = true;
    o.label = "x=" + std::to_string(x);
    obs.push_back(o);
  }
  return obs;
}

}  // namespace

using gbmlab::testing::FlatBase;

TEST_CASE("discrepancy: the null fit starts from the model's other starts where the given base stops short") {
  auto obs = data(0, 0, 5, 3);
  for (auto& o : obs) o.value += 0.5;  // a = 0.5, no bend
  const FlatBase stuck(-1, false), restarted(-1, true);
  const auto from_given = fit_null(stuck, obs);
  CHECK(from_given.value("a") == -1.0);
  CHECK(from_given.rss > 400);  // 21 rows 5 sigma off
  const auto null = fit_null(restarted, obs);
  CHECK(null.value("a") == approx(0.5).epsilon(0.1));
  CHECK(null.rss < 45);  // chi-square(20) at p 0.002
  // The stuck null names a bend that is not there (it takes up the offset); from the other starts nothing.
  CHECK(diagnose(stuck, obs).added == std::vector<std::string>{"bend"});
  const auto d = diagnose(restarted, obs);
  CHECK(d.null_restarted);
  CHECK(d.added.empty());
  CHECK(d.rounds.front().null_chi2 == null.rss);
  // Where the given base is best, the other starts change nothing, to the bit.
  const FlatBase given_best(0.5, true), given_only(0.5, false);
  const auto a = diagnose(given_best, obs), b = diagnose(given_only, obs);
  CHECK_FALSE(a.null_restarted);
  CHECK(a.rounds.front().null_fit.values == b.rounds.front().null_fit.values);
  CHECK(a.final_fit.values == b.final_fit.values);
}

TEST_CASE("discrepancy: names the effect that made the data and shrinks the gap") {
  const Toy toy;
  const auto bent = diagnose(toy, data(0.05, 0, 5, 1));
  REQUIRE(bent.added.size() >= 1);
  CHECK(bent.added.front() == "bend");
  CHECK(bent.final_fit.value("bend.c") == approx(0.05).epsilon(0.05));
  CHECK(bent.gap_after_rms < 0.2 * bent.gap_before_rms);
  const auto kinked = diagnose(toy, data(0, 1.5, 6.2, 2));
  REQUIRE_FALSE(kinked.added.empty());
  CHECK(kinked.added.front() == "kink");
  CHECK(kinked.final_fit.value("kink.x0") == approx(6.2).epsilon(0.03));
  // Localisation: the base model (a = 0, b = 1) under-predicts everywhere, increasingly with x.
  CHECK(kinked.base_where.trend_slope < 0);
  REQUIRE_FALSE(kinked.base_where.ranges.empty());
  CHECK(kinked.base_where.ranges.front().mean_z < 0);
}

TEST_CASE("discrepancy: plain noise around the base model gets no effect") {
  const Toy toy;
  int false_alarms = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) false_alarms += !diagnose(toy, data(0, 0, 5, seed)).added.empty();
  CHECK(false_alarms <= 2);
}

TEST_CASE("discrepancy: serial and parallel candidates give the same diagnosis, evaluations are cached") {
  const Toy toy;
  const auto obs = data(0.05, 0, 5, 3);
  const auto a = diagnose(toy, obs, {.parallel = false});
  const auto b = diagnose(toy, obs, {.parallel = true});
  CHECK(a.added == b.added);
  CHECK(a.final_fit.values == b.final_fit.values);
  CHECK(a.evaluations > 0);
}

namespace {
// The weighted least-squares estimate and standard error of y = a + b x + c x^2, in closed form.
std::pair<Eigen::Vector3d, Eigen::Vector3d> quadratic_fit(const std::vector<Observation>& obs) {
  Eigen::MatrixXd X(static_cast<Eigen::Index>(obs.size()), 3);
  Eigen::VectorXd y(X.rows());
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    const auto& o = obs[static_cast<std::size_t>(i)];
    X.row(i) << 1 / o.sigma, o.x / o.sigma, o.x * o.x / o.sigma;
    y(i) = o.value / o.sigma;
  }
  const Eigen::Matrix3d C = (X.transpose() * X).inverse();
  return {C * X.transpose() * y, C.diagonal().cwiseSqrt()};
}

// Toy with the bend's curvature bounded below by 0.
class ConvexToy : public Toy {
public:
  std::vector<Effect> effects() const override {
    auto e = Toy::effects();
    e[0].parameters[0].lower = 0;
    return e;
  }
};
}  // namespace

TEST_CASE("discrepancy: profile-likelihood intervals are the closed form's, on a bound too, where the standard error's are not") {
  // Linear in its parameters, the chi-square is quadratic: the profile interval is estimate +- 1.96
  // standard errors, for the bend's bounded curvature and for the base's open-ended slope.
  const Toy toy;
  const auto obs = data(0.05, 0, 5, 1);
  const auto d = diagnose(toy, obs);
  REQUIRE(d.added == std::vector<std::string>{"bend"});
  const auto [theta, se] = quadratic_fit(obs);
  const double z = std::sqrt(3.841458820694124);  // chi-square(1) at 0.95
  const auto c = profile_interval(toy, obs, d.final_fit, d.added, "bend.c");
  CHECK(c.message.empty());
  CHECK(c.parameter == "bend.c");
  CHECK(c.lower == approx(theta(2) - z * se(2)).epsilon(1e-4));
  CHECK(c.upper == approx(theta(2) + z * se(2)).epsilon(1e-4));
  CHECK_FALSE(c.lower_at_bound);
  // Asked for, every candidate of every round has them: the bend's is the same, the kink's two.
  const auto with = diagnose(toy, obs, {.profile_intervals = true});
  for (const auto& s : with.rounds.front().ranking) {
    REQUIRE(s.intervals.size() == (s.effect == "bend" ? 1 : 2));
    if (s.effect == "bend") CHECK(s.intervals[0].upper == approx(c.upper).epsilon(1e-6));
    for (const auto& i : s.intervals) CHECK(i.lower < i.upper);
  }
  CHECK(d.rounds.front().ranking.front().intervals.empty());  // not asked for
  const auto b = profile_interval(toy, obs, d.final_fit, d.added, "b");
  CHECK(b.lower == approx(theta(1) - z * se(1)).epsilon(1e-4));
  CHECK(b.upper == approx(theta(1) + z * se(1)).epsilon(1e-4));
  // A curvature below its bound: the fit holds it at 0 and its interval starts there. Its far end
  // is where the held chi-square, (c - c_u)^2 / se^2 above the unbounded minimum, rises 3.84 above
  // its value at 0: c_u + sqrt(c_u^2 + 3.84 se^2), nearer 0 than the 1.96 se a Wald interval takes.
  const ConvexToy convex;
  const auto concave = data(-0.01, 0, 5, 4);
  const auto [theta_u, se_u] = quadratic_fit(concave);
  REQUIRE(theta_u(2) < -3 * se_u(2));
  const auto at_bound = fit_null(convex, concave);  // the bend absent is its best fit with c >= 0
  const auto held = profile_interval(convex, concave, at_bound, std::vector<std::string>{"bend"}, "bend.c");
  CHECK(held.lower == 0.0);
  CHECK(held.lower_at_bound);
  CHECK(held.upper == approx(theta_u(2) + std::sqrt(theta_u(2) * theta_u(2) + z * z * se_u(2) * se_u(2))).epsilon(1e-4));
  CHECK(held.upper < z * se_u(2));
  // Only a free parameter of the fit has an interval.
  CHECK_THROWS_WITH_AS(profile_interval(toy, obs, d.final_fit, d.added, "kink.d"), doctest::Contains("'kink.d' is not free"),
                       gbmlab::InputError);
  CHECK_THROWS_WITH_AS(profile_interval(toy, obs, d.final_fit, d.added, "wobble"), doctest::Contains("'wobble' is not a parameter"),
                       gbmlab::InputError);
}

TEST_CASE("discrepancy: bad requests are refused") {
  const Toy toy;
  auto obs = data(0, 0, 5, 1);
  CHECK_THROWS_WITH_AS(diagnose(toy, obs, {.candidates = {"wobble"}}), doctest::Contains("unknown effect 'wobble'"),
                       gbmlab::InputError);
  const std::vector<Observation> few(obs.begin(), obs.begin() + 4);
  CHECK_THROWS_WITH_AS(diagnose(toy, few), doctest::Contains("cannot discriminate"), gbmlab::InputError);
  obs[3].sigma = 0;
  CHECK_THROWS_AS(diagnose(toy, obs), gbmlab::InputError);
  const auto only_bend = diagnose(toy, data(0, 1.5, 6.2, 2), {.candidates = {"bend"}});
  CHECK(only_bend.rounds.front().ranking.size() == 1);
}

TEST_CASE("discrepancy: the error model is estimated: proportional scatter as relative, constant as absolute") {
  std::mt19937 rng(11);
  // Rows scattered about their expectation y (the prediction, value + e): sd^2 = a^2 + (c y)^2.
  auto residuals = [&](double absolute, double relative, std::vector<Observation>& obs) {
    std::vector<double> e;
    obs.clear();
    for (int k = 0; k < 400; ++k) {
      const double y = 10 + 190.0 * k / 399;  // a tenfold range, as intact and rock-mass rows
      const double sd = std::sqrt(absolute * absolute + relative * relative * y * y);
      e.push_back(std::normal_distribution<double>(0, sd)(rng));
      Observation o;
      o.group = "g";
      o.value = y - e.back();
      o.x = k;
      obs.push_back(o);
    }
    return e;
  };
  std::vector<Observation> obs;
  auto e = residuals(0, 0.05, obs);
  auto m = fit_error_model(obs, e, 0);
  CHECK(m.estimated);
  CHECK(m.n_estimated == 400);
  CHECK(m.relative == approx(0.05).epsilon(0.1));
  CHECK(m.sigma_abs < 0.5);
  CHECK(obs.back().sigma == approx(0.05 * 200).epsilon(0.1));
  e = residuals(2.0, 0, obs);
  m = fit_error_model(obs, e, 0);
  CHECK(m.sigma_abs == approx(2.0).epsilon(0.1));
  CHECK(m.relative < 0.005);
  // The relative part scales with a row's expectation, not with its data: of two rows expected at
  // the same value, the one measured 30 % above it gets the same sigma, not a 30 % larger one.
  e = residuals(0, 0.05, obs);
  const double y100 = obs[100].value + e[100];
  obs[100].value = y100, e[100] = 0;
  obs[101].value = 1.3 * y100, e[101] = y100 - obs[101].value;
  m = fit_error_model(obs, e, 0);
  CHECK(obs[101].sigma == approx(obs[100].sigma));
  CHECK(obs[100].sigma == approx(std::hypot(m.sigma_abs, m.relative * y100)));
  // A given sigma is kept.
  e = residuals(0, 0.05, obs);
  obs[0].sigma = 7, obs[0].sigma_given = true;
  fit_error_model(obs, e, 0);
  CHECK(obs[0].sigma == 7.0);
  // With a robust loss the scale is that loss's M-estimate: the same on normal scatter, and four
  // rows 20 sd off (1 %) inflate it far less than the normal-likelihood one.
  obs[0].sigma_given = false;
  e = residuals(0, 0.05, obs);
  CHECK(fit_error_model(obs, e, 0, Loss::huber, 2.0).relative == approx(0.05).epsilon(0.1));
  CHECK(fit_error_model(obs, e, 0, Loss::cauchy, 2.0).relative == approx(0.05).epsilon(0.1));
  for (int k : {50, 150, 250, 350}) {  // measured 20 sd above their expectation
    const double y = obs[k].value + e[k];
    e[k] = -20 * 0.05 * y, obs[k].value = y - e[k];
  }
  const double normal = fit_error_model(obs, e, 0).relative;
  const double huber = fit_error_model(obs, e, 0, Loss::huber, 2.0).relative;
  MESSAGE("relative scatter with four rows 20 sd off: normal ", normal, ", Huber ", huber);
  CHECK(normal > 2 * 0.05);
  CHECK(huber < 0.6 * normal);  // a Huber scale is bounded, not immune (its rho grows linearly)
  CHECK(huber == approx(0.05).epsilon(0.3));
}

TEST_CASE("discrepancy: with the error model estimated (no sigma given), noise gets no effect and a bend is named") {
  const Toy toy;
  int false_alarms = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    auto obs = data(0, 0, 5, seed);
    for (auto& o : obs) o.sigma_given = false, o.sigma = 1.0;  // a wrong start: the model must find 0.1
    const auto d = diagnose(toy, obs);
    false_alarms += !d.added.empty();
    CHECK(d.error_model.estimated);
  }
  CHECK(false_alarms <= 2);
  auto obs = data(0.05, 0, 5, 1);
  for (auto& o : obs) o.sigma_given = false, o.sigma = 1.0;
  const auto d = diagnose(toy, obs);
  REQUIRE_FALSE(d.added.empty());
  CHECK(d.added.front() == "bend");
  CHECK(d.rounds.front().ranking.front().F > 0);
  CHECK(d.error_model.sigma_abs == approx(0.1).epsilon(0.35));
}

TEST_CASE("discrepancy: fit_null is the first round's null fit of diagnose to the bit, with sigmas given or estimated") {
  const Toy toy;
  auto obs = data(0.05, 0, 5, 4);
  auto estimated = obs;
  for (auto& o : estimated) o.sigma_given = false, o.sigma = 1.0;
  for (const auto* rows : {&obs, &estimated}) {
    const auto null = fit_null(toy, *rows);
    const auto d = diagnose(toy, *rows);
    REQUIRE_FALSE(d.rounds.empty());
    CHECK(null.values == d.rounds.front().null_fit.values);
    CHECK(null.residuals == d.rounds.front().null_fit.residuals);
    CHECK(null.values[2] == 0);  // every effect absent
    CHECK(null.values[1] > 1.5);  // the base refitted (given b = 1; the data's slope is 2 and more)
  }
  obs[3].sigma = 0;
  CHECK_THROWS_AS(fit_null(toy, obs), gbmlab::InputError);
}

TEST_CASE("discrepancy: a bad row that hides an effect is set aside and the effect named, one that changes nothing is kept") {
  const Toy toy;
  auto lab_file = [](double c, unsigned seed, bool bad_row) {
    auto obs = data(c, 0, 5, seed);
    for (auto& o : obs) o.sigma_given = false, o.sigma = 1.0;
    if (bad_row) obs[7].value += (seed % 2 ? 8 : -8) * 0.1;  // one specimen 8 sd off
    return obs;
  };
  DiagnoseDef without_step7;
  without_step7.outlier_alpha = 0;
  int named_without = 0, named_with = 0, planted_set_aside = 0, clean_set_aside = 0, clean_alarms = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const auto obs = lab_file(0.01, seed, true);
    const auto off = diagnose(toy, obs, without_step7);
    const auto on = diagnose(toy, obs);
    named_without += !off.added.empty() && off.added.front() == "bend";
    named_with += !on.added.empty() && on.added.front() == "bend";
    for (const auto& f : on.flagged) planted_set_aside += f.set_aside && f.index == 7;
    CHECK(on.final_responses.size() == obs.size());  // every row predicted, the set-aside one too
    const auto clean = diagnose(toy, lab_file(0, seed, false));
    clean_alarms += !clean.added.empty();
    for (const auto& f : clean.flagged) clean_set_aside += f.set_aside;
  }
  // Measured: named 2 of 20 without step 7, 13 with it, the bad row set aside 14 times; clean
  // files: nothing set aside, no effect named.
  CHECK(named_with >= named_without + 8);
  CHECK(planted_set_aside >= 10);
  CHECK(clean_set_aside <= 1);
  CHECK(clean_alarms <= 2);
  // A strong bend is named with or without the bad row: the row is flagged, and kept.
  const auto strong = diagnose(toy, lab_file(0.05, 1, true));
  REQUIRE_FALSE(strong.added.empty());
  CHECK(strong.added.front() == "bend");
  REQUIRE(strong.flagged.size() == 1);
  CHECK(strong.flagged.front().index == 7);
  CHECK_FALSE(strong.flagged.front().set_aside);
  CHECK(std::abs(strong.flagged.front().statistic) > 5);  // 8 sd, less what the refit without it absorbs
  CHECK(strong.outlier_alpha == DiagnoseDef{}.outlier_alpha);  // the level the report states
  CHECK(diagnose(toy, lab_file(0.05, 1, true), without_step7).flagged.empty());
}

TEST_CASE("discrepancy: rows sharing an error are decorrelated, their chi-square the generalised one, and a shift that the "
          "shared error explains is not named") {
  // Two rows, sigmas 1 and 2, a shared source of sd 0.6 and 1.2: correlation 0.72 / 2 = 0.36, so
  // for normalised residuals (1, 1) r' R^-1 r = (2 - 2 0.36) / (1 - 0.36^2).
  std::vector<Observation> two(2);
  two[0].sigma = 1, two[1].sigma = 2;
  for (auto& o : two) o.sigma_given = true;
  two[0].shared = {{"packing", 0.6}}, two[1].shared = {{"packing", 1.2}};
  std::vector<double> r{1, 1};
  decorrelate(two, r);
  CHECK(r[0] * r[0] + r[1] * r[1] == approx(1.28 / (1 - 0.36 * 0.36)));
  // No shared source: untouched, bit for bit.
  std::vector<Observation> plain(2, two[0]);
  for (auto& o : plain) o.shared.clear();
  std::vector<double> same{0.3, -0.7};
  decorrelate(plain, same);
  CHECK(same == std::vector<double>{0.3, -0.7});
  // A shared part larger than the row's sigma, or a shared row with no given sigma.
  auto bad = two;
  bad[0].shared = {{"packing", 1.5}};
  CHECK_THROWS_WITH_AS(decorrelate(bad, r), doctest::Contains("exceed its sigma"), gbmlab::InputError);
  bad = two;
  bad[1].sigma_given = false;
  CHECK_THROWS_WITH_AS(decorrelate(bad, r), doctest::Contains("must be given"), gbmlab::InputError);

  // y = 2 x (held) with a candidate offset; the data are the base shifted by 1.5 sigma in every row.
  // With independent rows the offset is named (chi-square drop 11 x 1.5^2); when the rows share an
  // error of sd 0.9 sigma (one draw behind every row, as a model's packings) the shift is that
  // draw's size: its generalised chi-square 1.5^2 n / (0.19 + 0.81 n) = 2.72, p 0.1, not named.
  class Shift : public DiscrepancyModel {
  public:
    std::string name() const override { return "shift"; }
    std::vector<Parameter> base_parameters() const override { return {{"b", 2.0, 0, 4, true}}; }
    std::vector<Effect> effects() const override { return {{"offset", "a common shift", {{"c", 0.0, -5, 5, {0.5}}}}}; }
    bool predict(std::span<const Observation> obs, std::span<const double> p, std::span<double> out) const override {
      for (std::size_t k = 0; k < obs.size(); ++k) out[k] = p[0] * obs[k].x + p[1];
      return true;
    }
  };
  std::vector<Observation> shifted;
  for (int k = 0; k <= 10; ++k) {
    Observation o;
    o.group = "all", o.x = 1 + k, o.value = 2 * (1 + k) + 1.5, o.sigma = 1, o.sigma_given = true;
    o.label = "x=" + std::to_string(k);
    shifted.push_back(o);
  }
  const Shift model;
  const auto independent = diagnose(model, shifted);
  CHECK(independent.added == std::vector<std::string>{"offset"});
  for (auto& o : shifted) o.shared = {{"one draw", 0.9}};
  const auto shared = diagnose(model, shifted);
  CHECK(shared.added.empty());
  REQUIRE(shared.rounds.front().ranking.size() == 1);
  const auto& s = shared.rounds.front().ranking.front();
  CHECK(s.p_value > 0.05);
  CHECK(s.delta_chi2 == approx(1.5 * 1.5 * 11 / (0.19 + 0.81 * 11)).epsilon(1e-4));
  CHECK(independent.rounds.front().ranking.front().delta_chi2 == approx(1.5 * 1.5 * 11).epsilon(1e-4));
  CHECK(s.fit.value("offset.c") == approx(1.5).epsilon(1e-4));  // the same shift, judged by other noise
  // The per-row z stay each row's own (prediction - value) / sigma.
  CHECK(shared.base_z.front() == approx(-1.5));
  REQUIRE(!shared.rounds.front().where.groups.empty());
  CHECK(shared.rounds.front().where.groups.front().mean_z == approx(-1.5));
}
