#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include <cmath>

#include "common/error.hpp"
#include "rockmass/gsi.hpp"
#include "rockmass/mohr_coulomb.hpp"

using namespace gbmlab::rockmass;

TEST_CASE("mohr-coulomb: the two planes agree") {
  CHECK(passive_ratio(30) == approx(3.0).epsilon(1e-14));
  CHECK(phi_deg_from_passive_ratio(3) == approx(30.0).epsilon(1e-12));
  const MohrCoulomb mc{5, 40};
  // sigma_c = 2 c cos(phi)/(1 - sin(phi))
  CHECK(ucs_MPa(mc) == approx(2 * 5 * std::cos(40 * M_PI / 180) / (1 - std::sin(40 * M_PI / 180))));
  const auto back = mohr_coulomb_from_line(passive_ratio(40), ucs_MPa(mc));
  CHECK(back.c_MPa == approx(5.0).epsilon(1e-12));
  CHECK(back.phi_deg == approx(40.0).epsilon(1e-12));
}

TEST_CASE("mohr-coulomb: the instantaneous line is the tangent of the Hoek-Brown envelope") {
  const auto hb = hoek_brown_from_gsi(90, {60, 15, 0.3});
  for (double s3 : {0.0, 2.0, 10.0, 40.0}) {
    const auto inst = instantaneous_mohr_coulomb(hb, s3);
    const MohrCoulomb line{inst.c_MPa, inst.phi_deg};
    CHECK(sigma1_MPa(line, s3) == approx(sigma1_MPa(hb, s3)).epsilon(1e-10));
    CHECK(passive_ratio(inst.phi_deg) == approx(slope_dsigma1_dsigma3(hb, s3)).epsilon(1e-10));
    // the touching point lies on the tangent line and on the Mohr circle
    CHECK(inst.tau_MPa == approx(inst.c_MPa + inst.sigma_n_MPa * std::tan(inst.phi_deg * M_PI / 180)));
    const double centre = 0.5 * (sigma1_MPa(hb, s3) + s3), radius = 0.5 * (sigma1_MPa(hb, s3) - s3);
    CHECK(std::hypot(inst.sigma_n_MPa - centre, inst.tau_MPa) == approx(radius).epsilon(1e-10));
  }
  CHECK_THROWS_AS(instantaneous_mohr_coulomb(hb, tensile_strength_MPa(hb) - 0.1), gbmlab::InputError);
}

TEST_CASE("mohr-coulomb: the equivalent fit flattens with a wider range, sigma3_max relations by hand") {
  const auto hb = hoek_brown_from_gsi(74, {75, 6.6, 0});
  const auto narrow = equivalent_mohr_coulomb(hb, 5), wide = equivalent_mohr_coulomb(hb, 30);
  CHECK(narrow.phi_deg > wide.phi_deg);
  CHECK(narrow.c_MPa < wide.c_MPa);
  // 0.47 (sigma_cm/(gamma H))^-0.94 sigma_cm with sigma_cm = 20, gamma H = 0.027 * 1000 = 27
  CHECK(sigma3_max_tunnel_MPa(20, 0.027, 1000) == approx(20 * 0.47 * std::pow(20 / 27.0, -0.94)));
  CHECK(sigma3_max_slope_MPa(20, 0.027, 100) == approx(20 * 0.72 * std::pow(20 / 2.7, -0.91)));
}

TEST_CASE("mohr-coulomb: a piecewise envelope is continuous and its branches are plain lines") {
  const PiecewiseMohrCoulomb env{20, {65, 40, 20}, {2, 15}};
  for (double b : env.breaks_sigma3_MPa)
    CHECK(sigma1_MPa(env, b - 1e-9) == approx(sigma1_MPa(env, b + 1e-9)).epsilon(1e-9));
  CHECK(sigma1_MPa(env, 0) == 20.0);
  CHECK(sigma1_MPa(env, 1) == approx(sigma1_MPa(branch(env, 0), 1)));
  CHECK(sigma1_MPa(env, 8) == approx(sigma1_MPa(branch(env, 1), 8)));
  CHECK(sigma1_MPa(env, 30) == approx(sigma1_MPa(branch(env, 2), 30)));
  CHECK(branch(env, 2).phi_deg == approx(20.0));
}
