#pragma once
// Stress-controlled walls (spec 5.4, PFC "wall servo"): before each step the wall is given the
// velocity along its inward normal that closes the gap between the measured and the target
// force, v = G (e + beta sum e), e = P_target - P, G = alpha / (K_c dt), K_c the summed normal
// stiffness of the wall's touching contacts, |v| dt <= max_step. The target is a stress times
// the loaded length times t. PFC's servo is the proportional part; a specimen that dilates at a
// steady rate (a biaxial test) leaves it a steady error of v K_c dt / alpha (about 2 % at 0.05
// m/s), which the small integral part (beta per step) removes.
#include <cstdint>
#include <vector>

#include "dem/engine/world.hpp"

namespace gbmlab::dem {

struct ServoWall {
  std::uint32_t wall = 0;
  double nx = 0, ny = 0;    // inward normal (towards the specimen), unit
  double stress = 0;        // target normal stress [Pa], compression positive
  double length = 0;        // loaded length [m]; updated by the caller as the specimen deforms
  double alpha = 0.5;       // relaxation (gain) factor [-]
  double max_step = 1e-7;   // largest wall travel per step [m] (a per-step limit works in scaled time too)
  double beta = 0.0;        // integral gain per step [-]; 0: PFC's proportional servo
  double integral = 0;      // state: summed force error [N]
};

// Normal compressive force the particles exert on a wall [N] (>= 0 in compression).
double wall_normal_force(const World& w, const ServoWall& s);
// Sets every servo wall's velocity for the next step.
void apply_servo(World& w, std::vector<ServoWall>& servos);
// Relative error of the worst servo against its target stress.
double servo_error(const World& w, const std::vector<ServoWall>& servos);

}  // namespace gbmlab::dem
