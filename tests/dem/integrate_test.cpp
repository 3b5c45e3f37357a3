// The integration eight free particles at a time (dem/engine/integrate.cpp) against the particle
// by particle reference: the same bits, with fixed and velocity-controlled particles among them,
// velocities of either sign and zero, and a short last block.
#include <doctest/doctest.h>

#include <cstring>
#include <random>
#include <vector>

#include "dem/engine/integrate.hpp"
#include "dem/engine/lanes.hpp"
#include "fixtures.hpp"

using namespace gbmlab::dem;
using namespace gbmlab::dem::testing;

namespace {

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

TEST_CASE("integration lanes: eight free particles at a time give the particle-by-particle bits, damping included") {
  World w;
  const std::size_t n = 5 * kLanes + 3;  // a short last block
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t q = 0; q < n; ++q) add_particle(w, 1e-3 * static_cast<double>(q), 1e-4 * u(rng), 2e-4 * (1.2 + u(rng)), kDensity);
  fix_particle(w, 3);                    // block 0 holds a fixed particle
  prescribe_velocity(w, 12, 0.1, -0.2);  // and block 1 a velocity-controlled one
  auto& p = w.particles;
  for (std::size_t q = 0; q < n; ++q) {
    p.fx[q] = 10 * u(rng), p.fy[q] = 10 * u(rng), p.m[q] = 1e-3 * u(rng);
    p.applied_fx[q] = q % 4 == 0 ? 2 * u(rng) : 0.0;
    p.vx[q] = q % 5 == 0 ? 0.0 : u(rng);  // sign(0) = 0: no damping on that axis
    p.vy[q] = q % 7 == 0 ? -0.0 : u(rng);
    p.w[q] = 100 * u(rng);
  }
  ParticleStore rows = p, lanes = p;
  const double dt = 1e-6, alpha = 0.7;
  for (std::size_t q = 0; q < n; ++q) integrate_particle(rows, q, dt, alpha);
  integrate_particles(lanes, dt, alpha);
  if (!lanes_available()) MESSAGE("this CPU has no AVX-512: both sides ran particle by particle");

  CHECK(rows.x[3] == p.x[3]);         // fixed: not moved
  CHECK(rows.vx[12] == 0.1);          // prescribed
  CHECK(rows.vx[20] != p.vx[20]);     // free: accelerated
  CHECK(same_bits(rows.x, lanes.x));
  CHECK(same_bits(rows.y, lanes.y));
  CHECK(same_bits(rows.vx, lanes.vx));
  CHECK(same_bits(rows.vy, lanes.vy));
  CHECK(same_bits(rows.w, lanes.w));
}
