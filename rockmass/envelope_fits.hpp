#pragma once
// Strength-envelope fits to peak-strength data, on fitting::least_squares (Ceres: bounds, robust
// loss, covariance). The objective is least squares on sigma1 at the measured sigma3 [MPa] for
// every envelope; tension rows (sigma3 = -sigma_t, sigma1 = 0) enter the Hoek-Brown fits as any
// other point. Too few points for the parameters is bad input (InputError naming `source`).
#include <cstddef>
#include <span>
#include <string_view>

#include "fitting/least_squares.hpp"
#include "rockmass/gsi.hpp"
#include "rockmass/lab_data.hpp"
#include "rockmass/mohr_coulomb.hpp"

namespace gbmlab::rockmass {

using fitting::FitDef;
using fitting::FitResult;

// Intact rock: sigma_ci_MPa and m_i free, s = 1, a = 0.5. Starts from the linearised
// Hoek & Brown (1980) regression of (sigma1 - sigma3)^2 on sigma3.
FitResult fit_intact(std::span<const TriaxialPoint> points, const FitDef& def = {}, std::string_view source = "");
HoekBrown intact_from_fit(const FitResult& fit);

// The same two constants with the 3D criterion (Zhang & Zhu 2007, hoek_brown_3d.hpp) over
// conventional and true-triaxial rows together (a row's sigma2 is sigma3 when it has none).
FitResult fit_intact_zhang_zhu(std::span<const TriaxialPoint> points, const FitDef& def = {}, std::string_view source = "");

// Rock mass through GSI: "gsi" free in [0, 100]; m_b, s, a follow it with def's m_i, D, C_m, C_s.
FitResult fit_gsi(std::span<const TriaxialPoint> points, double sigma_ci_MPa, const GsiDef& gsi_def,
                  const FitDef& def = {}, std::string_view source = "");

// The Hoek-Brown constants a GSI fit implies (m_b, s, a follow GSI), each with the standard error
// propagated from GSI's (fitting::propagated_std_err).
struct GsiEnvelope {
  double gsi = 0, gsi_std_err = 0;
  HoekBrown hb;
  double m_b_std_err = 0, s_std_err = 0, a_std_err = 0;
};
GsiEnvelope gsi_envelope(const FitResult& fit, double sigma_ci_MPa, const GsiDef& gsi_def);

// Rock mass with m_b and s free (sigma_ci and a given): "m_b", "s".
FitResult fit_m_b_s(std::span<const TriaxialPoint> points, double sigma_ci_MPa, double a, const FitDef& def = {},
                    std::string_view source = "");

// Only s free ("s"), with held's sigma_ci, m_b and a: the apparent s over a set of points.
FitResult fit_s(std::span<const TriaxialPoint> points, const HoekBrown& held, const FitDef& def = {},
                std::string_view source = "");

// Mohr-Coulomb line in sigma1-sigma3: "c_MPa", "phi_deg".
FitResult fit_mohr_coulomb(std::span<const TriaxialPoint> points, const FitDef& def = {},
                           std::string_view source = "");

// Continuous n-branch Mohr-Coulomb envelope with fitted breakpoints: "ucs_MPa", "phi_<j>_deg",
// "break_<j>_sigma3_MPa". The envelope is not differentiable at its breakpoints, so they are
// first found by a profiled search (for fixed breakpoints the envelope is linear in its other
// parameters: exact linear least squares), over a grid then GSL's simplex; a final joint Ceres
// fit from there gives the standard errors of all parameters, breakpoints included.
struct PiecewiseFit {
  FitResult fit;
  PiecewiseMohrCoulomb envelope;
};
PiecewiseFit fit_piecewise_mohr_coulomb(std::span<const TriaxialPoint> points, std::size_t n_branches,
                                        const FitDef& def = {}, std::string_view source = "");

}  // namespace gbmlab::rockmass
