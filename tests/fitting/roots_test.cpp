#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include <cmath>
#include <numbers>

#include "fitting/minimize.hpp"
#include "fitting/roots.hpp"

using namespace gbmlab::fitting;

TEST_CASE("roots: Brent finds bracketed roots to the requested tolerance") {
  const auto r = find_root([](double x) { return x * x - 2; }, 0, 3);
  REQUIRE(r.converged);
  CHECK(r.x == approx(std::sqrt(2.0)).epsilon(1e-12));
  const auto c = find_root([](double x) { return std::cos(x); }, 1, 2);
  CHECK(c.x == approx(std::numbers::pi / 2).epsilon(1e-12));
}

TEST_CASE("roots: a bracket without a sign change is reported, not guessed") {
  const auto r = find_root([](double x) { return x * x + 1; }, -1, 1);
  CHECK_FALSE(r.converged);
  CHECK(r.message.find("same sign") != std::string::npos);
  const auto n = find_root([](double) { return std::nan(""); }, 0, 1);
  CHECK_FALSE(n.converged);
}

TEST_CASE("minimize: scalar Brent after a scan, and the simplex on Rosenbrock") {
  const auto m = minimize_scalar([](double x) { return (x - 1.234) * (x - 1.234) + 2; }, -5, 5);
  REQUIRE(m.converged);
  CHECK(m.x[0] == approx(1.234).epsilon(1e-6));
  CHECK(m.f == approx(2.0));
  const auto edge = minimize_scalar([](double x) { return x; }, 0, 1);
  CHECK(edge.x[0] == 0.0);

  const auto r = minimize_simplex(
      [](std::span<const double> v) { return std::pow(1 - v[0], 2) + 100 * std::pow(v[1] - v[0] * v[0], 2); },
      {-1.2, 1.0}, {0.5, 0.5}, 1e-10, 20000);
  REQUIRE(r.converged);
  CHECK(r.x[0] == approx(1.0).epsilon(1e-4));
  CHECK(r.x[1] == approx(1.0).epsilon(1e-4));
}
