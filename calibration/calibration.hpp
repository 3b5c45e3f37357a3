#pragma once
// Automated calibration of a grain-based material's micro-properties to lab macro-properties:
// Bahrani et al.'s four-step, three-loop hand calibration (their section 3.3) as one budgeted,
// derivative-free search.
//
//   1. targets: lab macro-properties with their tolerance (E, sigma_t, UCS, sigma1 at given
//      sigma3; optionally nu and the crack-initiation ratio), read from a lab CSV;
//   2. free keys: material TOML keys with bounds (two keys tied to one value with '+');
//   3. a Sobol design over the (log-)box, every point a suite of virtual tests on the same
//      specimens (common random numbers: the response is then smooth in the parameters);
//   4. a Gaussian-process surrogate of every target; each round evaluates the point the surrogate
//      says meets the targets best and the point it knows least about, until one evaluated point
//      meets every target within its tolerance or the budget is spent;
//   5. the best point confirmed on other seeds (optionally another specimen size);
//   6. what is not unique, reported: every evaluated point within tolerance, the box of points the
//      surrogate finds consistent with the targets, and the sensitivities of every target to
//      every key at the result.
//
// Every test of every evaluation is a folder with its summary.json (written last, atomically):
// an interrupted calibration rerun with the same command recomputes the same points and keeps
// every finished test. A kept specimen or test of another size or seed is refused (InputError),
// never mixed in; the confirmation's folder names its size, so it may be rerun at another
// (--confirm-size-mm) into the same output. Tests run through the ensemble runner (cores here,
// ranks under mpirun).
#include <atomic>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dem/lab/lab.hpp"
#include "dem/lab/material.hpp"
#include "rockmass/lab_data.hpp"

namespace gbmlab::calibration {

// A macro-property to reach.
struct Target {
  std::string name;        // E_GPa | sigma_t_MPa | UCS_MPa | nu | ci_ratio | sigma1_MPa@<sigma3>
  double value = 0;
  double tolerance = 0;    // met when |simulated - value| <= tolerance
  double sigma3_MPa = 0;   // for sigma1 targets
  std::string source;      // file:line or "--target"
  bool reported = false;   // measured and reported, not searched for (the granulated E: no search has come near it)
};

struct TargetDef {
  double relative_tolerance = 0.05;          // of UCS, E, sigma1 (the paper's calibration aim)
  double tension_tolerance = 0.10;           // of sigma_t (tension tests scatter more)
  std::size_t max_confinements = 3;          // sigma1 targets: at most this many sigma3 levels, spread over the file's
  bool confined = true;                      // include the triaxial rows at all
  std::map<std::string, double> extra;       // nu=0.3, ci_ratio=0.4 (relative_tolerance applies)
  bool modulus_is_target = true;             // false: E is measured and reported only
};

// Targets from a lab CSV (the shipped wombeyan files work as they are): tension rows -> sigma_t,
// ucs rows -> UCS and E (E_GPa), triaxial rows -> sigma1 at their sigma3. InputError naming the
// file for a target the DEM cannot produce (a non-positive modulus or strength).
std::vector<Target> read_targets(const std::filesystem::path& file, const TargetDef& def = {});

// A free micro-property: one TOML key, or several tied to one value ("contacts.E_c_Pa+parallel_bond.E_bar_Pa").
struct FreeKey {
  std::vector<std::string> keys;
  double lower = 0, upper = 0;
  bool log_scale = false;  // bounds a decade or more apart
  // When set, the assignments a value makes (a key whose TOML value is not the number itself,
  // e.g. grains.fractions=[f, 1 - f]); else every key = the value.
  std::function<std::vector<std::string>(double)> assign;
  std::string label() const;
  std::vector<std::string> assignments(double value) const;
  // A key that changes the packing or the grains: every point then needs its own specimens.
  bool changes_specimen() const;
};

// "KEY[+KEY...]=LOWER:UPPER". Checked against the material: every key must exist and both bounds
// must be valid values of it (InputError naming the key before any run).
FreeKey parse_free_key(const std::string& text, const std::filesystem::path& material,
                       const std::vector<std::string>& base_overrides);

// The folder of the test a target is measured in: tension | ucs | biaxial_<sigma3>MPa.
std::string test_name(const Target& t);

// The paper's steps as presets: their free keys and which targets they take.
struct Step {
  std::string name;                 // intact | granulated
  std::vector<std::string> free;    // default free keys
  bool confined = true;             // confined targets by default
  double relative_tolerance = 0.05; // of UCS, E and sigma1
  bool modulus_is_target = true;    // granulated: E reported against the lab's, not searched (the step 3)
};
Step preset(const std::string& name);

struct CalibrationDef {
  std::filesystem::path material;
  std::vector<std::string> overrides;        // --set, applied before the free keys
  std::vector<FreeKey> free;
  std::vector<Target> targets;
  std::size_t budget = 24;                   // evaluations (design + refinement)
  std::size_t design = 0;                    // design points; 0: max(2 d + 2, 6)
  double width = 0.01, height = 0.025;       // search specimens [m]
  unsigned seeds = 1;                        // search seeds (common to every point)
  unsigned confirm_seeds = 3;                // other seeds for the confirmation
  double confirm_width = 0, confirm_height = 0;  // 0: the search size
  int jobs = 0;                              // tests at a time (0: the cores)
  dem::Confinement confinement = dem::Confinement::walls;  // of the biaxial tests (dem/lab/lab.hpp)
  // A compression test still hardening at the strain limit (a ductile specimen): true reads its
  // strength there, the largest stress within the limit, as a lab does; false fails the point.
  bool strength_at_strain_limit = false;
  // Every test also writes the data of its crack picture beside summary.json (grains.dat and
  // cracks.dat, dem/lab/lab_output.hpp); a kept test without them runs again.
  bool crack_data = false;
  std::filesystem::path out;
  const std::atomic<bool>* stop = nullptr;
  std::function<void(const std::string&)> log;
};

struct Evaluation {
  std::size_t index = 0;
  std::string kind;                          // design | exploit | explore | confirm
  std::vector<double> values;                // free-key values
  std::map<std::string, double> responses;   // target name -> mean over seeds
  std::map<std::string, double> spread;      // sample sd over seeds (0 with one)
  std::map<std::string, std::vector<double>> by_seed;  // per seed, in seed order (their covariances)
  double worst = 0;                          // max |response - target| / tolerance
  double objective = 0;                      // sum ((response - target) / tolerance)^2
  bool ok = true;
  std::string error;                         // a failed run (instability) is recorded, not fatal
  std::size_t at_strain_limit = 0;           // tests whose strength is read at the strain limit
};

struct KeyRange {
  double lower = 0, upper = 0;               // over the parameter vectors consistent with the targets
  std::size_t n = 0;
};

struct Calibration {
  CalibrationDef def;
  std::vector<Evaluation> evaluations;       // search, in order
  std::optional<std::size_t> best;           // index into evaluations
  bool met = false;                          // the best search point meets every target
  Evaluation confirmation;                   // the best point on the confirmation seeds
  bool confirmed = false;                    // ... and it meets them too
  std::vector<KeyRange> consistent;          // per free key
  std::vector<std::size_t> within_tolerance; // evaluated points that meet every target
  std::map<std::string, std::vector<double>> sensitivity;  // target -> d ln(response) / d ln(key) per key at the result
  std::vector<std::string> overrides;        // the calibrated values as --set assignments
  double wall_seconds = 0;
};

// The suites of some points, as the search runs them (other workflows reuse it: the DEM diagnosis):
// every test the targets need on seeds [first_seed, first_seed + n_seeds), the free keys at the
// point's values on top of def.overrides, in def.out/evaluations/<kind><index>/; specimens made
// once in def.out/specimens/ (per point when a free key changes the specimen). Finished tests are
// kept; a failed run makes its evaluation ok = false with the error.
std::vector<Evaluation> evaluate_points(const CalibrationDef& def, const std::vector<std::vector<double>>& points,
                                        std::size_t first_index, const std::string& kind, unsigned first_seed,
                                        unsigned n_seeds);

// Throws InputError for a budget below the design size, no free key, no target, or a target the
// tests cannot measure; every DEM failure inside is an evaluation with ok = false.
Calibration calibrate(const CalibrationDef& def);

// Outputs in def.out: calibration.json, evaluations.csv, sensitivity.csv|md, calibration.md,
// convergence.gp and .dat (the caller runs gnuplot for convergence.png), calibrated.toml.
void write_calibration(const Calibration& c);

}  // namespace gbmlab::calibration
