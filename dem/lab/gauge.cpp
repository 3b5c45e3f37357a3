#include "dem/lab/gauge.hpp"

#include <cmath>

namespace gbmlab::dem {

StrainGauge place_gauge(const ParticleStore& p, double x0, double y0, double x1, double y1) {
  const double x_mid = 0.5 * (x0 + x1), y_mid = 0.5 * (y0 + y1);
  const double half_width = 0.4 * (x1 - x0), half_height = (y1 - y0) / 6;
  StrainGauge g;
  for (std::uint32_t q = 0; q < p.size(); ++q)
    if (p.kind[q] == ParticleKind::free && std::abs(p.x[q] - x_mid) < half_width && std::abs(p.y[q] - y_mid) < half_height) {
      g.particle.push_back(q);
      g.x0.push_back(p.x[q]), g.y0.push_back(p.y[q]);
    }
  return g;
}

GaugeStrain read_gauge(const StrainGauge& g, const ParticleStore& p) {
  const auto n = static_cast<double>(g.particle.size());
  if (g.particle.size() < 2) return {};
  double mx = 0, my = 0, mu = 0, mv = 0;
  for (std::size_t k = 0; k < g.particle.size(); ++k) {
    mx += g.x0[k], my += g.y0[k];
    mu += p.x[g.particle[k]] - g.x0[k], mv += p.y[g.particle[k]] - g.y0[k];
  }
  mx /= n, my /= n, mu /= n, mv /= n;
  double sxu = 0, sxx = 0, syv = 0, syy = 0;
  for (std::size_t k = 0; k < g.particle.size(); ++k) {
    const double dx = g.x0[k] - mx, dy = g.y0[k] - my;
    sxu += dx * (p.x[g.particle[k]] - g.x0[k] - mu), sxx += dx * dx;
    syv += dy * (p.y[g.particle[k]] - g.y0[k] - mv), syy += dy * dy;
  }
  return {syy > 0 ? -syv / syy : 0, sxx > 0 ? -sxu / sxx : 0};
}

}  // namespace gbmlab::dem
