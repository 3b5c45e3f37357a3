#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include <algorithm>
#include <cmath>

#include "rockmass/patton.hpp"

using namespace gbmlab::rockmass;

namespace {
double tan_deg(double d) { return std::tan(d * M_PI / 180); }
}  // namespace

TEST_CASE("patton: branches meet at the critical normal stress") {
  const Patton p{35, 40, 12, 0};
  const double sc = critical_sigma_n_MPa(p);
  CHECK(sc == approx(12 / (tan_deg(75) - tan_deg(35))));
  CHECK(sc * tan_deg(75) == approx(12 + sc * tan_deg(35)));
  CHECK(tau_MPa(p, 0.5 * sc) == approx(0.5 * sc * tan_deg(75)));  // asperities overridden
  CHECK(tau_MPa(p, 2 * sc) == approx(12 + 2 * sc * tan_deg(35)));  // asperities sheared
  CHECK(tau_MPa(p, 0) == 0.0);
}

TEST_CASE("patton: the sigma1-sigma3 form is the largest Mohr circle under the bilinear envelope") {
  const Patton p{30, 35, 15, 2};
  for (double s3 : {0.0, 1.0, 3.0, 8.0, 20.0, 40.0}) {
    const double s1 = sigma1_MPa(p, s3);
    const double centre = 0.5 * (s1 + s3), radius = 0.5 * (s1 - s3);
    double worst = -1e9;  // max of (circle - envelope): 0 when the circle touches without crossing
    for (int k = 0; k <= 20000; ++k) {
      const double sn = s3 + (s1 - s3) * k / 20000.0;
      const double circle = std::sqrt(std::max(0.0, radius * radius - (sn - centre) * (sn - centre)));
      worst = std::max(worst, circle - tau_MPa(p, sn));
    }
    CAPTURE(s3);
    CHECK(std::abs(worst) < 1e-3 * radius);
  }
}

TEST_CASE("patton: round trip through the two-branch Mohr-Coulomb envelope") {
  const Patton p{30, 35, 15, 2};
  const auto env = bilinear_from_patton(p);
  CHECK(env.breaks_sigma3_MPa[0] == approx(transition_sigma3_MPa(p)));
  for (double s3 : {0.0, 0.5 * transition_sigma3_MPa(p), 2 * transition_sigma3_MPa(p)})
    CHECK(sigma1_MPa(env, s3) == approx(sigma1_MPa(p, s3)).epsilon(1e-12));
  const auto back = patton_from_bilinear(env);
  CHECK(back.phi_r_deg == approx(30));
  CHECK(back.i_deg == approx(35));
  CHECK(back.c_a_MPa == approx(15));
  CHECK(back.c_0_MPa == approx(2));
}
