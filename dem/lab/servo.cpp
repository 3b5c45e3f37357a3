#include "dem/lab/servo.hpp"

#include <algorithm>
#include <cmath>

#include "dem/engine/step.hpp"

namespace gbmlab::dem {

double wall_normal_force(const World& w, const ServoWall& s) {
  return -(w.walls.fx[s.wall] * s.nx + w.walls.fy[s.wall] * s.ny);
}

void apply_servo(World& w, std::vector<ServoWall>& servos) {
  const auto& wc = w.wall_contacts;
  for (auto& s : servos) {
    double Kc = 0;
    for (std::size_t k = 0; k < wc.size(); ++k)
      if (wc.wall[k] == s.wall && wc.Fn[k] > 0) Kc += w.walls.kn[s.wall];
    const double target = s.stress * s.length * w.def.thickness;
    const double P = wall_normal_force(w, s);
    // With nothing touching, approach at the speed limit.
    const double v_max = s.max_step / w.dt;
    const double e = target - P;
    if (Kc > 0) s.integral += e;
    const double v = Kc > 0 ? s.alpha / (Kc * w.dt) * (e + s.beta * s.integral) : (target > P ? v_max : -v_max);
    const double clamped = std::clamp(v, -v_max, v_max);
    set_wall_velocity(w, s.wall, clamped * s.nx, clamped * s.ny);
  }
}

double servo_error(const World& w, const std::vector<ServoWall>& servos) {
  double worst = 0;
  for (const auto& s : servos) {
    const double target = s.stress * s.length * w.def.thickness;
    if (target > 0) worst = std::max(worst, std::abs(wall_normal_force(w, s) - target) / target);
  }
  return worst;
}

}  // namespace gbmlab::dem
