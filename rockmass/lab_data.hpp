#pragma once
// Peak-strength test results, as read from the lab CSV format every gbmlab command shares:
//
//   test,sigma3_MPa,sigma1_MPa,E_GPa,basis
//   tension,-3.4,0,,reported        <- direct tension: sigma3 = -sigma_t, sigma1 = 0
//   ucs,0,73.5,67.2,reported
//   triaxial,10,111.8,,reconstructed
//
// Only sigma3_MPa and sigma1_MPa are required. An optional `sigma1_sd_MPa` column gives each row's
// measurement standard deviation (of sigma1, or of sigma3 = -sigma_t for a tension row); a
// suite of simulated tests writes it. An optional `n_specimens` column (`n_seeds` in a suite's
// file) says a row is the mean of that many specimens and its sd their spread: the row's
// measurement error is then sd / sqrt(n) (TriaxialPoint::error_MPa). Without a `test` column the
// kind is inferred (sigma1 = 0 and sigma3 < 0: tension; sigma3 = 0: ucs; else triaxial). A `sigma2_MPa` column
// marks true-triaxial rows (sigma2 != sigma3, sigma3 <= sigma2 <= sigma1): they are kept apart
// (LabData::true_triaxial), since the conventional Hoek-Brown analyses ignore sigma2; the 3D
// criterion (hoek_brown_3d.hpp) and the diagnosis read them. Leading '#' lines are provenance.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gbmlab::rockmass {

enum class TestKind { tension, ucs, triaxial };
std::string_view test_name(TestKind kind);

struct TriaxialPoint {
  TestKind test = TestKind::triaxial;
  double sigma3_MPa = 0;  // confining stress; -tensile strength for a tension test
  double sigma1_MPa = 0;  // peak axial stress; 0 for a tension test
  std::optional<double> E_GPa;
  std::optional<double> sd_MPa;  // standard deviation of the measured value, when the file gives one
  unsigned n_specimens = 1;       // specimens the value is the mean of; sd_MPa is their spread
  // The measurement error of the value: sd_MPa / sqrt(n_specimens), the mean's; none without an sd.
  std::optional<double> error_MPa() const;
  std::optional<double> sigma2_MPa;  // intermediate principal stress of a true-triaxial row
  std::string basis;      // e.g. reported | reconstructed | simulated
  std::size_t line = 0;   // line in the source file (0 when not from a file)
};

struct LabData {
  std::string file;
  std::vector<std::string> provenance;  // the '#' header lines
  std::vector<TriaxialPoint> points;        // conventional rows (sigma2 = sigma3), in file order
  std::vector<TriaxialPoint> true_triaxial; // sigma2 != sigma3, in file order
  std::size_t true_triaxial_excluded = 0;   // = true_triaxial.size(): what a conventional analysis sets aside
};

// Reads and checks a lab CSV. Throws InputError naming file, line and column for: missing columns,
// non-numeric or non-finite cells, unknown test names, sigma1 < sigma3, negative sigma3 outside a
// tension row, a tension row with sigma1 != 0, sigma2 outside [sigma3, sigma1], a non-positive
// E or sd, or no rows at all.
LabData read_lab_csv(const std::filesystem::path& path);
LabData parse_lab_csv(std::string_view text, std::string label);

// Mean sigma1 of the unconfined (ucs) rows; nullopt when there are none.
std::optional<double> mean_ucs_MPa(const LabData& data);

}  // namespace gbmlab::rockmass
