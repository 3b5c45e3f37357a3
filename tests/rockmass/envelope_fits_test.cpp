#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include <cmath>
#include <random>

#include "common/error.hpp"
#include "fitting/roots.hpp"
#include "rockmass/envelope_fits.hpp"

using namespace gbmlab::rockmass;

namespace {

std::vector<TriaxialPoint> on_envelope(const HoekBrown& hb, std::vector<double> sigma3, double noise = 0,
                                       unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> e(0, noise > 0 ? noise : 1);
  std::vector<TriaxialPoint> pts;
  for (double s3 : sigma3)
    pts.push_back({s3 == 0 ? TestKind::ucs : TestKind::triaxial, s3, sigma1_MPa(hb, s3) + (noise > 0 ? e(rng) : 0.0)});
  return pts;
}

const std::vector<double> kSigma3{0, 2, 5, 10, 15, 20, 30, 40};

}  // namespace

TEST_CASE("envelope fits: the intact fit recovers sigma_ci and m_i, tension rows included") {
  const auto hb = intact_rock(74, 6.6);
  auto pts = on_envelope(hb, kSigma3);
  // The envelope's own uniaxial tension point: sigma1 = 0 at sigma3 = sigma_ci (m - sqrt(m^2 + 4))/2.
  pts.push_back({TestKind::tension, 74 * (6.6 - std::sqrt(6.6 * 6.6 + 4)) / 2, 0});
  const auto fit = fit_intact(pts);
  REQUIRE(fit.converged);
  CHECK(fit.value("sigma_ci_MPa") == approx(74).epsilon(1e-7));
  CHECK(fit.value("m_i") == approx(6.6).epsilon(1e-7));
  CHECK(fit.rms < 1e-6);
}

TEST_CASE("envelope fits: noisy intact data, parameters within their standard errors (seeded)") {
  const auto hb = intact_rock(120, 15);
  // 8 points, 2 parameters: the 95 % interval is +- t(0.975, 6 dof) = 2.447 standard errors.
  const double t = 2.447;
  int covered_ci = 0, covered_mi = 0;
  const int n_seeds = 40;
  for (int seed = 1; seed <= n_seeds; ++seed) {
    const auto fit = fit_intact(on_envelope(hb, kSigma3, 3.0, static_cast<unsigned>(seed)));
    REQUIRE(fit.converged);
    covered_ci += std::abs(fit.value("sigma_ci_MPa") - 120) < t * fit.error("sigma_ci_MPa");
    covered_mi += std::abs(fit.value("m_i") - 15) < t * fit.error("m_i");
  }
  CHECK(covered_ci >= 0.85 * n_seeds);
  CHECK(covered_mi >= 0.85 * n_seeds);
}

TEST_CASE("envelope fits: a robust loss keeps one bad specimen from dragging the intact fit") {
  auto pts = on_envelope(intact_rock(120, 15), kSigma3, 1.0, 4);
  pts[3].sigma1_MPa -= 60;  // a flawed specimen at sigma3 = 10
  const auto plain = fit_intact(pts);
  const auto huber = fit_intact(pts, {.loss = gbmlab::fitting::Loss::huber, .loss_scale = 2.0});
  REQUIRE(huber.converged);
  CHECK(std::abs(huber.value("sigma_ci_MPa") - 120) < 0.4 * std::abs(plain.value("sigma_ci_MPa") - 120));
  CHECK(std::abs(huber.value("m_i") - 15) < 1.0);
}

TEST_CASE("envelope fits: GSI, m_b-s, s and Mohr-Coulomb fits recover what generated the data") {
  const GsiDef def{62, 9, 0.2};
  const auto hb = hoek_brown_from_gsi(80, def);
  const auto pts = on_envelope(hb, kSigma3);
  const auto gsi = fit_gsi(pts, 80, def);
  REQUIRE(gsi.converged);
  CHECK(gsi.value("gsi") == approx(62).epsilon(1e-7));

  const auto mbs = fit_m_b_s(pts, 80, hb.a);
  REQUIRE(mbs.converged);
  CHECK(mbs.value("m_b") == approx(hb.m_b).epsilon(1e-6));
  CHECK(mbs.value("s") == approx(hb.s).epsilon(1e-5));

  const auto s = fit_s(pts, HoekBrown{80, hb.m_b, 0.5, hb.a});
  REQUIRE(s.converged);
  CHECK(s.value("s") == approx(hb.s).epsilon(1e-6));

  const MohrCoulomb mc{4, 38};
  std::vector<TriaxialPoint> line;
  for (double s3 : kSigma3) line.push_back({TestKind::triaxial, s3, sigma1_MPa(mc, s3)});
  const auto mcfit = fit_mohr_coulomb(line);
  REQUIRE(mcfit.converged);
  CHECK(mcfit.value("c_MPa") == approx(4).epsilon(1e-7));
  CHECK(mcfit.value("phi_deg") == approx(38).epsilon(1e-7));
}

TEST_CASE("envelope fits: a bilinear envelope with its break between data points is recovered") {
  const PiecewiseMohrCoulomb truth{10, {60, 30}, {4.3}};
  std::vector<TriaxialPoint> pts;
  for (double s3 : {0.0, 1.0, 2.0, 3.0, 5.0, 8.0, 12.0, 16.0, 20.0}) pts.push_back({TestKind::triaxial, s3, sigma1_MPa(truth, s3)});
  const auto fit = fit_piecewise_mohr_coulomb(pts, 2);
  REQUIRE(fit.fit.converged);
  CHECK(fit.envelope.ucs_MPa == approx(10).epsilon(1e-6));
  CHECK(fit.envelope.phi_deg[0] == approx(60).epsilon(1e-6));
  CHECK(fit.envelope.phi_deg[1] == approx(30).epsilon(1e-6));
  CHECK(fit.envelope.breaks_sigma3_MPa[0] == approx(4.3).epsilon(1e-6));
}

TEST_CASE("envelope fits: noisy bilinear data, the breakpoint within its standard error (seeded)") {
  const PiecewiseMohrCoulomb truth{20, {65, 30}, {3.0}};
  int covered = 0;
  const int n_seeds = 30;
  for (int seed = 1; seed <= n_seeds; ++seed) {
    std::mt19937 rng(static_cast<unsigned>(seed));
    std::normal_distribution<double> e(0, 1.5);
    std::vector<TriaxialPoint> pts;
    for (double s3 : {0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 4.0, 6.0, 9.0, 12.0, 16.0, 20.0, 25.0})
      pts.push_back({TestKind::triaxial, s3, sigma1_MPa(truth, s3) + e(rng)});
    const auto fit = fit_piecewise_mohr_coulomb(pts, 2);
    REQUIRE(fit.fit.converged);
    covered += std::abs(fit.fit.value("break_1_sigma3_MPa") - 3.0) < 1.96 * fit.fit.error("break_1_sigma3_MPa");
  }
  CHECK(covered >= 0.75 * n_seeds);
}

TEST_CASE("envelope fits: the paper's three friction ranges come back from the granulated marble data") {
  const auto data = read_lab_csv(GBMLAB_SOURCE_DIR "/data/lab/wombeyan_granulated.csv");
  std::vector<TriaxialPoint> pts;
  for (const auto& p : data.points)
    if (p.sigma3_MPa >= 0) pts.push_back(p);
  const auto fit = fit_piecewise_mohr_coulomb(pts, 3);
  REQUIRE(fit.fit.converged);
  CHECK(fit.envelope.phi_deg[0] == approx(65).epsilon(0.005));
  CHECK(fit.envelope.phi_deg[1] == approx(40).epsilon(0.005));
  CHECK(fit.envelope.phi_deg[2] == approx(20).epsilon(0.01));
  CHECK(fit.envelope.breaks_sigma3_MPa[0] == approx(2).epsilon(0.01));
  CHECK(fit.envelope.breaks_sigma3_MPa[1] == approx(15).epsilon(0.01));
}

TEST_CASE("envelope fits: too few points is bad input, non-convergence is reported") {
  const auto pts = on_envelope(intact_rock(74, 6.6), {0, 10});
  CHECK_THROWS_WITH_AS(fit_intact(pts, {}, "few.csv"),
                       "few.csv: rows: the intact Hoek-Brown fit has 2 parameters and needs at least 3 points, got 2",
                       gbmlab::InputError);
  CHECK_THROWS_AS(fit_piecewise_mohr_coulomb(on_envelope(intact_rock(74, 6.6), {0, 1, 2, 3, 4}), 3),
                  gbmlab::InputError);
  const auto stopped = fit_intact(on_envelope(intact_rock(74, 6.6), kSigma3, 2.0), {.max_iterations = 1});
  CHECK_FALSE(stopped.converged);
  CHECK_FALSE(stopped.message.empty());
}
