#pragma once
// Small worlds the DEM tests share.
#include <cmath>
#include <random>

#include "dem/engine/step.hpp"
#include "dem/engine/world.hpp"

namespace gbmlab::dem::testing {

inline constexpr double kDensity = 2700;  // [kg/m^3]

// Two disks on the x axis, A at the origin, B at distance RA + RB - overlap.
inline World two_disks(double RA, double RB, double overlap = 0) {
  World w;
  add_particle(w, 0, 0, RA, kDensity);
  add_particle(w, RA + RB - overlap, 0, RB, kDensity);
  return w;
}

struct Lattice {
  World world;
  int rows = 0, cols = 0;
  double R = 0;
  std::uint32_t at(int r, int c) const { return static_cast<std::uint32_t>(r * cols + c); }
};

// Triangular lattice of equal disks (spacing 2R; odd rows shifted by R), every touching pair
// joined by a parallel bond with a linear part. radius_jitter > 0 shrinks radii at random
// (seeded), which leaves gaps: those pairs are then bonded at a distance.
inline Lattice bonded_lattice(int rows, int cols, double R, const LinearDef& lin, const BondDef& bond,
                              double radius_jitter = 0, unsigned seed = 1) {
  Lattice L;
  L.rows = rows, L.cols = cols, L.R = R;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(1 - radius_jitter, 1.0);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      add_particle(L.world, 2 * R * c + (r % 2 ? R : 0), std::sqrt(3.0) * R * r, radius_jitter > 0 ? R * u(rng) : R,
                   kDensity);
  auto bond_pair = [&](int r0, int c0, int r1, int c1) {
    if (r1 < 0 || r1 >= rows || c1 < 0 || c1 >= cols) return;
    add_contact<ParallelBond>(L.world, L.at(r0, c0), L.at(r1, c1), {lin, bond});
  };
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      bond_pair(r, c, r, c + 1);
      const int shift = r % 2;  // neighbours in the row above
      bond_pair(r, c, r + 1, c - 1 + shift);
      bond_pair(r, c, r + 1, c + shift);
    }
  return L;
}

}  // namespace gbmlab::dem::testing
