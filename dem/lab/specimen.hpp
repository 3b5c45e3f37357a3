#pragma once
// A grain-based specimen (spec 4.3): the base packing, its grain structure and which particle
// pairs are bonded, inside a grain (parallel bond) or across a grain boundary (smooth joint with
// the boundary's normal). Geometry only: build_world applies a material, so the intact and the
// granulated marble share one specimen and differ only in their smooth joints (Bahrani et al.).
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "dem/lab/genesis.hpp"
#include "dem/lab/grains.hpp"
#include "dem/lab/material.hpp"

namespace gbmlab::dem {

struct SpecimenDef {
  double width = 0.02, height = 0.05;  // [m]
  std::uint64_t seed = 1;
  double bond_gap = 1e-3;              // bond pairs with gap <= bond_gap x R_min (spec 2.6) [-]
  double porosity = 0.16;              // target 2D porosity of the packings [-]
  double sigma0 = 0.1e6;               // isotropic genesis stress [Pa]
  const std::atomic<bool>* stop = nullptr;  // set: genesis ends with Interrupted
};

struct BondedPair {
  std::uint32_t i = 0, j = 0;
  bool boundary = false;               // across a grain boundary: a smooth joint
  double nx = 0, ny = 0;               // boundary normal from i's grain to j's (boundary only)
};

struct Specimen {
  SpecimenDef def;
  std::string material_file;           // the material that made the packing
  std::vector<double> x, y, r;         // particles, Z-ordered [m]
  std::vector<std::uint32_t> grain;    // grain of each particle
  GrainStructure grains;
  std::vector<BondedPair> bonds;
  double porosity = 0;                 // of the base packing in its box [-]
  std::size_t floaters = 0;
  std::size_t escaped = 0;             // disks the two geneses (grains, particles) dropped outside the box
  std::int64_t genesis_steps = 0;
};

// What a specimen will cost before it is made: the particles its base packing needs and the
// memory of the specimen and its tests (about 2 kB a particle with its contacts and buffers).
struct SpecimenEstimate {
  double particles = 0;
  double bytes = 0;
};
SpecimenEstimate estimate_specimen(const MaterialDef& material, const SpecimenDef& def);

// Refuses (InputError naming --size-mm, with the estimate) a specimen that needs more memory than
// the machine has free; reports a large one through progress before the long genesis starts.
Specimen make_specimen(const MaterialDef& material, const SpecimenDef& def,
                       const std::function<void(const std::string&)>& progress = {});

// The specimen with a material's properties: parallel bonds inside grains, smooth joints on the
// boundaries (inherited stiffness x the material's factor), the material's linear contacts for
// contacts that form later. No walls; velocities zero.
World build_world(const Specimen& s, const MaterialDef& material);

struct SpecimenCounts {
  std::size_t particles = 0, grains = 0, parallel_bonds = 0, smooth_joints = 0;
  double coordination = 0;             // 2 x bonds / particles
};
SpecimenCounts counts(const Specimen& s);

// Files: specimen.json (settings, counts), particles.csv, bonds.csv, grains.csv,
// grain_polygons.csv. Reloadable with load_specimen.
std::vector<std::pair<std::string, std::string>> specimen_files(const Specimen& s);
Specimen load_specimen(const std::filesystem::path& dir);

}  // namespace gbmlab::dem
