#include "rockmass/lab_data.hpp"

#include <cmath>

#include <fmt/format.h>

#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/files.hpp"

namespace gbmlab::rockmass {
namespace {

constexpr double kMaxStress_MPa = 1e5;

LabData from_table(const CsvTable& table) {
  LabData data;
  data.file = table.file();
  data.provenance = table.comments();
  const auto c3 = table.column("sigma3_MPa");
  const auto c1 = table.column("sigma1_MPa");
  const auto c_test = table.find_column("test");
  const auto c_E = table.find_column("E_GPa");
  const auto c_basis = table.find_column("basis");
  const auto c2 = table.find_column("sigma2_MPa");
  const auto c_sd = table.find_column("sigma1_sd_MPa");
  auto c_n = table.find_column("n_specimens");
  if (!c_n) c_n = table.find_column("n_seeds");  // a gbmlab suite's file: the seeds are its specimens

  for (const auto& row : table.rows()) {
    TriaxialPoint p;
    p.line = row.line;
    p.sigma3_MPa = table.number(row, c3);
    p.sigma1_MPa = table.number(row, c1);
    // No rock, intact or confined, reaches 100 GPa: such a number is a typo or a unit slip.
    for (auto [value, column] : {std::pair{p.sigma3_MPa, c3}, std::pair{p.sigma1_MPa, c1}})
      if (std::abs(value) > kMaxStress_MPa) table.fail(row, column, fmt::format("|{}| MPa is beyond any rock (limit {} MPa); a unit slip?", value, kMaxStress_MPa));
    if (c2) {
      const double s2 = table.number(row, *c2);
      if (s2 < p.sigma3_MPa) table.fail(row, *c2, fmt::format("sigma2 ({}) below sigma3 ({}): the principal stresses are sigma1 >= sigma2 >= sigma3", s2, p.sigma3_MPa));
      if (s2 > p.sigma1_MPa) table.fail(row, *c2, fmt::format("sigma2 ({}) above sigma1 ({}): the principal stresses are sigma1 >= sigma2 >= sigma3", s2, p.sigma1_MPa));
      if (s2 != p.sigma3_MPa) p.sigma2_MPa = s2;
    }
    if (c_test) {
      const auto& name = table.text(row, *c_test);
      if (name == "tension") p.test = TestKind::tension;
      else if (name == "ucs") p.test = TestKind::ucs;
      else if (name == "triaxial") p.test = TestKind::triaxial;
      else table.fail(row, *c_test, "unknown test '" + name + "' (expected tension, ucs or triaxial)");
    } else {
      p.test = p.sigma3_MPa < 0 && p.sigma1_MPa == 0 ? TestKind::tension
               : p.sigma3_MPa == 0                   ? TestKind::ucs
                                                     : TestKind::triaxial;
    }
    switch (p.test) {
      case TestKind::tension:
        if (p.sigma1_MPa != 0) table.fail(row, c1, "a tension row has sigma1_MPa = 0");
        if (!(p.sigma3_MPa < 0)) table.fail(row, c3, "a tension row has sigma3_MPa = -tensile strength < 0");
        break;
      case TestKind::ucs:
        if (p.sigma3_MPa != 0) table.fail(row, c3, "a ucs row has sigma3_MPa = 0");
        if (!(p.sigma1_MPa > 0)) table.fail(row, c1, "a ucs row has sigma1_MPa > 0");
        break;
      case TestKind::triaxial:
        if (p.sigma3_MPa < 0)
          table.fail(row, c3, "negative confining stress; only tension rows (sigma1_MPa = 0) may have sigma3_MPa < 0");
        if (!(p.sigma1_MPa > p.sigma3_MPa))
          table.fail(row, c1, "sigma1_MPa must exceed sigma3_MPa at failure (compression positive)");
        break;
    }
    if (c_E) {
      p.E_GPa = table.optional_number(row, *c_E);
      if (p.E_GPa && !(*p.E_GPa > 0)) table.fail(row, *c_E, "E_GPa must be positive");
    }
    if (c_basis) p.basis = table.text(row, *c_basis);
    if (c_sd) {
      p.sd_MPa = table.optional_number(row, *c_sd);
      if (p.sd_MPa && !(*p.sd_MPa > 0)) table.fail(row, *c_sd, "a standard deviation must be positive");
    }
    if (c_n)
      if (const auto n = table.optional_number(row, *c_n)) {
        if (!(*n >= 1 && *n <= 1e6 && *n == std::floor(*n))) table.fail(row, *c_n, "a number of specimens is a whole number, at least 1");
        p.n_specimens = static_cast<unsigned>(*n);
      }
    if (p.sigma2_MPa) {
      if (p.test != TestKind::triaxial && p.test != TestKind::ucs)
        table.fail(row, *c2, "a tension row has no intermediate stress");
      data.true_triaxial.push_back(std::move(p));
    } else {
      data.points.push_back(std::move(p));
    }
  }
  data.true_triaxial_excluded = data.true_triaxial.size();
  if (data.points.empty() && data.true_triaxial.empty()) throw_input_error(data.file, 0, "", "no usable rows");
  return data;
}

}  // namespace

std::optional<double> TriaxialPoint::error_MPa() const {
  if (!sd_MPa) return std::nullopt;
  return *sd_MPa / std::sqrt(static_cast<double>(n_specimens));
}

std::string_view test_name(TestKind kind) {
  switch (kind) {
    case TestKind::tension: return "tension";
    case TestKind::ucs: return "ucs";
    case TestKind::triaxial: break;
  }
  return "triaxial";
}

LabData read_lab_csv(const std::filesystem::path& path) {
  // Reading and fitting a lab file took 25x its size (a 100 MB file of 3.4 M rows: 2.5 GB in
  // `hb fit`); refused before the read when that is more than the machine can give.
  std::error_code ec;
  const auto bytes = std::filesystem::is_regular_file(path, ec) ? std::filesystem::file_size(path, ec) : 0;
  if (const auto free = available_memory_bytes(); !ec && free && 25.0 * static_cast<double>(bytes) > static_cast<double>(*free))
    throw_input_error(path.string(), 0, "", "a {:.3g} MB lab file would need about {:.3g} GB to read and fit; this machine has {:.3g} GB free",
                      static_cast<double>(bytes) * 1e-6, 25e-9 * static_cast<double>(bytes), static_cast<double>(*free) * 1e-9);
  return from_table(CsvTable::read(path));
}

LabData parse_lab_csv(std::string_view text, std::string label) {
  return from_table(CsvTable::parse(text, std::move(label)));
}

std::optional<double> mean_ucs_MPa(const LabData& data) {
  double sum = 0;
  int n = 0;
  for (const auto& p : data.points)
    if (p.test == TestKind::ucs) {
      sum += p.sigma1_MPa;
      ++n;
    }
  if (n == 0) return std::nullopt;
  return sum / n;
}

}  // namespace gbmlab::rockmass
