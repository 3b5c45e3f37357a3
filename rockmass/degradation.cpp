#include "rockmass/degradation.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "common/error.hpp"

namespace gbmlab::rockmass {
namespace {

GsiDef gsi_def_of(const DegradationDef& def, double m_i, double gsi) { return {gsi, m_i, def.D, def.C_m, def.C_s}; }

void need_converged(DegradationAnalysis& out, const FitResult& fit, const char* what) {
  if (!fit.converged) out.failures.push_back(fmt::format("{} did not converge: {}", what, fit.message));
}

void sort_by_sigma3(std::vector<TriaxialPoint>& pts) {
  std::stable_sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.sigma3_MPa < b.sigma3_MPa; });
}

std::vector<TriaxialPoint> compression_points(const LabData& data) {
  std::vector<TriaxialPoint> pts;
  for (const auto& p : data.points)
    if (p.sigma3_MPa >= 0) pts.push_back(p);
  sort_by_sigma3(pts);
  return pts;
}

std::size_t distinct_count(const std::vector<TriaxialPoint>& sorted) {
  std::size_t n = 0;
  for (std::size_t k = 0; k < sorted.size(); ++k)
    if (k == 0 || sorted[k].sigma3_MPa != sorted[k - 1].sigma3_MPa) ++n;
  return n;
}

}  // namespace

void validate(const DegradationDef& def) {
  require_range(def.D, 0, 1, "D");
  if (def.C_m) require_positive(*def.C_m, "C_m");
  if (def.C_s) require_positive(*def.C_s, "C_s");
  require_range(def.confined_ratio, 0, 10, "confined_ratio");
}

namespace {

// 1. The intact envelope (tension rows set aside unless asked for).
void fit_intact_envelope(const LabData& intact, const DegradationDef& def, DegradationAnalysis& out) {
  std::vector<TriaxialPoint> fit_points;
  for (const auto& p : intact.points) {
    if (p.test == TestKind::tension && !def.intact_tension) {
      ++out.intact_tension_rows_set_aside;
      continue;
    }
    fit_points.push_back(p);
  }
  out.intact_fit = fit_intact(fit_points, def.fit, intact.file);
  need_converged(out, out.intact_fit, "the intact Hoek-Brown fit");
  out.intact = intact_from_fit(out.intact_fit);
}

// 2. The equivalent GSI from the unconfined ratio; false when it does not exist.
bool back_analyse_gsi_eq(const LabData& damaged, const DegradationDef& def, DegradationAnalysis& out) {
  const double sigma_ci = out.intact.sigma_ci_MPa, m_i = out.intact.m_b;
  const auto ucs = mean_ucs_MPa(damaged);
  if (!ucs) throw_input_error(damaged.file, 0, "test", "no ucs row: the equivalent GSI needs an unconfined strength");
  out.ucs_damaged_MPa = *ucs;
  out.ucs_ratio = *ucs / sigma_ci;
  out.gsi_eq = equivalent_gsi(sigma_ci, *ucs, gsi_def_of(def, m_i, 100));
  if (!out.gsi_eq.converged) out.failures.push_back("equivalent GSI: " + out.gsi_eq.message);
  return out.gsi_eq.converged;
}

// 3. Each damaged point read against the intact envelope and HB(GSI_eq); returns the confined ones.
std::vector<TriaxialPoint> read_points(const LabData& damaged, const DegradationDef& def, DegradationAnalysis& out) {
  const double sigma_ci = out.intact.sigma_ci_MPa, m_i = out.intact.m_b;
  const HoekBrown& eq = out.gsi_eq.hb;
  const double gsi_eq = out.gsi_eq.gsi;
  const double threshold = def.confined_ratio * sigma_ci;
  const TriaxialPoint* previous = nullptr;
  std::vector<TriaxialPoint> confined_points;
  auto sorted = damaged.points;
  sort_by_sigma3(sorted);
  for (const auto& p : sorted) {
    PointReading r;
    r.point = p;
    r.confined = p.sigma3_MPa > threshold;
    r.sigma1_intact_MPa = sigma1_MPa(out.intact, p.sigma3_MPa);
    r.sigma1_gsi_eq_MPa = sigma1_MPa(eq, p.sigma3_MPa);
    r.ratio_to_intact = p.sigma1_MPa / r.sigma1_intact_MPa;
    if (p.sigma3_MPa >= 0) {
      r.s_a = apparent_s(eq, p.sigma3_MPa, p.sigma1_MPa);
      r.C_s_required = required_C_s(gsi_eq, *r.s_a);
      const auto app = apparent_gsi(sigma_ci, p.sigma3_MPa, p.sigma1_MPa, gsi_def_of(def, m_i, 100));
      if (app.converged) {
        r.gsi_apparent = app.gsi;
        r.s_apparent = app.hb.s;
        r.C_s_paper = required_C_s(gsi_eq, app.hb.s);
      }
      r.phi_inst_deg = instantaneous_mohr_coulomb(eq, p.sigma3_MPa).phi_deg;
      if (previous && p.sigma3_MPa > previous->sigma3_MPa) {
        const double k = (p.sigma1_MPa - previous->sigma1_MPa) / (p.sigma3_MPa - previous->sigma3_MPa);
        if (k > 1) r.phi_secant_deg = phi_deg_from_passive_ratio(k);
      }
      previous = &p;
      if (r.confined) confined_points.push_back(p);
    }
    out.points.push_back(std::move(r));
  }
  return confined_points;
}

// 4. The confined range: mean ratio to intact, apparent GSI, apparent s, m_b and s.
void fit_confined_range(const LabData& damaged, const std::vector<TriaxialPoint>& confined_points,
                        const DegradationDef& def, DegradationAnalysis& out) {
  const double sigma_ci = out.intact.sigma_ci_MPa, m_i = out.intact.m_b;
  const HoekBrown& eq = out.gsi_eq.hb;
  auto& c = out.confined;
  c.sigma3_threshold_MPa = def.confined_ratio * sigma_ci;
  c.n = confined_points.size();
  if (c.n < 2)
    throw_input_error(damaged.file, 0, "sigma3_MPa",
                      "the confined range (sigma3 > {:.3g} MPa = {} sigma_ci) holds {} point(s); at least 2 are needed",
                      c.sigma3_threshold_MPa, def.confined_ratio, c.n);
  for (const auto& r : out.points)
    if (r.confined) c.mean_ratio_to_intact += r.ratio_to_intact / static_cast<double>(c.n);
  const std::string range_label = damaged.file + " (confined range)";
  c.gsi_fit = fit_gsi(confined_points, sigma_ci, gsi_def_of(def, m_i, 100), def.fit, range_label);
  need_converged(out, c.gsi_fit, "the apparent-GSI fit over the confined range");
  c.s_apparent = s_from_gsi(c.gsi_fit.value("gsi"), C_s_of(gsi_def_of(def, m_i, 100)));
  c.C_s_paper = required_C_s(out.gsi_eq.gsi, c.s_apparent);
  c.s_fit = fit_s(confined_points, eq, def.fit, range_label);
  need_converged(out, c.s_fit, "the apparent-s fit over the confined range");
  c.C_s_required = required_C_s(out.gsi_eq.gsi, c.s_fit.value("s"));
  if (c.n >= 3) {
    c.m_b_s_fit = fit_m_b_s(confined_points, sigma_ci, eq.a, def.fit, range_label);
    need_converged(out, c.m_b_s_fit, "the m_b, s fit over the confined range");
  }
}

// 5. Patton (bilinear) and three-branch Mohr-Coulomb envelopes on the compression rows.
void fit_branches(const LabData& damaged, const DegradationDef& def, DegradationAnalysis& out) {
  const auto compression = compression_points(damaged);
  auto& pr = out.patton;
  pr.fit = fit_piecewise_mohr_coulomb(compression, 2, def.fit, damaged.file);
  need_converged(out, pr.fit.fit, "the bilinear (Patton) fit");
  pr.patton = patton_from_bilinear(pr.fit.envelope);
  pr.critical_sigma_n_MPa = critical_sigma_n_MPa(pr.patton);
  const auto& f = pr.fit.fit;
  pr.phi_r_std_err_deg = f.error("phi_2_deg");
  pr.i_std_err_deg = fitting::propagated_std_err(f, [](std::span<const double> v) { return v[1] - v[2]; });
  pr.c_a_std_err_MPa = fitting::propagated_std_err(f, [](std::span<const double> v) {
    return branch(PiecewiseMohrCoulomb{v[0], {v[1], v[2]}, {v[3]}}, 1).c_MPa;
  });
  pr.break_std_err_MPa = f.error("break_1_sigma3_MPa");
  if (distinct_count(compression) >= 6) {
    out.trilinear = fit_piecewise_mohr_coulomb(compression, 3, def.fit, damaged.file);
    need_converged(out, out.trilinear.fit, "the three-branch Mohr-Coulomb fit");
  }
}

}  // namespace

DegradationAnalysis analyze_degradation(const LabData& intact, const LabData& damaged, const DegradationDef& def) {
  validate(def);
  DegradationAnalysis out;
  out.def = def;
  out.intact_file = intact.file;
  out.damaged_file = damaged.file;
  out.intact_points = intact.points;
  fit_intact_envelope(intact, def, out);
  if (!back_analyse_gsi_eq(damaged, def, out)) return out;
  const auto confined_points = read_points(damaged, def, out);
  fit_confined_range(damaged, confined_points, def, out);
  fit_branches(damaged, def, out);
  return out;
}

}  // namespace gbmlab::rockmass
