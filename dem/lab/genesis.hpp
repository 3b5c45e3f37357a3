#pragma once
// Material genesis (Potyondy & Cundall 2004, spec 4.1): a dense, isotropically stressed packing
// of disks in a rectangle. Disks are placed at random at half size in a frictionless walled
// box, grown to full size, brought down to a low isotropic stress sigma0 by scaling all radii
// together from above (P&C04's method; the walls stay put, so the porosity is the box's; coming
// from above keeps the packing jammed), and floaters (fewer than three contacts) are grown in
// small steps toward three neighbours while the stress stays below 50 sigma0; all quasi-static,
// with density scaling. A disk that left the box is dropped; more than 3 such disks that are also
// over 1 % of the packing are a NumericalFailure.
// Seeded and deterministic (same seed and thread count, same packing).
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dem/engine/world.hpp"

namespace gbmlab::dem {

struct PackingDef {
  double width = 0.02, height = 0.05;  // box [m]
  double porosity = 0.16;              // 2D porosity that sets the disk count (P&C04) [-]
  double sigma0 = 0.1e6;               // isotropic stress installed [Pa]
  double E_c = 60e9, kratio = 2.5;     // packing contacts [Pa], [-]
  StiffnessConvention convention = StiffnessConvention::pfc4;
  double density = 2700;               // [kg/m^3] (inertia is scaled anyway)
  int growth_stages = 10, stage_steps = 400, relax_steps = 2000;
  int floater_passes = 40;
  double floater_fraction = 0.01;      // stop enlarging floaters below this share [-]
  double floater_stress_cap = 50;      // ... or once the mean stress passes this x sigma0 [-]
  std::uint64_t seed = 1;
  const std::atomic<bool>* stop = nullptr;  // set: genesis ends with Interrupted at its next stage
};

struct Packing {
  std::vector<double> x, y, r;         // [m]
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // the box after stress installation [m]
  double sigma_xx = 0, sigma_yy = 0;   // wall stresses reached [Pa]
  double sigma_mean = 0;               // mean contact stress (Love) [Pa]
  std::size_t floaters = 0;            // particles left with fewer than three contacts
  std::size_t escaped = 0;             // disks that left the box during genesis, dropped
  std::int64_t steps = 0;
};

// Radii to place: drawn from `draw` until their area reaches (1 - porosity) W H.
Packing pack_disks(const PackingDef& def, const std::function<double(std::uint64_t& state)>& draw,
                   const std::function<void(const std::string&)>& progress = {});

// Uniform radii in [r_min, r_max]; a fixed set of sizes with number fractions.
std::function<double(std::uint64_t&)> uniform_radius(double r_min, double r_max);
std::function<double(std::uint64_t&)> discrete_radius(std::vector<double> radii, std::vector<double> number_fractions);

// Active contacts per particle (touching disks and walls).
std::vector<int> contact_counts(const World& w);

// splitmix64: the one seeded generator of genesis (portable, unlike the standard distributions).
double uniform01(std::uint64_t& state);

}  // namespace gbmlab::dem
