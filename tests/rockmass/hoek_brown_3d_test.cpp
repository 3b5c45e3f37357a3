// The 3D criterion (Zhang & Zhu 2007) and true-triaxial lab data.
#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "common/error.hpp"
#include "rockmass/hb_gsi_model.hpp"
#include "rockmass/hoek_brown_3d.hpp"

using namespace gbmlab::rockmass;

TEST_CASE("Zhang-Zhu: Hoek-Brown itself under conventional triaxial stress, stronger with sigma2") {
  for (const auto& hb : {intact_rock(100, 10), HoekBrown{80, 2.0, 0.05, 0.52}})
    for (double s3 : {0.0, 5.0, 20.0, 60.0})
      CHECK(sigma1_zhang_zhu_MPa(hb, s3, s3) == approx(sigma1_MPa(hb, s3)).epsilon(1e-9));
  // By hand, sigma_ci 100, m 10, s 1, a 0.5, sigma3 0, sigma2 50: sigma1 = 155.909 MPa, where
  // 3 tau_oct/sqrt 2 = 137.885: 137.885^2/100 + 5 x 137.885 - 5 x 155.909 = 190.12 + 689.42 - 779.55 = 100.
  const auto hb = intact_rock(100, 10);
  CHECK(sigma1_zhang_zhu_MPa(hb, 50, 0) == approx(155.909).epsilon(1e-5));
  CHECK(zhang_zhu_excess_MPa(hb, 155.90911677504312, 50, 0) == doctest::Approx(0).scale(100));
  CHECK(sigma1_zhang_zhu_MPa(hb, 50, 0) > sigma1_zhang_zhu_MPa(hb, 25, 0));
}

TEST_CASE("lab data: true-triaxial rows are kept apart, sigma2 outside [sigma3, sigma1] and one sigma2 level are errors") {
  const auto d = parse_lab_csv("sigma3_MPa,sigma1_MPa,sigma2_MPa\n0,100,0\n10,180,10\n10,200,40\n10,210,80\n", "t.csv");
  CHECK(d.points.size() == 2);
  REQUIRE(d.true_triaxial.size() == 2);
  CHECK(*d.true_triaxial[1].sigma2_MPa == 80.0);
  auto error = [](const std::string& text) {
    try {
      parse_lab_csv(text, "t.csv");
    } catch (const gbmlab::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(error("sigma3_MPa,sigma1_MPa,sigma2_MPa\n10,180,5\n").find("t.csv:2: sigma2_MPa: sigma2 (5) below sigma3") == 0);
  CHECK(error("sigma3_MPa,sigma1_MPa,sigma2_MPa\n10,180,190\n").find("t.csv:2: sigma2_MPa: sigma2 (190) above sigma1") == 0);
  CHECK(error("sigma3_MPa,sigma1_MPa,sigma1_sd_MPa\n10,180,-2\n").find("t.csv:2: sigma1_sd_MPa") == 0);
  const auto intact = parse_lab_csv("sigma3_MPa,sigma1_MPa\n0,100\n5,140\n10,170\n20,215\n30,255\n", "i.csv");
  const auto one_level =
      parse_lab_csv("sigma3_MPa,sigma1_MPa,sigma2_MPa\n0,110,20\n5,150,25\n10,180,30\n20,230,40\n30,270,50\n", "m.csv");
  CHECK_THROWS_WITH_AS(diagnose_hb_gsi(intact, one_level), doctest::Contains("m.csv:2: sigma2_MPa: every true-triaxial row"),
                       gbmlab::InputError);
}

namespace {
// The Zigong sandstone file split as the check asks: its conventional and its true-triaxial rows.
std::pair<LabData, LabData> zigong() {
  std::ifstream in(GBMLAB_SOURCE_DIR "/data/lab/zigong_sandstone.csv");
  std::string line, conventional = "sigma3_MPa,sigma1_MPa,sigma2_MPa\n", polyaxial = conventional;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 's') continue;
    (line.back() == '1' ? conventional : polyaxial) += line.substr(0, line.rfind(',')) + "\n";
  }
  return {parse_lab_csv(conventional, "zigong conventional"), parse_lab_csv(polyaxial, "zigong true triaxial")};
}
}  // namespace

TEST_CASE("Zigong sandstone: the conventional rows in two halves name nothing, the true-triaxial rows name intermediate_stress") {
  const auto [conventional, polyaxial] = zigong();
  REQUIRE(conventional.points.size() == 21);
  REQUIRE(polyaxial.true_triaxial.size() + polyaxial.points.size() == 20);
  LabData a, b;
  for (std::size_t k = 0; k < conventional.points.size(); ++k) (k % 2 ? b : a).points.push_back(conventional.points[k]);
  a.file = "half A", b.file = "half B";
  CHECK(diagnose_hb_gsi(a, b).diagnosis.added.empty());
  CHECK(diagnose_hb_gsi(b, a).diagnosis.added.empty());
  const auto d = diagnose_hb_gsi(conventional, polyaxial);
  const auto& first = d.diagnosis.rounds.front().ranking;
  const auto sigma2 = std::find_if(first.begin(), first.end(), [](const auto& s) { return s.effect == "intermediate_stress"; });
  REQUIRE(sigma2 != first.end());
  CHECK(sigma2->p_value < 0.05 / static_cast<double>(first.size()));  // significant against the base alone
  CHECK(sigma2->fit.value("intermediate_stress.weight") > 0);
  CHECK(d.diagnosis.base_where.has_x2);
  CHECK(d.diagnosis.base_where.trend2_slope < 0);  // the base under-predicts more as sigma2 - sigma3 grows
  REQUIRE_FALSE(d.diagnosis.added.empty());
  CHECK(d.diagnosis.added.front() == "intermediate_stress");
  const double w = d.diagnosis.final_fit.value("intermediate_stress.weight");
  CHECK(w > 2 * d.diagnosis.final_fit.error("intermediate_stress.weight"));
  CHECK(d.gap_after_MPa < 0.5 * d.gap_before_MPa);
}

TEST_CASE("Zhang-Zhu: a triaxial extension row (sigma2 = sigma1) is predicted by the extension strength") {
  const auto hb = intact_rock(100, 10);
  const double s = sigma1_extension_zhang_zhu_MPa(hb, 0);
  CHECK(zhang_zhu_excess_MPa(hb, s, s, 0) == doctest::Approx(0).scale(100));
  CHECK(sigma1_zhang_zhu_row_MPa(hb, 150, 150, 0) == approx(s));
  CHECK(sigma1_zhang_zhu_row_MPa(hb, 150, 50, 0) == approx(155.909).epsilon(1e-5));
}
