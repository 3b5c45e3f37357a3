#pragma once
// The intermediate principal stress: Zhang & Zhu's (2007) generalized three-dimensional
// Hoek-Brown criterion (Zhang, L. & Zhu, H. (2007) Three-dimensional Hoek-Brown strength
// criterion for rocks. J. Geotech. Geoenviron. Eng. 133(9), 1128-1135),
//
//   (3 tau_oct / sqrt 2)^(1/a) / sigma_ci^(1/a - 1) + (m_b / 2) (3 tau_oct / sqrt 2) - m_b sigma_m2 = s sigma_ci
//   tau_oct = (1/3) sqrt((s1 - s2)^2 + (s2 - s3)^2 + (s3 - s1)^2),  sigma_m2 = (s1 + s3) / 2,
//
// chosen because it keeps Hoek-Brown's own constants (no new parameter), and reduces to it
// exactly under conventional triaxial stress (sigma2 = sigma3: 3 tau_oct / sqrt 2 = s1 - s3).
// Stresses in MPa, compression positive.
#include "rockmass/hoek_brown.hpp"

namespace gbmlab::rockmass {

// The criterion's left minus right side: < 0 inside the envelope, 0 on it.
double zhang_zhu_excess_MPa(const HoekBrown& hb, double sigma1_MPa, double sigma2_MPa, double sigma3_MPa);

// Peak sigma1 at (sigma2, sigma3), sigma3 <= sigma2: the root of the criterion in sigma1 >= sigma2
// (sigma2 itself when the rock already fails with sigma1 = sigma2).
double sigma1_zhang_zhu_MPa(const HoekBrown& hb, double sigma2_MPa, double sigma3_MPa);

// Triaxial extension (sigma1 = sigma2 at failure): the common peak of sigma1 and sigma2 at sigma3.
double sigma1_extension_zhang_zhu_MPa(const HoekBrown& hb, double sigma3_MPa);

// A row's peak sigma1 by the criterion: an extension row (sigma2 = sigma1 measured) by the
// extension strength, any other at its own sigma2.
double sigma1_zhang_zhu_row_MPa(const HoekBrown& hb, double sigma1_measured_MPa, double sigma2_MPa, double sigma3_MPa);

}  // namespace gbmlab::rockmass
