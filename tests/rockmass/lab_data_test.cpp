#include <doctest/doctest.h>

#include <string>

#include "common/error.hpp"
#include "rockmass/lab_data.hpp"

using namespace gbmlab::rockmass;

namespace {
std::string error_of(const std::string& text) {
  try {
    parse_lab_csv(text, "lab.csv");
  } catch (const gbmlab::InputError& e) {
    return e.what();
  }
  return "";
}
const std::string kHeader = "test,sigma3_MPa,sigma1_MPa,E_GPa,basis\n";
}  // namespace

TEST_CASE("lab data: the shipped marble files read with their provenance") {
  const auto intact = read_lab_csv(GBMLAB_SOURCE_DIR "/data/lab/wombeyan_intact.csv");
  CHECK(intact.points.size() == 9);
  CHECK(intact.points[0].test == TestKind::tension);
  CHECK(intact.points[1].E_GPa.value() == 67.2);
  CHECK(intact.points[2].basis == "reconstructed");
  REQUIRE_FALSE(intact.provenance.empty());
  bool says_reconstructed = false;
  for (const auto& line : intact.provenance) says_reconstructed |= line.find("NOT measurements") != std::string::npos;
  CHECK(says_reconstructed);
  CHECK(mean_ucs_MPa(intact).value() == 73.5);
}

TEST_CASE("lab data: test kinds are inferred without a test column, true-triaxial rows are set aside") {
  const auto d = parse_lab_csv("sigma3_MPa,sigma1_MPa,sigma2_MPa\n-3,0,-3\n0,70,0\n10,120,10\n10,130,30\n", "x");
  REQUIRE(d.points.size() == 3);
  CHECK(d.points[0].test == TestKind::tension);
  CHECK(d.points[1].test == TestKind::ucs);
  CHECK(d.points[2].test == TestKind::triaxial);
  CHECK(d.true_triaxial_excluded == 1);
  const auto zigong = read_lab_csv(GBMLAB_SOURCE_DIR "/data/lab/zigong_sandstone.csv");
  CHECK(zigong.points.size() == 22);
  CHECK(zigong.true_triaxial_excluded == 19);
}

TEST_CASE("lab data: bad rows name file, line and column") {
  CHECK(error_of(kHeader + "triaxial,10,5,,x\n") ==
        "lab.csv:2: sigma1_MPa: sigma1_MPa must exceed sigma3_MPa at failure (compression positive)");
  CHECK(error_of(kHeader + "ucs,0,70,,\ntriaxial,-2,50,,\n").find("lab.csv:3: sigma3_MPa: negative confining stress") == 0);
  CHECK(error_of(kHeader + "tension,-3,1,,\n").find("lab.csv:2: sigma1_MPa:") == 0);
  CHECK(error_of(kHeader + "tension,2,0,,\n").find("lab.csv:2: sigma3_MPa:") == 0);
  CHECK(error_of(kHeader + "ucs,1,70,,\n").find("lab.csv:2: sigma3_MPa:") == 0);
  CHECK(error_of(kHeader + "shear,0,70,,\n").find("lab.csv:2: test: unknown test 'shear'") == 0);
  CHECK(error_of(kHeader + "ucs,0,NaN,,\n") == "lab.csv:2: sigma1_MPa: not a finite number: 'NaN'");
  CHECK(error_of(kHeader + "ucs,0,70,-1,\n").find("lab.csv:2: E_GPa:") == 0);
  CHECK(error_of("test,sigma1_MPa\nucs,70\n").find("lab.csv:1: sigma3_MPa: missing column") == 0);
  CHECK(error_of(kHeader).find("no usable rows") != std::string::npos);
}

TEST_CASE("lab data: a row that is the mean of n specimens has the mean's error, sd / sqrt(n)") {
  const auto d = parse_lab_csv("test,sigma3_MPa,sigma1_MPa,sigma1_sd_MPa,n_specimens\nucs,0,70,6,4\ntriaxial,10,120,3,\n"
                               "triaxial,20,150,,3\n",
                               "x");
  REQUIRE(d.points.size() == 3);
  CHECK(d.points[0].n_specimens == 4);
  CHECK(d.points[0].error_MPa().value() == 3.0);  // 6 / sqrt(4)
  CHECK(d.points[1].n_specimens == 1);             // no count: one specimen
  CHECK(d.points[1].error_MPa().value() == 3.0);
  CHECK_FALSE(d.points[2].error_MPa().has_value());  // a count without an sd gives no error
  // A gbmlab suite's file counts its seeds.
  const auto suite = parse_lab_csv("test,sigma3_MPa,sigma1_MPa,sigma1_sd_MPa,n_seeds\nucs,0,70,6,9\n", "triaxial.csv");
  CHECK(suite.points[0].error_MPa().value() == 2.0);
  CHECK(error_of("test,sigma3_MPa,sigma1_MPa,sigma1_sd_MPa,n_specimens\nucs,0,70,6,2.5\n") ==
        "lab.csv:2: n_specimens: a number of specimens is a whole number, at least 1");
  CHECK(error_of("test,sigma3_MPa,sigma1_MPa,sigma1_sd_MPa,n_specimens\nucs,0,70,6,0\n").find("lab.csv:2: n_specimens:") == 0);
}
