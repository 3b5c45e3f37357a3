#pragma once
// The Hoek-Brown/GSI rock-mass model as a diagnosable model (fitting/discrepancy.hpp), with the
// physical effects a rock engineer would reach for when a GSI envelope misses the data.
//
// Base: the intact envelope (sigma_ci, m_i; s = 1, a = 0.5) and one GSI with C_m = 28, C_s = 9
// (D = 0). All three are fitted in every model, intact and rock-mass rows together, so the
// intact envelope's own uncertainty reaches every effect's standard error; the base model "as
// given" is the intact fit with GSI_eq from the unconfined ratio.
// Responses: a tension row predicts its uniaxial tensile strength (sigma3 at sigma1 = 0, MPa,
// negative); ucs and triaxial rows predict sigma1 at their sigma3 [MPa]. Intact rows (groups
// intact_ucs, intact_triaxial) follow the intact envelope; effects act on rock-mass rows only.
//
// Candidate effects (parameter, absent value):
//   interlock       confinement-dependent s: ln s(sigma3) = (1 - f w) ln s_GSI with
//                   w = 1 - exp(-sigma3/sigma3_t): s rises toward s_a = s^(1-f) as confinement
//                   locks the blocks (Bahrani et al.). f is the share of the lost ln s recovered;
//                   it is a confinement-dependent C_s, C_s(confined) = C_s / (1 - f) (the paper's
//                   GSI 75 -> 97 is f = 0.88, C_s ~ 75). recovery (0), sigma3_t_MPa.
//   disturbance     blast or relaxation damage: D > 0 lowers m_b and s (Hoek et al. 2002). D (0).
//   curvature       the exponent a departs from its GSI value: a = a(GSI) + delta_a. delta_a (0).
//   tension_cutoff  tensile strength below the envelope's: sigma_t = fraction x HB value. fraction (1).
//   intermediate_stress  sigma2 strengthens: true-triaxial rows follow (1 - w) HB(sigma3) +
//                   w Zhang-Zhu(sigma2, sigma3) (hoek_brown_3d.hpp), with the rock mass's m_b, s,
//                   a; w = 1 is the 3D criterion. weight (0). Conventional rows are unchanged.
#include <vector>

#include "fitting/discrepancy.hpp"
#include "rockmass/envelope_fits.hpp"
#include "rockmass/lab_data.hpp"

namespace gbmlab::rockmass {

class HbGsiModel : public fitting::DiscrepancyModel {
public:
  // Starting values: the intact fit and GSI_eq.
  HbGsiModel(double sigma_ci_MPa, double m_i, double gsi_start);

  std::string name() const override { return "hb-gsi"; }
  std::vector<fitting::Parameter> base_parameters() const override;
  // None: the base starts at the intact fit and the envelope is smooth in it. Tried on the 5,040
  // files of `diagnose-trials --variants all --seeds 60`, the 5 default starts across the bounds
  // (sigma_ci up to 9e4 MPa) changed one file under the squared loss (a standard error by
  // 0.04 %), and under the Cauchy loss moved one file's null to a fit that discounts good rows
  // (an interval of +-1e5), which then named the wrong effect.
  std::vector<std::vector<double>> base_starts() const override { return {}; }
  std::vector<fitting::Effect> effects() const override;
  bool predict(std::span<const fitting::Observation> observations, std::span<const double> parameters,
               std::span<double> responses) const override;

  // Parameter vector layout, for readers of a FitResult.
  enum Index : std::size_t {
    sigma_ci,
    m_i,
    gsi,
    interlock_recovery,
    interlock_sigma3_t,
    disturbance_D,
    curvature_delta_a,
    tension_fraction,
    intermediate_weight,
    count
  };

private:
  double sigma_ci_, m_i_, gsi_start_;
};

// Lab rows as observations: the intact file's compression rows (groups intact_ucs,
// intact_triaxial; its tension rows are left out, see DegradationDef::intact_tension) and every
// measured row. sigma: the row's own measurement error when the file gives one (column
// sigma1_sd_MPa, over sqrt(n_specimens): TriaxialPoint::error_MPa), else the error model
// estimated with the fit (fitting::ErrorModel), starting from default_sigma_MPa. True-triaxial rows are observations too: x = sigma3, x2 = sigma2 - sigma3.
std::vector<fitting::Observation> observations_from(const LabData& intact, const LabData& measured);
bool is_intact(const fitting::Observation& o);
double default_sigma_MPa(double value);  // 3 % of sigma1 (>= 0.5 MPa); tension 10 % (>= 0.01 MPa)

// The uniaxial tensile strength of an envelope: sigma3 where sigma1 = 0 [MPa], negative.
double uniaxial_tensile_strength_MPa(const HoekBrown& hb);

}  // namespace gbmlab::rockmass

namespace gbmlab::rockmass {

// The whole diagnosis of damaged (rock-mass) data against the Hoek-Brown/GSI model: intact fit
// (compression rows), GSI_eq from the unconfined ratio, the discrepancy workflow, and the gap in
// the confined range (sigma3 > confined_ratio sigma_ci) before and after.
struct HbGsiDiagnosis {
  FitResult intact_fit;
  double gsi_eq = 0;
  std::vector<fitting::Observation> observations;
  fitting::Diagnosis diagnosis;
  double confined_threshold_MPa = 0;
  std::size_t confined_n = 0;
  double confined_gap_before_MPa = 0, confined_gap_after_MPa = 0;  // RMS of prediction - measurement
  double gap_before_MPa = 0, gap_after_MPa = 0;                    // same, all rock-mass rows
};

// Throws InputError for data that cannot support it: no ucs row, too few rows to discriminate,
// replicates that contradict their own standard deviations, unknown effect names.
HbGsiDiagnosis diagnose_hb_gsi(const LabData& intact, const LabData& measured, const fitting::DiagnoseDef& def = {},
                               double confined_ratio = 0.08);

}  // namespace gbmlab::rockmass
