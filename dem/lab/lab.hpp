#pragma once
// Virtual laboratory tests on a specimen world (spec 5): direct tension, uniaxial compression
// (UCS) and biaxial ("triaxial" in 2D) compression with servo-controlled lateral walls or a
// flexible membrane.
// Real density, automatic timestep, local damping; platens (or grips) move at a fixed or an
// adaptive speed after a short ramp; the test stops past the peak at a fraction of it (tension 0.5, UCS 0.8,
// biaxial 0.9, as Bahrani et al.'s Figure 11) or at a strain limit; a test whose peak came faster
// than the specimen's waves allow is run again slower. LabDef holds every setting.
//
// Sign convention: stresses and strains compression positive; axial is y. Biaxial strains and
// the deviator count from the end of the isotropic stage. A tension test reports its tensile
// stress as a negative axial stress.
#include <array>
#include <atomic>
#include <filesystem>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "dem/engine/world.hpp"

namespace gbmlab::dem {

enum class LabTest { tension, ucs, biaxial };
// fixed: the platens move at platen_velocity throughout. adaptive: as fast as the specimen stays
// quasi-static by a measured criterion (PFC's unbalanced-force ratio), between platen_velocity
// and fast_factor times it (see LabDef).
enum class Loading { fixed, adaptive };
// How a biaxial test confines its specimen: two rigid servo walls (PFC's standard), or a flexible
// membrane, sigma3 as forces on the outermost particles (membrane.hpp).
enum class Confinement { walls, membrane };
const char* lab_test_name(LabTest t);
const char* confinement_name(Confinement c);  // "walls" | "membrane", as summaries and options name it

// A virtual test and its settings. Every number the test uses is here, with its unit; the
// defaults are the ones the shipped results were made with.
struct LabDef {
  LabTest test = LabTest::ucs;
  double sigma3 = 0;                  // biaxial confinement [Pa]
  Confinement confinement = Confinement::walls;  // biaxial only
  double membrane_strip = 1.0;        // membrane: strip height, x the mean particle diameter [-]
  // loading
  Loading loading = Loading::adaptive;
  double platen_velocity = 0.0125;    // each platen or grip [m/s]: fixed, the speed; adaptive, the slowest (the
                                      // rate study's reference: 0.025 -> 0.0125 changed the marble UCS by 0.6 %)
  int ramp_steps = 2000;              // steps to reach the first speed
  // adaptive loading: at each record the speed is scaled by sqrt(unbalanced_target / R), R the
  // median unbalanced-force ratio of the last unbalanced_records records (a median: a single
  // crack burst does not slow the test; sustained inertia does), by at most speed_change up or
  // twice that down per record, linearly within a record, and kept between platen_velocity and
  // fast_factor x platen_velocity. The ratio rises with the rate (the 10 x 25 mm intact marble:
  // 2e-4 at 0.0125 m/s, 2e-3 at 0.05) and in brittle failure; granulated specimens stay near
  // 1e-4 even at 0.1 m/s, so they load fast. cracking_factor, when set, caps the speed at that x
  // platen_velocity once the loading has broken a bond (the ratio measures inertia, not the rate
  // of damage). Off by default: at 2 it brings the intact peaks closer to the slow fixed rate
  // (UCS +0.3 % against +1.9 %) for 1.7x the steps, 2.6x at full size and 35 MPa (bench/RESULTS.md).
  double fast_factor = 8;             // [-]
  std::optional<double> cracking_factor;  // [-], in [1, fast_factor]; none: fast_factor
  double unbalanced_target = 5e-4;    // [-]
  int unbalanced_records = 5;
  double speed_change = 0.25;         // [-]
  double strain_limit = 0.02;         // |axial strain| at which the test ends regardless [-]
  // stop rule: past a confirmed peak (a record below post_peak_drop x peak, with cracks by then:
  // a start-up fluctuation is not a peak), stop below stop_fraction x peak
  std::optional<double> stop_fraction;  // [-]; default 0.5 tension, 0.8 UCS, 0.9 biaxial (Bahrani et al. Fig. 11)
  double post_peak_drop = 0.98;       // [-]
  // ... for stop_records records in a row, while the axial strain has grown past the peak's by
  // stop_strain_share of the peak's: a slip burst that recovers is not failure, and near a peak the
  // adaptive loading slows to where 5 records are 2 % of the peak strain (a granulated specimen at
  // 35 MPa stopped so at a 5 MPa slip drop, 0.08 % strain, on its way to a peak of many times that)
  // A compression test waits at least stop_strain_floor of strain past its peak: the share alone
  // is too short for a peak at the start (a 10 x 25 mm UCS test with 80 % of its grain boundaries
  // open peaked at 9e-6 strain while seating, and stopped there at 0.066 MPa).
  int stop_records = 5;
  double stop_strain_share = 0.2;     // [-]
  double stop_strain_floor = 2e-4;    // [-]; compression tests only (tension tests peak below 1e-4 strain)
  double post_peak_floor() const { return test == LabTest::tension ? 0.0 : stop_strain_floor; }  // this test's [-]
  int record_every = 200;             // steps between records
  // boundaries
  double grip_fraction = 0.1;         // tension: grip length as a share of the height [-]
  double platen_overhang = 1.0;       // platens reach this x the width beyond each side [-]
  double lateral_overhang = 0.5;      // lateral walls reach this x the height beyond the platens [-]
  double wall_E_fallback = 1e10;      // wall modulus when the material gives no E_c [Pa]
  // servo (biaxial)
  double servo_alpha = 0.8;           // relaxation factor [-], PFC's default
  double servo_beta = 0.01;           // integral gain per step [-]
  double lateral_speed_factor = 20;   // lateral walls move at most this x the platen velocity [-]: bulging post-peak outruns the platens
  double isotropic_speed_factor = 5;  // platens in the isotropic stage, likewise [-]
  double isotropic_tolerance = 0.01;  // the isotropic stage ends when every wall is within this of sigma3 [-]
  int isotropic_settle_steps = 500;   // ... for this many steps in a row
  std::int64_t isotropic_max_steps = 400000;  // or fails
  // readings
  double crack_initiation_share = 0.01;  // crack initiation: cracks first reach this share of those at the peak [-]
  double damping = 0.7;               // local damping [-]
  // The timestep: this x the critical estimate (spec 1.6), at most sqrt 2 (dem::kMaxSafetyFactor).
  // 0.8 is PFC's; its full-size marble peaks are within 0.1 % (mean of 9) of those at 0.4. At 1.2
  // a UCS test takes 1.5-1.8x fewer steps and a confined one 1.1-1.2x (the adaptive speed changes
  // per record, 200 steps whatever dt), but the peaks come out 1.5 % high (9 of 9 above those at
  // 0.4; bench/RESULTS.md): for screening runs, not for the reported numbers.
  double dt_safety = 0.8;             // [-]
  // Quasi-static check: the wave transits the loading took to the peak, the time the peak strain
  // takes at the peak's speed over a P-wave's crossing, |eps_p| c / (2 v_p) with c = sqrt(E_p / rho),
  // E_p the peak secant and rho the bulk density (LabResult::peak_transits, reported by every test).
  // A tension test peaks at 20-1,000x less strain than a compression test, so at the same speed it
  // sees as many times fewer: the full-size marble at 0.0125 m/s, intact 11 and granulated 0.6,
  // against >= 148 for every compression test of the capped loading; its sigma_t came out 3 % and
  // 23 % high. An adaptive test with fewer than quasi_static_share x quasi_static_transits is run
  // again from its start, once, at the fixed speed that would reach the first run's (the probe's)
  // peak in quasi_static_transits, at least quasi_static_slowest x platen_velocity (the full-size
  // granulated marble needs 1/150). At 60 seed 1's full-size sigma_t is within 1 % of its
  // converged value for both marbles (bench/RESULTS.md). Once, not until the transits are met: a
  // loose specimen's second peak can be a start-up spike at no strain, whose transits say nothing.
  // none: 60 for tension, 0 (off) for compression, whose capped loading already gives >= 148.
  std::optional<double> quasi_static_transits;  // [-]
  double quasi_static_share = 0.8;    // [-]
  double quasi_static_slowest = 1e-3; // [-]
  double transits_required() const {  // this test's [-]
    return quasi_static_transits.value_or(test == LabTest::tension ? 60.0 : 0.0);
  }
  double progress_seconds = 2;        // between progress reports [s]
};

// Crack counts by location (inter-grain: smooth joint; intra-grain: parallel bond) and mode.
struct CrackCounts {
  std::size_t inter_tensile = 0, inter_shear = 0, intra_tensile = 0, intra_shear = 0;
  std::size_t total() const { return inter_tensile + inter_shear + intra_tensile + intra_shear; }
};
CrackCounts classify(std::span<const BreakEvent> events);

struct LabRecord {
  std::int64_t step = 0;
  double time = 0;               // [s] from the start of loading
  double axial_strain = 0;       // [-]
  double lateral_strain = 0;     // [-]
  double volumetric_strain = 0;  // [-] areal: axial + lateral
  double gauge_axial_strain = 0, gauge_lateral_strain = 0;  // [-] the central gauges' (gauge.hpp), same signs
  double axial_stress = 0;       // [Pa] sigma1 (biaxial: the platen stress, sigma3 included)
  double lateral_stress = 0;     // [Pa] sigma3 measured (biaxial), 0 otherwise
  CrackCounts cracks;
  // quasi-static checks: how far the specimen is from equilibrium at this record
  double platen_imbalance = 0;   // [-] |F_top - F_bottom| / (|F_top| + |F_bottom|) of the axial loads (grips: their forces)
  double unbalanced_ratio = 0;   // [-] mean |net force| on free particles / mean |contact force| (PFC's mechanical ratio)
  double platen_velocity = 0;    // [m/s] each platen or grip, this record
};

struct LabProgress {
  std::int64_t step = 0;
  double axial_strain = 0, axial_stress = 0, peak_stress = 0;
  double wall_seconds = 0, eta_seconds = 0;  // eta: to the strain limit at the current rate (an upper bound)
  const char* stage = "";
};

struct LabResult {
  LabDef def;
  std::vector<LabRecord> records;
  std::vector<BreakEvent> events;    // the test's breaks (step counted from the start of loading)
  double peak_stress = 0;            // [Pa] max |axial stress| (compression: sigma1; tension: sigma_t > 0)
  double peak_strain = 0;            // [-]
  double E = 0, nu = 0;              // secant at 50 % of the peak (biaxial: of the deviator) [Pa], [-]:
                                     // platen travel and the middle third's outline (or the lateral walls)
  double E_gauge = 0, nu_gauge = 0;  // the same secant read by the central gauges, as a lab reads them
  double crack_initiation_stress = 0;  // [Pa] axial stress when cracks first pass 1 % of those at peak
  CrackCounts cracks, cracks_at_peak;
  bool peak_confirmed = false;       // the strength fell past post_peak_drop of the peak, with cracks
  double sigma3_mean = 0, sigma3_worst_error = 0;  // biaxial: measured confinement while loading [Pa], [-]
  double peak_transits = 0;          // [-] wave transits to the peak at the peak's speed (LabDef::quasi_static_transits)
  int runs = 1;                      // runs of the loading: 1, or 2 when the probe was too fast
  double quasi_static_velocity = 0;  // [m/s] the second run's fixed speed; 0 with one run
  std::int64_t steps = 0;            // both runs'
  double dt = 0, wall_seconds = 0;   // wall_seconds: both runs'
  bool interrupted = false;
  std::string stop_reason;
};

// Checkpoints of a test: written atomically (write, then rename) into `path` every every_steps
// steps or every_seconds seconds, whichever comes first, and when the test is interrupted; removed
// when it ends. With a checkpoint at `path` a test continues from it (the fingerprint must match:
// a checkpoint of another test is an error) and ends with the bits of the uninterrupted run.
struct LabCheckpoint {
  std::filesystem::path path;       // empty: no checkpoints
  std::string fingerprint;          // what test this is (material, specimen, settings)
  std::int64_t every_steps = 0;     // 0: not by steps
  double every_seconds = 60;        // [s]; 0: not by time
  bool replace_foreign = false;     // a checkpoint of another test is set aside, not an error (for a
                                    // folder its owner reuses, e.g. a calibration's evaluation index)
};

// Runs the test on w (particles and contacts of a specimen; walls are added here), in four stages:
// set up the boundaries, bring a biaxial specimen to sigma3, load to the stop rule, read E, nu
// and crack initiation. An adaptive test whose peak came in too few wave transits is run again
// from w as it was given (LabDef::quasi_static_transits). Each run checkpoints under its own
// fingerprint; a test resumed in its second run runs the probe again, to the same bits, first.
// Threads are the caller's (OpenMP's current setting); nothing process-wide is changed here.
LabResult run_lab_test(World& w, const LabDef& def, const std::function<void(const LabProgress&)>& progress = {},
                       const std::atomic<bool>* stop = nullptr, const LabCheckpoint& checkpoint = {});

}  // namespace gbmlab::dem
