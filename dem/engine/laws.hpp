#pragma once
// What every contact law shares: the conventions, the relative motion of a pair over one step
// and the stiffness rules of shared/specs/dem-physics.md (sections 0-3). Each law's own kernel
// lives with its model in dem/engine/models/ (linear.hpp, parallel_bond.hpp, smooth_joint.hpp,
// rough_joint.hpp); every kernel is stateless: one pair at a time, no I/O, no allocation.
//
// Conventions (spec section 0): bodies A and B, contact normal n from A to B, tangent
// t = (-n_y, n_x). Over one step the relative displacement at the contact point gives a normal
// closing increment (positive when the bodies approach), a shear increment (positive when B moves
// along +t relative to A) and a relative rotation (omega_B - omega_A) dt. Compression is positive.
// The force on B is Fn n + Fs t (joint frame for a joint); the force on A is its opposite.
// Every state is returned, never kept by a kernel, so each law can be checked on a single pair
// against its closed form (tests/dem/laws_test.cpp).
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace gbmlab::dem {

enum class BreakMode : std::uint8_t { none, tension, shear };
// A contact's bond: intact, broken (by what), or none (a plain contact, an unbonded joint).
enum class BondState : std::uint8_t { intact, broken_tension, broken_shear, none };

// Relative motion at a contact over one step, in the contact (or joint) frame.
struct Increment {
  double closing = 0;   // [m] normal approach
  double shear = 0;     // [m] tangential slip of B relative to A
  double rotation = 0;  // [rad] omega_B - omega_A, times dt
};

// The geometry of a pair and its motion over one step, in global axes.
struct PairMotion {
  double nx = 1, ny = 0;  // contact normal, A to B
  double gap = 0;         // [m] centre distance minus the radii; < 0 is overlap
  double LA = 0, LB = 0;  // [m] lever arms to the contact point, placed mid-overlap (spec 0)
  double dUx = 0, dUy = 0;  // [m] displacement of B's contact point relative to A's
  double rotation = 0;    // [rad]

  // The increment in a frame with normal (fx, fy): the contact normal, or a joint's normal.
  Increment in_frame(double fx, double fy) const { return {-(dUx * fx + dUy * fy), -dUx * fy + dUy * fx, rotation}; }
  Increment in_contact_frame() const { return in_frame(nx, ny); }
};

// What a contact reads of one particle, packed (one or two cache lines instead of six).
struct Kinematics {
  double x = 0, y = 0;    // [m]
  double vx = 0, vy = 0;  // [m/s]
  double w = 0;           // [rad/s]
  double r = 0;           // [m]
};

inline PairMotion pair_motion(const Kinematics& A, const Kinematics& B, double dt) {
  PairMotion m;
  const double dx = B.x - A.x, dy = B.y - A.y;
  const double d = std::sqrt(dx * dx + dy * dy);
  m.nx = d > 0 ? dx / d : 1.0, m.ny = d > 0 ? dy / d : 0.0;
  m.gap = d - A.r - B.r;
  m.LA = A.r + 0.5 * m.gap, m.LB = B.r + 0.5 * m.gap;
  m.dUx = (B.vx + B.w * m.LB * m.ny - (A.vx - A.w * m.LA * m.ny)) * dt;
  m.dUy = (B.vy - B.w * m.LB * m.nx - (A.vy + A.w * m.LA * m.nx)) * dt;
  m.rotation = (B.w - A.w) * dt;
  return m;
}

// ---------------------------------------------------------------- stiffness rules (spec 1.2-1.3, 2.2, 3.4)
enum class StiffnessConvention : std::uint8_t { pfc4, pfc5 };

// Linear contact normal stiffness from the effective modulus E_c [Pa] (2D, thickness t):
// pfc4: two balls of 2 t E_c in series -> t E_c for any radii;
// pfc5: A E/L with A = 2 r_min t, L = R_A + R_B.
inline double linear_kn(StiffnessConvention c, double E_c, double R_A, double R_B, double t) {
  if (c == StiffnessConvention::pfc4) return t * E_c;
  return 2 * std::min(R_A, R_B) * t * E_c / (R_A + R_B);
}
// Ball-wall contact: pfc5 takes r = L = R (2 t E_c); pfc4 takes the ball's own 2 t E_c.
inline double linear_kn_wall(double E_c, double t) { return 2 * t * E_c; }

// Parallel-bond normal stiffness per area, the same in PFC4 and PFC5: E_bar / (R_A + R_B).
inline double bond_kn(double E_bar, double R_A, double R_B) { return E_bar / (R_A + R_B); }

}  // namespace gbmlab::dem
