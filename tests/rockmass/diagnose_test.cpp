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

TEST_CASE("diagnose: trials of chosen hidden effects run those only, the same files as in the full run") {
  const auto all = run_hidden_effect_trials(3);
  const auto some = run_hidden_effect_trials(3, {}, {}, {"none", "curvature"});
  CHECK(some.trials.size() == 2);
  CHECK(some.trials.at("none") == 3);
  CHECK(some.outcomes.size() == 6);
  for (const auto& o : some.outcomes) {
    CAPTURE(o.truth);
    CHECK((o.truth == "none" || o.truth == "curvature"));
  }
  CHECK(some.confusion.at("curvature") == all.confusion.at("curvature"));
  const auto md = confusion_markdown(some);
  CHECK(md.find("\n| curvature |") != std::string::npos);  // the rows; the columns stay the catalogue
  CHECK(md.find("\n| interlock |") == std::string::npos);
  CHECK_THROWS_AS(run_hidden_effect_trials(1, {}, {}, {"no_such_effect"}), gbmlab::InputError);
}

TEST_CASE("diagnose: with its error model estimated, the workflow keeps the power of its own test") {
  // Effect sizes from nearly absent to large; the expected count is the sum of each trial's test
  // power at its noncentrality (an F test that knows the error model's shape). Judging the null
  // in its own error model kept 84 % of it on these trials, the candidate's error model 90 %.
  TrialVariant v;
  for (const auto& t : trial_variants())
    if (t.wide_effects) v = t;
  const auto s = run_hidden_effect_trials(20, {}, v);
  double expected = 0;
  int named = 0;
  for (const auto& o : s.outcomes) {
    if (o.truth == "none" || std::isnan(o.test_power)) continue;
    expected += o.test_power;
    named += o.named_right;
  }
  CAPTURE(expected);
  CHECK(expected > 50);  // enough trials with power for the count to mean something
  CHECK(named >= 0.87 * expected);
  CHECK(s.named_right.at("none") == s.trials.at("none"));
}

TEST_CASE("diagnose: an effect's size from its noise-free twin") {
  // The twin has the file's rows without their noise, each stating its sd.
  TrialVariant v;
  for (const auto& t : trial_variants())
    if (t.wide_effects) v = t;
  auto twin_variant = v;
  twin_variant.noise_free = true;
  const auto file = make_hidden_effect_case("tension_cutoff", 3, v), twin = make_hidden_effect_case("tension_cutoff", 3, twin_variant);
  REQUIRE(file.measured.points.size() == twin.measured.points.size());
  double moved = 0;
  for (std::size_t k = 0; k < twin.measured.points.size(); ++k) {
    if (file.measured.points[k].test != TestKind::tension)  // a tension row's strength is its sigma3
      CHECK(twin.measured.points[k].sigma3_MPa == file.measured.points[k].sigma3_MPa);
    CHECK(twin.measured.points[k].sd_MPa.has_value());
    CHECK_FALSE(file.measured.points[k].sd_MPa.has_value());
    moved += std::abs(twin.measured.points[k].sigma1_MPa - file.measured.points[k].sigma1_MPa);
  }
  CHECK(moved > 0);
  const auto o = run_hidden_effect_case(file, {}, &twin);
  CHECK(o.size_lrt > 0);
  CHECK(o.test_power > 0.01);
  CHECK(o.test_power <= 1);
  CHECK(std::isnan(run_hidden_effect_case(file).size_lrt));  // without its twin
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

TEST_CASE("diagnose: a row's sigma is its mean's error, sd / sqrt(n_specimens), as a suite's n_seeds gives it") {
  const auto intact = parse_lab_csv("test,sigma3_MPa,sigma1_MPa,sigma1_sd_MPa,n_seeds\nucs,0,70,4,4\ntriaxial,10,140,6,1\n", "i.csv");
  const auto measured = parse_lab_csv("test,sigma3_MPa,sigma1_MPa,sigma1_sd_MPa,n_specimens\nucs,0,20,3,9\ntriaxial,5,60,2,\n", "m.csv");
  const auto obs = gbmlab::rockmass::observations_from(intact, measured);
  REQUIRE(obs.size() == 4);
  CHECK(obs[0].sigma == 2.0);  // 4 / sqrt(4)
  CHECK(obs[1].sigma == 6.0);
  CHECK(obs[2].sigma == 1.0);  // 3 / sqrt(9)
  CHECK(obs[3].sigma == 2.0);
  for (const auto& o : obs) CHECK(o.sigma_given);
}
