#include "rockmass/hb_gsi_model.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "fitting/roots.hpp"
#include "rockmass/gsi.hpp"
#include "rockmass/hoek_brown_3d.hpp"

namespace gbmlab::rockmass {

HbGsiModel::HbGsiModel(double sigma_ci_MPa, double m_i_intact, double gsi_start)
    : sigma_ci_(sigma_ci_MPa), m_i_(m_i_intact), gsi_start_(gsi_start) {}

std::vector<fitting::Parameter> HbGsiModel::base_parameters() const {
  return {{"sigma_ci_MPa", sigma_ci_, 1e-3, 1e5}, {"m_i", m_i_, 1e-3, 1e3}, {"gsi", gsi_start_, 0.0, 100.0}};
}

bool is_intact(const fitting::Observation& o) { return o.group.rfind("intact_", 0) == 0; }

std::vector<fitting::Effect> HbGsiModel::effects() const {
  const double s = sigma_ci_;
  return {
      {"interlock",
       "confinement locks rough, interlocked blocks: s rises from its GSI value toward s_a (confinement-dependent C_s)",
       {{"recovery", 0.0, 0.0, 1.0, {0.5, 0.9}, "-"},
        {"sigma3_t_MPa", 0.1 * s, 0.002 * s, 1.0 * s, {0.03 * s, 0.15 * s}, "MPa"}}},
      {"disturbance", "blast damage or stress relaxation: D > 0 lowers m_b and s", {{"D", 0.0, 0.0, 1.0, {0.3, 0.8}, "-"}}},
      {"curvature", "the envelope's curvature differs from GSI's exponent a", {{"delta_a", 0.0, -0.2, 0.4, {0.1, -0.05}, "-"}}},
      {"tension_cutoff", "tensile strength below the Hoek-Brown value (open or weak joints carry little tension)",
       {{"fraction", 1.0, 0.001, 1.0, {0.3, 0.05}, "-"}}},
      {"intermediate_stress",
       "the intermediate principal stress strengthens the rock (Zhang-Zhu 3D Hoek-Brown; weight 1 is the full criterion)",
       {{"weight", 0.0, 0.0, 1.0, {0.5, 1.0}, "-"}}},
  };
}

double uniaxial_tensile_strength_MPa(const HoekBrown& hb) {
  const double biaxial = tensile_strength_MPa(hb);  // sigma1 = sigma3 there, < 0
  const auto root = fitting::find_root([&](double s3) { return sigma1_MPa(hb, s3); }, biaxial, 0.0);
  return root.converged ? root.x : biaxial;
}

bool HbGsiModel::predict(std::span<const fitting::Observation> obs, std::span<const double> x,
                         std::span<double> out) const {
  // Only where the formulas break down: the solver's bounds keep the physics (GSI in 0-100,
  // D in 0-1), and its difference steps must be able to look just past them.
  if (!(x[sigma_ci] > 0 && x[m_i] > 0) || !(x[disturbance_D] < 1.5) || !(x[interlock_sigma3_t] > 0)) return false;
  const HoekBrown intact = intact_rock(x[sigma_ci], x[m_i]);
  HoekBrown hb = hoek_brown_from_gsi(x[sigma_ci], {x[gsi], x[m_i], x[disturbance_D]});
  hb.a += x[curvature_delta_a];
  if (!(hb.a > 0.2 && hb.a <= 1.0)) return false;
  for (std::size_t k = 0; k < obs.size(); ++k) {
    const double s3 = obs[k].x;
    if (is_intact(obs[k])) {
      out[k] = sigma1_MPa(intact, s3);
    } else if (obs[k].group == "tension") {
      out[k] = x[tension_fraction] * uniaxial_tensile_strength_MPa(hb);
    } else {
      HoekBrown local = hb;
      const double w = 1 - std::exp(-std::max(0.0, s3) / x[interlock_sigma3_t]);
      local.s = std::exp((1 - x[interlock_recovery] * w) * std::log(hb.s));
      out[k] = sigma1_MPa(local, s3);
      if (obs[k].x2 != 0 && x[intermediate_weight] != 0) {
        const double three_d = sigma1_zhang_zhu_row_MPa(local, obs[k].value, s3 + obs[k].x2, s3);
        if (!std::isfinite(three_d)) return false;
        out[k] += x[intermediate_weight] * (three_d - out[k]);
      }
    }
  }
  return true;
}

double default_sigma_MPa(double value) {
  return value < 0 ? std::max(0.1 * std::abs(value), 0.01) : std::max(0.03 * value, 0.5);
}

std::vector<fitting::Observation> observations_from(const LabData& intact, const LabData& data) {
  std::vector<fitting::Observation> obs;
  for (const auto& p : intact.points) {
    if (p.test == TestKind::tension) continue;
    fitting::Observation o;
    o.group = "intact_" + std::string(test_name(p.test));
    o.x = p.sigma3_MPa;
    o.value = p.sigma1_MPa;
    o.sigma_given = p.sd_MPa.has_value();
    o.sigma = p.error_MPa().value_or(default_sigma_MPa(o.value));  // given, or where the error model starts
    o.line = p.line;
    o.label = fmt::format("intact {} sigma3={:g}", test_name(p.test), p.sigma3_MPa);
    obs.push_back(std::move(o));
  }
  std::vector<TriaxialPoint> rows = data.points;
  rows.insert(rows.end(), data.true_triaxial.begin(), data.true_triaxial.end());
  for (const auto& p : rows) {
    fitting::Observation o;
    o.group = std::string(test_name(p.test));
    o.x = p.sigma3_MPa;
    o.x2 = p.sigma2_MPa ? *p.sigma2_MPa - p.sigma3_MPa : 0.0;
    o.value = p.test == TestKind::tension ? p.sigma3_MPa : p.sigma1_MPa;
    o.sigma_given = p.sd_MPa.has_value();
    o.sigma = p.error_MPa().value_or(default_sigma_MPa(o.value));
    if (p.test == TestKind::tension) {
      // One or two tensile strengths cannot estimate their own scatter; lab tension tests scatter
      // at 10 % or more (Brazilian and direct tests alike).
      o.informs_error = false;
      o.min_relative = 0.10;
    }
    o.line = p.line;
    o.label = p.test == TestKind::tension ? fmt::format("tension sigma_t={:g}", p.sigma3_MPa)
              : p.sigma2_MPa                ? fmt::format("{} sigma3={:g} sigma2={:g}", o.group, p.sigma3_MPa, *p.sigma2_MPa)
                                            : fmt::format("{} sigma3={:g}", o.group, p.sigma3_MPa);
    obs.push_back(std::move(o));
  }
  return obs;
}

}  // namespace gbmlab::rockmass

#include "common/error.hpp"
#include "rockmass/back_analysis.hpp"

namespace gbmlab::rockmass {

HbGsiDiagnosis diagnose_hb_gsi(const LabData& intact, const LabData& measured, const fitting::DiagnoseDef& def,
                               double confined_ratio) {
  HbGsiDiagnosis out;
  std::vector<TriaxialPoint> compression;
  for (const auto& p : intact.points)
    if (p.test != TestKind::tension) compression.push_back(p);
  out.intact_fit = fit_intact(compression, {}, intact.file);
  if (!out.intact_fit.converged)
    throw_input_error(intact.file, 0, "", "the intact Hoek-Brown fit did not converge: {}", out.intact_fit.message);
  const auto hb = intact_from_fit(out.intact_fit);
  // GSI_eq from the unconfined ratio; without a ucs row (a true-triaxial campaign on the same
  // rock) the base model is the intact rock, GSI 100, and the fit may lower it.
  const auto ucs = mean_ucs_MPa(measured);
  if (ucs && *ucs >= hb.sigma_ci_MPa) {
    out.gsi_eq = 100;  // as strong as the intact rock unconfined: no degradation to back-analyse
  } else if (ucs) {
    const auto back = equivalent_gsi(hb.sigma_ci_MPa, *ucs, {100, hb.m_b, 0});
    if (!back.converged) throw_input_error(measured.file, 0, "sigma1_MPa", "unconfined strength: {}", back.message);
    out.gsi_eq = back.gsi;
  } else if (!measured.true_triaxial.empty()) {
    out.gsi_eq = 100;
  } else {
    throw_input_error(measured.file, 0, "test", "no ucs row: the base model's GSI comes from the unconfined ratio");
  }
  // The sigma2 effect needs sigma2 to vary: one level cannot be told from scatter.
  if (!measured.true_triaxial.empty()) {
    std::vector<double> levels;
    for (const auto& p : measured.true_triaxial) levels.push_back(*p.sigma2_MPa - p.sigma3_MPa);
    std::sort(levels.begin(), levels.end());
    if (std::unique(levels.begin(), levels.end()) - levels.begin() < 2)
      throw_input_error(measured.file, measured.true_triaxial.front().line, "sigma2_MPa",
                        "every true-triaxial row has sigma2 - sigma3 = {} MPa: one level cannot show what sigma2 does",
                        levels.front());
  }

  out.observations = observations_from(intact, measured);
  // The rock-mass rows are what discriminates: GSI plus the largest effect (2) plus two.
  if (measured.points.size() + measured.true_triaxial.size() < 5)
    throw_input_error(measured.file, 0, "rows",
                      "{} rock-mass rows cannot discriminate between the candidate effects: at least 5 are needed "
                      "(6-12 confinement levels recommended)",
                      measured.points.size() + measured.true_triaxial.size());
  // Replicates must agree within their own uncertainty: otherwise no model can be judged.
  const auto& obs = out.observations;
  for (std::size_t a = 0; a < obs.size(); ++a)
    for (std::size_t b = a + 1; b < obs.size(); ++b)
      if (obs[a].group == obs[b].group && obs[a].x == obs[b].x && obs[a].x2 == obs[b].x2 &&
          std::abs(obs[a].value - obs[b].value) > 5 * std::hypot(obs[a].sigma, obs[b].sigma))
        throw_input_error(measured.file, obs[b].line, "sigma1_MPa",
                          "conflicts with line {}: {} and {} MPa at the same sigma3 differ by more than 5 standard deviations",
                          obs[a].line, obs[a].value, obs[b].value);

  const HbGsiModel model(hb.sigma_ci_MPa, hb.m_b, out.gsi_eq);
  out.diagnosis = fitting::diagnose(model, obs, def);
  out.confined_threshold_MPa = confined_ratio * hb.sigma_ci_MPa;
  double before = 0, after = 0, all_before = 0, all_after = 0;
  std::size_t n_mass = 0;
  for (std::size_t k = 0; k < obs.size(); ++k) {
    if (is_intact(obs[k])) continue;
    const double b = std::pow(out.diagnosis.base_responses[k] - obs[k].value, 2);
    const double a = std::pow(out.diagnosis.final_responses[k] - obs[k].value, 2);
    all_before += b, all_after += a, ++n_mass;
    if (obs[k].group == "tension" || !(obs[k].x > out.confined_threshold_MPa)) continue;
    ++out.confined_n;
    before += b, after += a;
  }
  if (out.confined_n > 0) {
    out.confined_gap_before_MPa = std::sqrt(before / static_cast<double>(out.confined_n));
    out.confined_gap_after_MPa = std::sqrt(after / static_cast<double>(out.confined_n));
  }
  out.gap_before_MPa = std::sqrt(all_before / static_cast<double>(n_mass));
  out.gap_after_MPa = std::sqrt(all_after / static_cast<double>(n_mass));
  return out;
}

}  // namespace gbmlab::rockmass
