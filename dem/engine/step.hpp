#pragma once
// Advancing a World in time. One cycle is a fixed sequence of stages, each a plain loop over
// particles or contacts:
//
//   integrate          forces -> velocities (Cundall local damping) -> positions; walls move
//   rebuild_if_needed  cell list + merge when anything moved more than half the Verlet skin;
//                      new critical timestep
//   contact_forces     every contact from its increment (relative velocity x dt at the contact
//                      point), one output slot per contact: no shared writes, any thread count
//   wall_forces        ball-wall contacts, likewise
//   sum_forces         per particle, over its contacts in a fixed order (deterministic)
//   collect_breaks     bond and joint failures become BreakEvents, in contact order
//
// Central difference (leapfrog): velocities live at half steps, so the increment a contact sees
// is exactly the motion of the step just taken. The same input and thread count give the same
// bits, and so do different thread counts (tests/dem/determinism_test.cpp).
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem/engine/world.hpp"

namespace gbmlab::dem {

// A run that went wrong numerically: NaN, a particle moving a large fraction of its radius in one
// step (blow-up), or a fixed timestep above the critical one.
class SimulationError : public std::runtime_error {
public:
  SimulationError(std::int64_t step, const std::string& why);
  std::int64_t step() const { return step_; }

private:
  std::int64_t step_;
};

// Validates the settings, builds neighbours, sets or checks the timestep and computes the forces
// of the initial positions. Throws InputError for bad settings (e.g. WorldDef::dt above critical,
// naming the particle that sets the limit). Called by step() when needed.
void prepare(World& w);

void step(World& w);
void run(World& w, std::int64_t steps);

// Conservative estimate (spec 1.6): min over particles of sqrt(m / k_tran) and sqrt(I / k_rot)
// with the stiffness sums of all its contacts; infinite with no contacts. particle receives the
// particle that sets it.
double critical_timestep(const World& w, std::uint32_t* particle = nullptr);
// Per particle: sum of translational and rotational stiffness of its contacts, bonds, joints and
// walls (spec 1.6), the basis of the critical timestep and of density scaling.
void stiffness_sums(const World& w, std::vector<double>& k_tran, std::vector<double>& k_rot);

struct Energy {
  double kinetic = 0;  // [J] with half-step velocities
  double strain = 0;   // [J] stored in contacts, bonds, joints and wall contacts
};
Energy energy(const World& w);

// FNV-1a over the whole dynamic state: step, time, particle positions, velocities and spins; every
// contact's pair, model, bond state, forces, bond loads and joint gap; walls and wall contacts; the
// break events. Equal hashes, equal states (the golden tests pin it).
std::uint64_t state_hash(const World& w);

// Velocity (m/s) a wall moves at; may be changed between steps (servo control).
void set_wall_velocity(World& w, std::uint32_t wall, double vx, double vy);

}  // namespace gbmlab::dem
