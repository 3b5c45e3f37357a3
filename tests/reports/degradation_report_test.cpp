#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include <filesystem>
#include <set>

#include "common/csv.hpp"
#include "reports/degradation_report.hpp"

using namespace gbmlab;

namespace {
const rockmass::DegradationAnalysis& marble() {
  static const auto a = rockmass::analyze_degradation(
      rockmass::read_lab_csv(GBMLAB_SOURCE_DIR "/data/lab/wombeyan_intact.csv"),
      rockmass::read_lab_csv(GBMLAB_SOURCE_DIR "/data/lab/wombeyan_granulated.csv"));
  return a;
}
}  // namespace

TEST_CASE("report: the per-point CSV reads back with units in its column names") {
  const auto table = CsvTable::parse(reports::points_csv(marble()), "points.csv");
  CHECK(table.rows().size() == marble().points.size());
  CHECK(table.find_column("sigma3_MPa").has_value());
  CHECK(table.find_column("sigma1_gsi_eq_MPa").has_value());
  const auto ucs_row = table.rows()[1];
  CHECK(table.text(ucs_row, table.column("test")) == "ucs");
  CHECK(table.number(ucs_row, table.column("sigma1_MPa")) == 20.0);
  // The tension row has no s_a: an empty cell, not "nan".
  CHECK(table.text(table.rows()[0], table.column("s_a_mb_held")).empty());
}

TEST_CASE("report: JSON holds null where a reading does not exist, and the paper's values beside ours") {
  const auto j = reports::to_json(marble());
  CHECK(j["usable"] == true);
  CHECK(j["points"][0]["s_a_mb_held"].is_null());
  CHECK(j["gsi_eq"]["gsi"].get<double>() == approx(76.5).epsilon(0.01));
  CHECK(j["paper"]["s_a"] == 0.717);
  CHECK(j.dump().find("NaN") == std::string::npos);
  CHECK(j["patton"]["phi_r_deg"].get<double>() > 0);
}

TEST_CASE("report: the file list matches what is written") {
  const auto dir = std::filesystem::temp_directory_path() / "gbmlab_tests" / "report_files";
  std::filesystem::remove_all(dir);
  OutputSet out(dir, false);
  reports::add_degradation_report(out, marble(), false);
  out.commit();
  std::set<std::string> written;
  for (const auto& e : std::filesystem::directory_iterator(dir)) written.insert(e.path().filename().string());
  const auto listed = reports::degradation_report_files(false);
  CHECK(written == std::set<std::string>(listed.begin(), listed.end()));
  const auto md = reports::summary_markdown(marble());
  CHECK(md.find("GSI_eq") != std::string::npos);
  CHECK(md.find("| apparent GSI (confined fit) |") != std::string::npos);
}
