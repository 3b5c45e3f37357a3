#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include <cmath>

#include "common/error.hpp"
#include "rockmass/gsi.hpp"
#include "rockmass/hoek_brown.hpp"

using namespace gbmlab::rockmass;

TEST_CASE("hoek-brown: GSI 100, D 0 is intact rock exactly") {
  const auto hb = hoek_brown_from_gsi(120, {100, 17, 0});
  CHECK(hb.m_b == 17.0);
  CHECK(hb.s == 1.0);
  CHECK(hb.a == 0.5);
  CHECK(ucs_MPa(hb) == 120.0);
}

TEST_CASE("hoek-brown: hand calculations") {
  // sigma_ci = 100, m_i = 25, sigma3 = 10: sigma1 = 10 + 100 sqrt(3.5) = 197.0828693...
  const auto intact = intact_rock(100, 25);
  CHECK(sigma1_MPa(intact, 10) == approx(197.08286933869707).epsilon(1e-12));
  CHECK(tensile_strength_MPa(intact) == approx(-4.0));
  // sigma_cm, a = 0.5, s = 1, m = 10: sigma_ci (10 + 4 - 1) 3.5^-0.5 / 7.5
  CHECK(global_strength_MPa(intact_rock(100, 10)) == approx(100 * 13 / (std::sqrt(3.5) * 7.5)).epsilon(1e-12));
  // D = 1: C_m = 14, C_s = 6; GSI 58: m_b = m_i e^-3, s = e^-7
  const auto disturbed = hoek_brown_from_gsi(50, {58, 10, 1});
  CHECK(disturbed.m_b == approx(10 * std::exp(-3.0)).epsilon(1e-14));
  CHECK(disturbed.s == approx(std::exp(-7.0)).epsilon(1e-14));
  // a at GSI 15: 1/2 + (e^-1 - e^-20/3)/6
  CHECK(a_from_gsi(15) == approx(0.5 + (std::exp(-1.0) - std::exp(-20.0 / 3.0)) / 6).epsilon(1e-15));
  // Hoek & Diederichs 2006: GSI 75, D 0 is the midpoint of the simplified sigmoid, 50 GPa.
  CHECK(E_rm_simplified_GPa(75, 0) == approx(50.0));
  CHECK(E_rm_generalized_GPa(40, 60, 0) == approx(40 * 0.52));
}

TEST_CASE("hoek-brown: C_m and C_s overrides replace the defaults") {
  GsiDef def{75, 6.6, 0, 20.0, 80.0};
  const auto hb = hoek_brown_from_gsi(74, def);
  CHECK(hb.m_b == approx(6.6 * std::exp(-25.0 / 20)));
  CHECK(hb.s == approx(std::exp(-25.0 / 80)));
  CHECK(C_s_of({75, 6.6, 0.5}) == 7.5);
  CHECK(C_m_of({75, 6.6, 0.5}) == 21.0);
}

TEST_CASE("hoek-brown: the slope is the derivative, the envelope closes at the tensile strength") {
  const auto hb = hoek_brown_from_gsi(80, {45, 12, 0.2});
  for (double s3 : {0.0, 1.0, 7.5, 30.0}) {
    const double h = 1e-5;
    const double numeric = (sigma1_MPa(hb, s3 + h) - sigma1_MPa(hb, s3 - h)) / (2 * h);
    CHECK(slope_dsigma1_dsigma3(hb, s3) == approx(numeric).epsilon(1e-7));
  }
  const double st = tensile_strength_MPa(hb);
  CHECK(sigma1_MPa(hb, st) == approx(st));
  CHECK(sigma1_MPa(hb, st - 1) == st - 1);
  CHECK(std::isinf(slope_dsigma1_dsigma3(hb, st - 1)));
}

TEST_CASE("hoek-brown: impossible parameters are rejected with the parameter's name") {
  CHECK_THROWS_WITH_AS(validate(GsiDef{101, 10, 0}), "gsi: must lie in [0, 100], got 101", gbmlab::InputError);
  CHECK_THROWS_AS(validate(GsiDef{50, 0, 0}), gbmlab::InputError);
  CHECK_THROWS_AS(validate(GsiDef{50, 10, 1.5}), gbmlab::InputError);
  CHECK_THROWS_AS(validate(GsiDef{50, 10, 0, -1.0}), gbmlab::InputError);
  CHECK_THROWS_AS(validate(GsiDef{std::nan(""), 10, 0}), gbmlab::InputError);
  CHECK_THROWS_WITH_AS(validate(HoekBrown{-74, 6.6, 1, 0.5}), "sigma_ci_MPa: must be positive, got -74",
                       gbmlab::InputError);
  CHECK_THROWS_AS(validate(HoekBrown{74, 6.6, 1, 1.5}), gbmlab::InputError);
  CHECK_NOTHROW(validate(HoekBrown{74, 6.6, 0.06, 0.5}));
}
