#include "dem/lab/membrane.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "common/error.hpp"

namespace gbmlab::dem {

MembraneLoad apply_membrane(World& w, double sigma3, double y_bottom, double y_top, double strip_height, double t) {
  auto& p = w.particles;
  const double H = y_top - y_bottom;
  if (!(H > 0) || !(strip_height > 0)) throw_input_error("", 0, "membrane", "no height between the platens to load ({} m)", H);
  const auto strips = static_cast<std::uint32_t>(std::max(1.0, std::round(H / strip_height)));
  const double h = H / strips;
  constexpr auto none = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> left(strips, none), right(strips, none);
  std::vector<double> left_x(strips, std::numeric_limits<double>::max()), right_x(strips, -std::numeric_limits<double>::max());
  for (std::uint32_t q = 0; q < p.size(); ++q) {
    if (p.kind[q] != ParticleKind::free) continue;
    p.applied_fx[q] = 0, p.applied_fy[q] = 0;
    if (p.y[q] < y_bottom || p.y[q] >= y_top) continue;  // beyond the platens: a loose particle
    const auto s = std::min(strips - 1, static_cast<std::uint32_t>((p.y[q] - y_bottom) / h));
    if (p.x[q] - p.radius[q] < left_x[s]) left_x[s] = p.x[q] - p.radius[q], left[s] = q;
    if (p.x[q] + p.radius[q] > right_x[s]) right_x[s] = p.x[q] + p.radius[q], right[s] = q;
  }
  const double F = sigma3 * t * h;
  MembraneLoad load{0, 0, strips};
  for (std::uint32_t s = 0; s < strips; ++s) {
    // an empty strip (a gap in a broken specimen), or one particle alone in it, carries nothing
    if (left[s] == none || left[s] == right[s]) continue;
    p.applied_fx[left[s]] += F, load.left += F;
    p.applied_fx[right[s]] -= F, load.right += F;
  }
  return load;
}

}  // namespace gbmlab::dem
