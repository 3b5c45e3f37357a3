#include "rockmass/hoek_brown_3d.hpp"

#include <cmath>

#include "fitting/roots.hpp"

namespace gbmlab::rockmass {

double zhang_zhu_excess_MPa(const HoekBrown& hb, double s1, double s2, double s3) {
  const double q = std::sqrt(0.5 * ((s1 - s2) * (s1 - s2) + (s2 - s3) * (s2 - s3) + (s3 - s1) * (s3 - s1)));  // 3 tau_oct / sqrt 2
  const double sc = hb.sigma_ci_MPa;
  return std::pow(q, 1 / hb.a) / std::pow(sc, 1 / hb.a - 1) + 0.5 * hb.m_b * q - 0.5 * hb.m_b * (s1 + s3) - hb.s * sc;
}

double sigma1_zhang_zhu_MPa(const HoekBrown& hb, double s2, double s3) {
  auto f = [&](double s1) { return zhang_zhu_excess_MPa(hb, s1, s2, s3); };
  if (f(s2) >= 0) return s2;
  // The conventional strength at sigma3 bounds the push sigma2 gives: a few times it brackets.
  double hi = s2 + std::max(hb.sigma_ci_MPa, 1.0);
  for (int k = 0; k < 60 && f(hi) < 0; ++k) hi = s2 + 2 * (hi - s2);
  const auto root = fitting::find_root(f, s2, hi);
  return root.converged ? root.x : std::nan("");
}

double sigma1_extension_zhang_zhu_MPa(const HoekBrown& hb, double s3) {
  auto f = [&](double s) { return zhang_zhu_excess_MPa(hb, s, s, s3); };
  double hi = s3 + std::max(hb.sigma_ci_MPa, 1.0);
  for (int k = 0; k < 60 && f(hi) < 0; ++k) hi = s3 + 2 * (hi - s3);
  const auto root = fitting::find_root(f, s3, hi);
  return root.converged ? root.x : std::nan("");
}

double sigma1_zhang_zhu_row_MPa(const HoekBrown& hb, double s1_measured, double s2, double s3) {
  if (s2 > s3 && s2 == s1_measured) return sigma1_extension_zhang_zhu_MPa(hb, s3);
  return sigma1_zhang_zhu_MPa(hb, s2, s3);
}

}  // namespace gbmlab::rockmass
