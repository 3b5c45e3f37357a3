#pragma once
// Particles as a structure of arrays. Per-particle state the step reads and writes every cycle
// (position, velocity, spin, force) is kept apart from the properties it only reads (radius,
// inverse mass) and from set-up data (kind, prescribed velocity). SI units.
#include <cstdint>
#include <vector>

namespace gbmlab::dem {

enum class ParticleKind : std::uint8_t {
  free,      // integrated
  fixed,     // never moves
  velocity,  // moves and spins at its prescribed velocity (until prescribed again)
};

struct ParticleStore {
  // hot: read and written every step
  std::vector<double> x, y;    // [m]
  std::vector<double> vx, vy;  // [m/s] at the last half step
  std::vector<double> w;       // spin [rad/s]
  std::vector<double> fx, fy;  // contact force sum [N]
  std::vector<double> m;       // contact moment sum [N m]
  // read-only in the step
  std::vector<double> radius;       // [m]
  std::vector<double> inv_mass;     // [1/kg] 0 for fixed and velocity-controlled particles
  std::vector<double> inv_inertia;  // [1/(kg m^2)]
  std::vector<double> applied_fx, applied_fy;  // [N]
  // set-up
  std::vector<double> mass, inertia;  // [kg], [kg m^2]
  std::vector<ParticleKind> kind;
  std::vector<double> prescribed_vx, prescribed_vy;  // [m/s]
  std::vector<double> prescribed_w;                  // [rad/s]

  std::size_t size() const { return x.size(); }
};

}  // namespace gbmlab::dem
