// The Section-4 analysis on the shipped Wombeyan marble data, and its internal consistency.
#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include <cmath>

#include "common/error.hpp"
#include "rockmass/degradation.hpp"

using namespace gbmlab::rockmass;

namespace {
const DegradationAnalysis& marble() {
  static const auto analysis = analyze_degradation(read_lab_csv(GBMLAB_SOURCE_DIR "/data/lab/wombeyan_intact.csv"),
                                                   read_lab_csv(GBMLAB_SOURCE_DIR "/data/lab/wombeyan_granulated.csv"));
  return analysis;
}
}  // namespace

TEST_CASE("degradation: the marble reproduces the paper's reading") {
  const auto& a = marble();
  REQUIRE(a.usable());
  CHECK(a.intact.sigma_ci_MPa == approx(74).epsilon(0.01));
  CHECK(a.intact.m_b == approx(6.6).epsilon(0.02));
  CHECK(a.gsi_eq.gsi >= 75);
  CHECK(a.gsi_eq.gsi <= 77);
  const double gsi_app = a.confined.gsi_fit.value("gsi");
  CHECK(gsi_app >= 90);
  CHECK(gsi_app < 100);
  REQUIRE(a.confined.C_s_paper.has_value());
  CHECK(*a.confined.C_s_paper > 3 * 9);
  CHECK(a.confined.mean_ratio_to_intact == approx(0.9).epsilon(0.05));
  CHECK(a.patton.fit.envelope.phi_deg[0] == approx(65).epsilon(0.03));
  CHECK(a.trilinear.envelope.phi_deg[1] == approx(40).epsilon(0.01));
  CHECK(a.intact_tension_rows_set_aside == 1);
}

TEST_CASE("degradation: every per-point reading puts its envelope through the point") {
  const auto& a = marble();
  const double sci = a.intact.sigma_ci_MPa;
  int with_required = 0;
  for (const auto& r : a.points) {
    CAPTURE(r.point.sigma3_MPa);
    CHECK(r.ratio_to_intact == approx(r.point.sigma1_MPa / sigma1_MPa(a.intact, r.point.sigma3_MPa)));
    if (r.point.test == TestKind::ucs) CHECK(r.sigma1_gsi_eq_MPa == approx(r.point.sigma1_MPa).epsilon(1e-9));
    if (r.point.sigma3_MPa < 0) {
      CHECK_FALSE(r.s_a.has_value());
      continue;
    }
    HoekBrown held = a.gsi_eq.hb;
    held.s = r.s_a.value();
    CHECK(sigma1_MPa(held, r.point.sigma3_MPa) == approx(r.point.sigma1_MPa).epsilon(1e-9));
    if (r.C_s_required) {
      ++with_required;
      const auto env = hoek_brown_from_gsi(sci, {a.gsi_eq.gsi, a.intact.m_b, 0, std::nullopt, *r.C_s_required});
      CHECK(sigma1_MPa(env, r.point.sigma3_MPa) == approx(r.point.sigma1_MPa).epsilon(1e-9));
    } else {
      CHECK(*r.s_a >= 1.0);  // no finite C_s turns s below 1 into s >= 1
    }
    if (r.gsi_apparent) {
      const auto env = hoek_brown_from_gsi(sci, {*r.gsi_apparent, a.intact.m_b, 0});
      CHECK(sigma1_MPa(env, r.point.sigma3_MPa) == approx(r.point.sigma1_MPa).epsilon(1e-9));
    }
  }
  CHECK(with_required >= 3);
}

TEST_CASE("degradation: data that cannot support the analysis is refused with a reason") {
  const auto intact = read_lab_csv(GBMLAB_SOURCE_DIR "/data/lab/wombeyan_intact.csv");
  const auto no_ucs = parse_lab_csv("sigma3_MPa,sigma1_MPa\n5,70\n10,90\n20,120\n", "no_ucs.csv");
  CHECK_THROWS_WITH_AS(analyze_degradation(intact, no_ucs),
                       "no_ucs.csv: test: no ucs row: the equivalent GSI needs an unconfined strength",
                       gbmlab::InputError);
  const auto few = parse_lab_csv("sigma3_MPa,sigma1_MPa\n0,20\n1,40\n2,60\n3,65\n20,130\n", "few.csv");
  CHECK_THROWS_AS(analyze_degradation(intact, few), gbmlab::InputError);
  CHECK_THROWS_AS(analyze_degradation(intact, few, {.confined_ratio = -1}), gbmlab::InputError);
}
