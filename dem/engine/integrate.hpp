#pragma once
// The particles' motion over one step (spec 1.5): the force sums, less the local non-viscous
// damping, accelerate the free particles; velocity-controlled ones take their prescribed
// velocity; fixed ones stay. Then every moving particle is displaced by its velocity times dt.
#include <cstddef>

#include "dem/engine/particles.hpp"

namespace gbmlab::dem {

// Every particle, in blocks of eight (an `omp parallel for`): a block of free particles by
// integrate_free_lanes where the CPU has AVX-512, every other particle by integrate_particle.
void integrate_particles(ParticleStore& p, double dt, double alpha);

// One particle: the reference.
void integrate_particle(ParticleStore& p, std::size_t q, double dt, double alpha);
// The eight free particles from q on, AVX-512 (only where lanes_available()): integrate_particle's
// operations in its order on contiguous columns, so the same bits.
void integrate_free_lanes(ParticleStore& p, std::size_t q, double dt, double alpha);

}  // namespace gbmlab::dem
