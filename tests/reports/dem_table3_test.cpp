#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include "common/csv.hpp"
#include "common/error.hpp"
#include "reports/dem_table3.hpp"

using namespace gbmlab;

namespace {
std::vector<reports::PublishedValue> paper() { return reports::read_published_table3(GBMLAB_SOURCE_DIR "/data/dem/paper_table3.csv"); }

reports::SimulatedMaterial intact_seeds() {
  reports::SimulatedMaterial m{"intact"};
  m.ucs_MPa = {60, 70, 80};
  m.E_GPa = {64, 64, 64};
  m.sigma_t_MPa = {3, 3.5, 4};
  m.aim = 0.2;
  return m;
}
}  // namespace

TEST_CASE("table 3: the shipped published table holds the paper's GBM column") {
  const auto p = paper();
  REQUIRE(p.size() == 8);
  CHECK(p[0].material == "intact");
  CHECK(p[0].property == "UCS_MPa");
  CHECK(p[0].paper_gbm == 68.4);
  CHECK(p[5].paper_gbm == 8.5);  // granulated E
}

TEST_CASE("table 3: mean, sample spread, ratio and the aim per property") {
  const auto rows = reports::table3_rows(paper(), {intact_seeds()});
  REQUIRE(rows.size() == 4);
  CHECK(rows[0].mean == approx(70.0));
  CHECK(rows[0].sd == approx(10.0));  // sample sd of 60, 70, 80
  CHECK(rows[0].ratio == approx(70.0 / 68.4));
  CHECK(rows[0].within_aim);
  CHECK(rows[2].mean == approx(3.5));
  // sigma_t/UCS is the mean of the per-seed ratios and carries no aim.
  CHECK(rows[3].mean == approx((3.0 / 60 + 3.5 / 70 + 4.0 / 80) / 3));
  CHECK(rows[3].aim == 0);
  auto weak = intact_seeds();
  weak.E_GPa = {40, 40, 40};  // 0.58 of the paper's 64 GPa: outside +-20 %
  const auto missed = reports::table3_rows(paper(), {weak});
  CHECK_FALSE(missed[1].within_aim);
  CHECK(reports::table3_markdown(missed).find("**missed**") != std::string::npos);
  const auto csv = CsvTable::parse(reports::table3_csv(missed), "table3.csv");
  CHECK(csv.text(csv.rows()[1], csv.column("within_aim")) == "no");
}

TEST_CASE("table 3: a material without tension tests cannot fill sigma_t") {
  auto m = intact_seeds();
  m.sigma_t_MPa.clear();
  CHECK_THROWS_AS(reports::table3_rows(paper(), {m}), InputError);
  auto unknown = intact_seeds();
  unknown.material = "basalt";
  CHECK_THROWS_AS(reports::table3_rows(paper(), {unknown}), InputError);
}
