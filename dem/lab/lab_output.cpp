#include "dem/lab/lab_output.hpp"

#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/gnuplot_preamble.hpp"
#include "common/json_text.hpp"
#include "common/units.hpp"

namespace gbmlab::dem {
namespace {

const char* location(const BreakEvent& e) { return e.kind == ContactKind::joint ? "inter" : "intra"; }
const char* mode(const BreakEvent& e) { return e.mode == BreakMode::tension ? "tensile" : "shear"; }

nlohmann::json crack_json(const CrackCounts& c) {
  return {{"inter_tensile", c.inter_tensile}, {"inter_shear", c.inter_shear}, {"intra_tensile", c.intra_tensile},
          {"intra_shear", c.intra_shear}, {"total", c.total()}};
}

}  // namespace

std::string stress_strain_csv(const LabResult& r) {
  std::string out = csv_line({"step", "time_s", "axial_strain", "lateral_strain", "volumetric_strain",
                              "axial_stress_MPa", "lateral_stress_MPa", "deviator_MPa", "cracks", "inter_tensile",
                              "inter_shear", "intra_tensile", "intra_shear", "platen_imbalance", "unbalanced_ratio",
                              "platen_velocity_m_s", "gauge_axial_strain", "gauge_lateral_strain"});
  for (const auto& x : r.records)
    out += csv_line({std::to_string(x.step), csv_number(x.time), csv_number(x.axial_strain), csv_number(x.lateral_strain),
                     csv_number(x.volumetric_strain), csv_number(to_MPa(x.axial_stress)),
                     csv_number(to_MPa(x.lateral_stress)), csv_number(to_MPa(x.axial_stress - x.lateral_stress)),
                     std::to_string(x.cracks.total()), std::to_string(x.cracks.inter_tensile),
                     std::to_string(x.cracks.inter_shear), std::to_string(x.cracks.intra_tensile),
                     std::to_string(x.cracks.intra_shear), csv_number(x.platen_imbalance),
                     csv_number(x.unbalanced_ratio), csv_number(x.platen_velocity), csv_number(x.gauge_axial_strain),
                     csv_number(x.gauge_lateral_strain)});
  return out;
}

std::string cracks_csv(const LabResult& r) {
  std::string out = csv_line({"step", "time_s", "x_m", "y_m", "nx", "ny", "location", "mode", "Fn_N", "Fs_N", "M_Nm"});
  for (const auto& e : r.events)
    out += csv_line({std::to_string(e.step), csv_number(e.time), csv_number(e.x), csv_number(e.y), csv_number(e.nx),
                     csv_number(e.ny), location(e), mode(e), csv_number(e.Fn), csv_number(e.Fs), csv_number(e.M)});
  return out;
}

nlohmann::json lab_summary(const LabResult& r, const Specimen& s, const std::string& material) {
  const auto c = counts(s);
  const bool tension = r.def.test == LabTest::tension, biaxial = r.def.test == LabTest::biaxial;
  const double sigma3 = biaxial ? r.def.sigma3 : 0;
  return {{"test", lab_test_name(r.def.test)},
          {"material", material},
          {"sigma3_MPa", tension ? -to_MPa(r.peak_stress) : to_MPa(sigma3)},
          {"sigma1_MPa", tension ? 0.0 : to_MPa(r.peak_stress + sigma3)},
          {"peak_strength_MPa", to_MPa(r.peak_stress)},
          {"peak_meaning", tension ? "tensile strength" : biaxial ? "deviator sigma1 - sigma3" : "UCS"},
          {"peak_axial_strain", r.peak_strain},
          {"E_GPa", r.E / 1e9},
          {"nu", r.nu},
          {"modulus_method", "secant at 50 % of the peak"},
          {"E_gauge_GPa", r.E_gauge / 1e9},
          {"nu_gauge", r.nu_gauge},
          {"gauge_method", "central gauges (middle third of the height, central 80 % of the width), secant at 50 % "
                           "of the peak; 2D read as plane stress"},
          {"crack_initiation_MPa", to_MPa(r.crack_initiation_stress)},
          {"crack_initiation_method", "axial stress when cracks pass 1 % of those at peak"},
          {"cracks", crack_json(r.cracks)},
          {"cracks_at_peak", crack_json(r.cracks_at_peak)},
          {"sigma3_measured_MPa", biaxial ? nlohmann::json(to_MPa(r.sigma3_mean)) : nlohmann::json(nullptr)},
          {"sigma3_worst_error", biaxial ? nlohmann::json(r.sigma3_worst_error) : nlohmann::json(nullptr)},
          {"platen_velocity_m_s", r.def.platen_velocity},
          {"loading", r.def.loading == Loading::adaptive ? "adaptive" : "fixed"},
          {"fast_factor", r.def.loading == Loading::adaptive ? nlohmann::json(r.def.fast_factor) : nlohmann::json()},
          {"cracking_factor", r.def.loading == Loading::adaptive ? nlohmann::json(r.def.cracking_factor.value_or(r.def.fast_factor)) : nlohmann::json()},
          {"unbalanced_target", r.def.loading == Loading::adaptive ? nlohmann::json(r.def.unbalanced_target) : nlohmann::json()},
          {"quasi_static_transits", r.def.transits_required()},
          {"peak_transits", r.peak_transits},
          {"quasi_static_runs", r.runs},
          {"quasi_static_velocity_m_s", r.runs > 1 ? nlohmann::json(r.quasi_static_velocity) : nlohmann::json()},
          {"peak_confirmed", r.peak_confirmed},
          {"stop_reason", r.stop_reason},
          {"stop_strain_share", r.def.stop_strain_share},
          {"stop_strain_floor", r.def.post_peak_floor()},
          {"confinement", r.def.test == LabTest::biaxial ? nlohmann::json(confinement_name(r.def.confinement)) : nlohmann::json()},
          {"interrupted", r.interrupted},
          {"steps", r.steps},
          {"dt_s", r.dt},
          {"dt_safety", r.def.dt_safety},
          {"wall_time_s", r.wall_seconds},
          {"specimen_width_m", s.def.width},
          {"specimen_height_m", s.def.height},
          {"seed", s.def.seed},
          {"particles", c.particles},
          {"grains", c.grains},
          {"parallel_bonds", c.parallel_bonds},
          {"smooth_joints", c.smooth_joints}};
}

nlohmann::json load_lab_summary(const std::filesystem::path& file) { return read_json_file(file, "test summary"); }

double summary_stop_strain_share(const nlohmann::json& summary) { return summary.value("stop_strain_share", 0.0); }

std::string summary_confinement(const nlohmann::json& summary) {
  const auto c = summary.find("confinement");
  return c != summary.end() && c->is_string() ? c->get<std::string>() : confinement_name(Confinement::walls);  // before the membrane
}

double summary_dt_safety(const nlohmann::json& summary) { return summary.value("dt_safety", LabDef{}.dt_safety); }

double summary_cracking_factor(const nlohmann::json& summary) {
  const auto f = summary.find("cracking_factor");
  if (f != summary.end() && f->is_number()) return f->get<double>();
  const auto fast = summary.find("fast_factor");
  return fast != summary.end() && fast->is_number() ? fast->get<double>() : 0.0;
}

nlohmann::json specimen_summary(const Specimen& s) {
  const auto c = counts(s);
  return {{"material", s.material_file}, {"width_m", s.def.width}, {"height_m", s.def.height}, {"seed", s.def.seed},
          {"particles", c.particles}, {"grains", c.grains}, {"parallel_bonds", c.parallel_bonds},
          {"smooth_joints", c.smooth_joints}, {"coordination", c.coordination}, {"porosity", s.porosity},
          {"floaters", s.floaters}, {"escaped", s.escaped}, {"genesis_steps", s.genesis_steps}};
}

std::string particles_vtk(const World& w, const std::vector<std::uint32_t>& grain) {
  const auto& p = w.particles;
  std::string out = fmt::format("# vtk DataFile Version 3.0\ngbmlab particles\nASCII\nDATASET POLYDATA\nPOINTS {} double\n", p.size());
  for (std::size_t q = 0; q < p.size(); ++q) out += fmt::format("{} {} 0\n", p.x[q], p.y[q]);
  out += fmt::format("VERTICES {} {}\n", p.size(), 2 * p.size());
  for (std::size_t q = 0; q < p.size(); ++q) out += fmt::format("1 {}\n", q);
  out += fmt::format("POINT_DATA {}\nSCALARS radius_m double 1\nLOOKUP_TABLE default\n", p.size());
  for (double r : p.radius) out += fmt::format("{}\n", r);
  out += "SCALARS grain int 1\nLOOKUP_TABLE default\n";
  for (std::size_t q = 0; q < p.size(); ++q) out += fmt::format("{}\n", q < grain.size() ? grain[q] : 0);
  return out;
}

std::string cracks_vtk(const LabResult& r) {
  std::string out = fmt::format("# vtk DataFile Version 3.0\ngbmlab cracks\nASCII\nDATASET POLYDATA\nPOINTS {} double\n", r.events.size());
  for (const auto& e : r.events) out += fmt::format("{} {} 0\n", e.x, e.y);
  out += fmt::format("VERTICES {} {}\n", r.events.size(), 2 * r.events.size());
  for (std::size_t k = 0; k < r.events.size(); ++k) out += fmt::format("1 {}\n", k);
  out += fmt::format("POINT_DATA {}\nSCALARS type int 1\nLOOKUP_TABLE default\n", r.events.size());
  for (const auto& e : r.events)  // 0 inter tensile, 1 inter shear, 2 intra tensile, 3 intra shear
    out += fmt::format("{}\n", (e.kind == ContactKind::joint ? 0 : 2) + (e.mode == BreakMode::shear ? 1 : 0));
  out += "VECTORS normal double\n";
  for (const auto& e : r.events) out += fmt::format("{} {} 0\n", e.nx, e.ny);
  return out;
}

std::string grains_gnuplot_data(const Specimen& s) {
  double median = 0;
  for (double r : s.grains.radius) median += r / static_cast<double>(s.grains.size());
  std::string out = "# x_mm y_mm size_class (0 small, 1 large); one polygon per block\n";
  for (std::size_t g = 0; g < s.grains.size(); ++g) {
    const auto& poly = s.grains.polygons[g];
    if (poly.empty()) continue;
    const int cls = s.grains.radius[g] > median ? 1 : 0;
    for (std::size_t v = 0; v <= poly.size(); ++v)
      out += fmt::format("{} {} {}\n", 1e3 * poly[v % poly.size()].first, 1e3 * poly[v % poly.size()].second, cls);
    out += "\n";
  }
  return out;
}

std::string particles_gnuplot_data(const World& w) {
  std::string out = "# x_mm y_mm r_mm\n";
  for (std::size_t q = 0; q < w.particles.size(); ++q)
    out += fmt::format("{} {} {}\n", 1e3 * w.particles.x[q], 1e3 * w.particles.y[q], 1e3 * w.particles.radius[q]);
  return out;
}

std::string specimen_picture_script(const Specimen& s) {
  const double W = 1e3 * s.def.width, H = 1e3 * s.def.height;
  const int px = 500, py = static_cast<int>(500 * H / W * 0.5) + 120;
  return "# gnuplot script written by gbmlab dem specimen: grains (left) and particles (right)\n" +
         gnuplot_preamble("specimen.png", 2 * px, py, 10) + fmt::format(R"(set multiplot layout 1,2 title 'Grain-based specimen: {ng} grains (green small, red large), {np} particles'
set size ratio -1
unset key
set xrange [0:{W}]
set yrange [0:{H}]
set xlabel 'x (mm)'
set ylabel 'y (mm)'
set title 'grain structure (Laguerre cells)'
plot 'grains.dat' using 1:2:($3 > 0.5 ? 0xc0392b : 0x27ae60) with filledcurves lc rgb variable fs transparent solid 0.35 noborder, \
     '' using 1:2 with lines lc rgb '#333333' lw 0.8
set title 'base material (disks)'
plot 'particles.dat' using 1:2:3 with circles lc rgb '#1f4e9c' fs transparent solid 0.3 border lc rgb '#1f4e9c', \
     'grains.dat' using 1:2 with lines lc rgb '#555555' lw 0.8
unset multiplot
unset output
)",
                     fmt::arg("ng", s.grains.size()), fmt::arg("np", s.x.size()),
                     fmt::arg("W", W), fmt::arg("H", H));
}

std::string cracks_gnuplot_data(const LabResult& r, const Specimen& s) {
  // A crack is drawn along its plane (perpendicular to its normal), a mean particle diameter
  // long, centred on the contact: x y dx dy in mm, then its type 0..3 (inter tensile, inter shear,
  // intra tensile, intra shear).
  std::string out = "# x_mm y_mm dx_mm dy_mm type\n";
  const double h = 1e3 * std::accumulate(s.r.begin(), s.r.end(), 0.0) / static_cast<double>(s.r.size());
  for (const auto& e : r.events) {
    const int type = (e.kind == ContactKind::joint ? 0 : 2) + (e.mode == BreakMode::shear ? 1 : 0);
    out += fmt::format("{} {} {} {} {}\n", 1e3 * e.x - h * -e.ny, 1e3 * e.y - h * e.nx, 2 * h * -e.ny, 2 * h * e.nx, type);
  }
  return out;
}

std::string crack_picture_script(const CrackPicture& p) {
  const int picture_height = static_cast<int>(520 * p.height_mm / p.width_mm * 0.8) + 120;
  return "# gnuplot script written by " + p.written_by + ": cracks coloured as Bahrani et al.'s Figure 11\n" +
         gnuplot_preamble(p.png, 520, picture_height, 10) + fmt::format(R"(set size ratio -1
set xrange [0:{W}]
set yrange [0:{H}]
set xlabel 'x (mm)'
set ylabel 'y (mm)'
set key outside bottom center horizontal
set title '{title}' noenhanced
only(t) = ($5 == t ? $2 : NaN)
plot '{grains}' using 1:2 with lines lc rgb '#bbbbbb' lw 0.5 notitle, \
     '{cracks}' using 1:(only(0)):3:4 with vectors nohead lc rgb '#ff69b4' lw 1.5 title 'inter-grain tensile', \
     '' using 1:(only(1)):3:4 with vectors nohead lc rgb '#000000' lw 1.5 title 'inter-grain shear', \
     '' using 1:(only(2)):3:4 with vectors nohead lc rgb '#e31a1c' lw 1.5 title 'intra-grain tensile', \
     '' using 1:(only(3)):3:4 with vectors nohead lc rgb '#1f78b4' lw 1.5 title 'intra-grain shear'
unset output
)",
                                                                        fmt::arg("W", p.width_mm), fmt::arg("H", p.height_mm),
                                                                        fmt::arg("title", p.title), fmt::arg("grains", p.grains),
                                                                        fmt::arg("cracks", p.cracks));
}

std::string crack_picture_script(const LabResult& r, const Specimen& s) {
  CrackPicture p;
  p.width_mm = 1e3 * s.def.width, p.height_mm = 1e3 * s.def.height;
  p.title = fmt::format("{}{}: {} cracks", lab_test_name(r.def.test),
                        r.def.test == LabTest::biaxial ? fmt::format(" at sigma3 = {:g} MPa", to_MPa(r.def.sigma3)) : "",
                        r.events.size());
  return crack_picture_script(p);
}

}  // namespace gbmlab::dem
