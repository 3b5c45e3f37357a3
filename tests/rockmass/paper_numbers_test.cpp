// The numbers Bahrani et al. print in Section 4 (sigma_ci = 74 MPa, m_i = 6.6).
#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include <cmath>

#include "rockmass/back_analysis.hpp"
#include "rockmass/gsi.hpp"

using namespace gbmlab::rockmass;

TEST_CASE("paper: GSI 75 gives s = 0.062 and a UCS ratio of about 0.25") {
  const auto hb = hoek_brown_from_gsi(74, {75, 6.6, 0});
  CHECK(hb.s == approx(0.062).epsilon(0.005));
  CHECK(ucs_MPa(hb) / 74 == approx(0.25).epsilon(0.01));
}

TEST_CASE("paper: a UCS of 25 % of sigma_ci back-analyses to GSI 75") {
  const auto back = equivalent_gsi(74, 0.25 * 74, {100, 6.6, 0});
  REQUIRE(back.converged);
  CHECK(back.gsi == approx(75.0).epsilon(0.003));
  CHECK(ucs_MPa(back.hb) == approx(0.25 * 74).epsilon(1e-10));
}

TEST_CASE("paper: s_a = 0.717 corresponds to GSI 97 (C_s = 9)") {
  CHECK(s_from_gsi(97, 9) == approx(0.717).epsilon(0.001));
  CHECK(100 + 9 * std::log(0.717) == approx(97.0).epsilon(0.001));
}

TEST_CASE("paper: with GSI held at 75, s_a = 0.717 needs C_s of about 75") {
  const auto C_s = required_C_s(75, 0.717);
  REQUIRE(C_s.has_value());
  CHECK(*C_s == approx(75.1).epsilon(0.005));
  CHECK(s_from_gsi(75, *C_s) == approx(0.717).epsilon(1e-12));
  CHECK_FALSE(required_C_s(75, 1.2).has_value());
  CHECK_FALSE(required_C_s(100, 0.5).has_value());
}

TEST_CASE("paper: the shipped intact points lie on sigma_ci = 74, m_i = 6.6") {
  const auto intact = intact_rock(74, 6.6);
  CHECK(sigma1_MPa(intact, 10) == approx(111.8).epsilon(0.001));
  CHECK(sigma1_MPa(intact, 35) == approx(185.2).epsilon(0.001));
}
