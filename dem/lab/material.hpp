#pragma once
// A grain-based material: base particles, the contact and parallel-bond properties inside grains,
// the smooth-joint properties of grain boundaries, the grain sizes and the default specimen size.
// Read from TOML (data/dem/*.toml: Bahrani et al.'s Tables 1-2 as marble_intact.toml and
// marble_granulated.toml), every key with its unit; unknown keys are errors.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dem/engine/world.hpp"

namespace gbmlab::dem {

struct JointMaterial {
  double stiffness_factor = 1;  // x inherited (k_n/A + k_pb) [-]
  double sigma_b = 0;           // [Pa]
  double cohesion = 0;          // [Pa]
  double phi_b_deg = 0;         // bond friction angle, also the sliding friction tan(phi_b) unless mu is given [deg]
  // Sliding friction of unbonded boundaries (PFC's sj_fric), when it differs from tan(phi_b): the
  // bonded strength's angle and the residual sliding are then two properties [-].
  std::optional<double> mu;
  double psi_deg = 0;           // dilation [deg]
  bool coulomb_bond = true;     // bonded shear strength C_b + sigma tan(phi_b); false: C_b alone (PFC 4 sj_sstrength)
  // Rough boundaries (Patton with wear): once unbonded they slide at phi_r + i instead of phi_b
  // (smooth_joint.roughness = { phi_r_deg (default phi_b_deg), i_deg, sigma_T_Pa, u_c_m }).
  std::optional<RoughnessDef> roughness;
  double damage_fraction = 0;   // grain boundaries left unbonded before the test (heating damage) [-]
  // Their initial opening (none is open when damage_fraction is 0): a damaged boundary carries
  // nothing until closed by it, so the specimen is soft until the load (or the confinement) has
  // closed the cracks the heating opened [m].
  double aperture = 0;
  // PFC's large-strain smooth joints (sj_large): an unbonded boundary that opens is deleted, and
  // its particles, touching again, meet as ordinary contacts (contacts.mu). Default: kept for ever.
  bool large_strain = false;
};

struct MaterialDef {
  std::string file;             // the TOML file, with its overrides
  double R_min = 0;             // [m]
  double R_ratio = 1.66;        // R_max / R_min [-]
  double density = 2700;        // [kg/m^3]
  LinearDef contact;            // linear part of every particle contact
  // The contact modulus the packing is made with (contacts.genesis_E_c_Pa, default E_c_Pa) [Pa]:
  // a material calibrated on E_c keeps the packings its calibration ran on.
  double genesis_E_c = 0;
  StiffnessConvention convention = StiffnessConvention::pfc4;
  BondDef bond;                 // parallel bonds inside grains
  double weibull_modulus = 0;   // > 0: each bond's strengths x a Weibull factor of mean 1 (heterogeneous grains) [-]
  JointMaterial joint;          // smooth joints on grain boundaries
  std::vector<double> grain_diameters;  // [m]
  std::vector<double> grain_fractions;  // [-] sum 1
  bool split_by_number = true;          // fractions by number (else by area)
  double width = 0.02, height = 0.05;   // default specimen [m]

  double R_max() const { return R_min * R_ratio; }
};

// Throws InputError naming file, line and key. Each override "table.key=value" (a TOML value:
// `grains.split="area"`, `smooth_joint.phi_b_deg=55`) replaces or adds that key before the checks,
// so a variant is one command-line switch, not a copied file; MaterialDef::file then records the
// overrides ("marble.toml [grains.split=\"area\"]"), and so does every summary that names it.
MaterialDef load_material(const std::filesystem::path& path, const std::vector<std::string>& overrides = {});
MaterialDef parse_material(const std::string& text, const std::string& label, const std::vector<std::string>& overrides = {});
// The material file's TOML with the overrides applied (a calibrated material to ship).
std::string material_toml(const std::filesystem::path& path, const std::vector<std::string>& overrides);

// The number a key ("smooth_joint.c_b_Pa") holds after the overrides; none when the key is absent
// or not a number (the starting value of a free key).
std::optional<double> material_number(const std::filesystem::path& path, const std::vector<std::string>& overrides,
                                      const std::string& key);

// The joint definition a grain-boundary pair (radii R_A, R_B) gets: stiffness inherited from the
// linear contact and parallel bond it replaces, times the material's factor (Bahrani et al. 3.4).
JointDef grain_boundary_joint(const MaterialDef& m, double R_A, double R_B, double thickness, double nx, double ny);

}  // namespace gbmlab::dem
