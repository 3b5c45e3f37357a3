// The discrepancy workflow on the Hoek-Brown/GSI model: the shipped marble and hidden effects.
#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include <cmath>

#include "common/error.hpp"
#include "rockmass/hidden_effects.hpp"

using namespace gbmlab::rockmass;

TEST_CASE("diagnose: the granulated marble needs interlock, and the confined gap shrinks by 70 %") {
  const auto r = diagnose_hb_gsi(read_lab_csv(GBMLAB_SOURCE_DIR "/data/lab/wombeyan_intact.csv"),
                                 read_lab_csv(GBMLAB_SOURCE_DIR "/data/lab/wombeyan_granulated.csv"));
  const auto& added = r.diagnosis.added;
  CHECK(std::find(added.begin(), added.end(), "interlock") != added.end());
  CHECK(r.confined_n >= 5);
  CHECK(r.confined_gap_after_MPa < 0.3 * r.confined_gap_before_MPa);
  CHECK(r.gsi_eq == approx(76.5).epsilon(0.01));
}

TEST_CASE("diagnose: uniaxial tensile strength of an envelope") {
  const auto hb = intact_rock(74, 6.6);  // closed form for a = 0.5, s = 1: sigma_ci (m - sqrt(m^2 + 4)) / 2
  CHECK(uniaxial_tensile_strength_MPa(hb) == approx(74 * (6.6 - std::sqrt(6.6 * 6.6 + 4)) / 2).epsilon(1e-9));
}

TEST_CASE("diagnose: hidden effects are named and recovered in at least 90 % of trials, none reports none") {
  const auto s = run_hidden_effect_trials(10);
  MESSAGE(confusion_markdown(s));
  for (const auto& label : s.labels) {
    CAPTURE(label);
    CHECK(s.named_right.at(label) >= 9);
    CHECK(s.recovered.at(label) >= 9);
  }
}

TEST_CASE("diagnose: data that cannot discriminate, or contradicts itself, is refused") {
  const auto intact = read_lab_csv(GBMLAB_SOURCE_DIR "/data/lab/wombeyan_intact.csv");
  const auto few = parse_lab_csv("test,sigma3_MPa,sigma1_MPa\nucs,0,20\ntriaxial,5,70\n", "few.csv");
  CHECK_THROWS_WITH_AS(diagnose_hb_gsi(intact, few), doctest::Contains("cannot discriminate"), gbmlab::InputError);
  const auto clash = parse_lab_csv(
      "test,sigma3_MPa,sigma1_MPa,sigma1_sd_MPa\nucs,0,20,1\ntriaxial,5,70,2\ntriaxial,5,95,2\ntriaxial,10,100,2\n"
      "triaxial,15,120,2\ntriaxial,20,130,2\n",
      "clash.csv");
  CHECK_THROWS_WITH_AS(diagnose_hb_gsi(intact, clash), doctest::Contains("clash.csv:4: sigma1_MPa: conflicts with line 3"),
                       gbmlab::InputError);
  const auto no_ucs = parse_lab_csv("sigma3_MPa,sigma1_MPa\n5,70\n10,90\n15,100\n20,120\n25,130\n", "no_ucs.csv");
  CHECK_THROWS_AS(diagnose_hb_gsi(intact, no_ucs), gbmlab::InputError);
}
