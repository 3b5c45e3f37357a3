// The calibration: bad requests refused before any run; synthetic recovery on tiny specimens
// (targets made by the DEM itself at parameters the search is not told).
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "calibration/calibration.hpp"
#include "common/error.hpp"
#include "tests/approx.hpp"
#include "tests/input_error_of.hpp"
#include "dem/lab/lab.hpp"
#include "dem/lab/lab_output.hpp"
#include "dem/lab/specimen.hpp"

using namespace gbmlab;
using namespace gbmlab::calibration;

namespace {
const std::string kIntact = GBMLAB_SOURCE_DIR "/data/dem/marble_intact.toml";

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "gbmlab_tests" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

const auto& error_of = gbmlab::testing::input_error_of;
}  // namespace

TEST_CASE("calibration: an unknown key, a bound the material refuses, an impossible target or a budget below the design are errors before any run") {
  CHECK(error_of([] { parse_free_key("smooth_joint.sigma_x_Pa=1e6:2e7", kIntact, {}); }).find("unknown key") != std::string::npos);
  CHECK(error_of([] { parse_free_key("parallel_bond.phi_deg=10:95", kIntact, {}); }).find("the bound 95 is not a valid value") !=
        std::string::npos);
  CHECK(error_of([] { parse_free_key("smooth_joint.sigma_b_Pa=2e7:1e6", kIntact, {}); }).find("LOWER must be below UPPER") !=
        std::string::npos);
  const auto dir = scratch("calibration_bad");
  std::ofstream(dir / "t.csv") << "test,sigma3_MPa,sigma1_MPa,E_GPa\nucs,0,70,-5\n";
  CHECK(error_of([&] { read_targets(dir / "t.csv"); }).find("t.csv:2: E_GPa") != std::string::npos);  // the lab reader refuses it first
  std::ofstream(dir / "u.csv") << "test,sigma3_MPa,sigma1_MPa\nucs,0,70\n";
  TargetDef negative_nu;
  negative_nu.extra["nu"] = -0.3;
  CHECK(error_of([&] { read_targets(dir / "u.csv", negative_nu); }).find("nu: a target the DEM can produce must be positive") !=
        std::string::npos);
  CalibrationDef def;
  def.material = kIntact;
  def.free = {parse_free_key("smooth_joint.c_b_Pa=2e7:1.5e8", kIntact, {}), parse_free_key("smooth_joint.sigma_b_Pa=1e6:2e7", kIntact, {})};
  def.targets = {{"UCS_MPa", 70, 3.5}};
  def.budget = 4;  // the design alone needs 6
  def.out = dir / "run";
  CHECK(error_of([&] { calibrate(def); }).find("--budget: 4 evaluations cannot hold the design of 6 points") == 0);
  auto only_reported = def;
  only_reported.targets = {{"E_GPa", 1.7, 0.085, 0, "", true}};
  CHECK(error_of([&] { calibrate(only_reported); }).find("no target to search for (every one is reported only)") != std::string::npos);
  // The granulated step (the paper's step 3): E reported against the lab's, sigma_t and UCS held to 10 %.
  std::ofstream(dir / "g.csv") << "test,sigma3_MPa,sigma1_MPa,E_GPa\ntension,-0.03,0,\nucs,0,20,1.7\n";
  const auto step = preset("granulated");
  TargetDef gd;
  gd.relative_tolerance = step.relative_tolerance, gd.modulus_is_target = step.modulus_is_target;
  const auto g = read_targets(dir / "g.csv", gd);
  REQUIRE(g.size() == 3);
  CHECK(g[0].name == "UCS_MPa");
  CHECK(g[0].tolerance == approx(2.0));
  CHECK_FALSE(g[0].reported);
  CHECK(g[1].name == "E_GPa");
  CHECK(g[1].reported);
  CHECK(g[2].name == "sigma_t_MPa");
  CHECK(g[2].tolerance == approx(0.003));
  CHECK(preset("intact").modulus_is_target);
  CHECK_FALSE(std::filesystem::exists(def.out / "evaluations"));  // refused before any run
}

TEST_CASE("calibration: synthetic recovery on 4 x 10 mm specimens, three hidden draws") {
  const auto start = dem::load_material(kIntact);
  dem::SpecimenDef sd;
  sd.width = 4e-3, sd.height = 10e-3, sd.seed = 1;
  const auto specimen = dem::make_specimen(start, sd);  // the search's own seed-1 specimen
  std::mt19937 rng(2026);
  for (int draw = 0; draw < 3; ++draw) {
    CAPTURE(draw);
    // Hidden: a grain-boundary cohesion and tensile strength (they drive UCS and sigma_t).
    const double c_b = std::exp(std::uniform_real_distribution<double>(std::log(3e7), std::log(1.2e8))(rng));
    const double s_b = std::exp(std::uniform_real_distribution<double>(std::log(2e6), std::log(1e7))(rng));
    const auto truth = dem::load_material(kIntact, {fmt::format("smooth_joint.c_b_Pa={}", c_b), fmt::format("smooth_joint.sigma_b_Pa={}", s_b)});
    dem::LabDef ucs, tension;
    ucs.test = dem::LabTest::ucs, tension.test = dem::LabTest::tension;
    auto w1 = dem::build_world(specimen, truth);
    auto w2 = dem::build_world(specimen, truth);
    const double UCS = dem::run_lab_test(w1, ucs).peak_stress / 1e6, st = dem::run_lab_test(w2, tension).peak_stress / 1e6;
    const auto dir = scratch(fmt::format("calibration_recovery_{}", draw));
    std::ofstream(dir / "targets.csv") << fmt::format("test,sigma3_MPa,sigma1_MPa\ntension,{},0\nucs,0,{}\n", -st, UCS);

    CalibrationDef def;
    def.material = kIntact;
    def.free = {parse_free_key("smooth_joint.c_b_Pa=2e7:1.5e8", kIntact, {}), parse_free_key("smooth_joint.sigma_b_Pa=1e6:2e7", kIntact, {})};
    def.targets = read_targets(dir / "targets.csv");
    def.budget = 14, def.width = 4e-3, def.height = 10e-3, def.seeds = 1, def.confirm_seeds = 0;
    def.out = dir / "run";
    const auto c = calibrate(def);
    MESSAGE(fmt::format("draw {}: hidden c_b {:.3g}, sigma_b {:.3g}; {} DEM evaluations; result {:.3g}, {:.3g}; consistent "
                        "{:.3g}-{:.3g}, {:.3g}-{:.3g}",
                        draw, c_b, s_b, c.evaluations.size(), c.evaluations[*c.best].values[0], c.evaluations[*c.best].values[1],
                        c.consistent[0].lower, c.consistent[0].upper, c.consistent[1].lower, c.consistent[1].upper));
    CHECK(c.met);                                  // the targets are met within their tolerance
    CHECK(c.evaluations.size() <= def.budget);
    CHECK(c_b >= c.consistent[0].lower);           // the hidden values lie in the reported set
    CHECK(c_b <= c.consistent[0].upper);
    CHECK(s_b >= c.consistent[1].lower);
    CHECK(s_b <= c.consistent[1].upper);
  }
}

TEST_CASE("calibration: a calibrated contact modulus keeps the starting packings, so calibrated.toml run alone rebuilds the search's specimens") {
  const auto dir = scratch("calibration_genesis");
  std::ofstream(dir / "targets.csv") << "test,sigma3_MPa,sigma1_MPa,E_GPa\nucs,0,60,80\n";
  CalibrationDef def;
  def.material = kIntact;
  def.free = {parse_free_key("contacts.E_c_Pa+parallel_bond.E_bar_Pa=5e10:1e11", kIntact, {})};
  def.targets = read_targets(dir / "targets.csv");
  def.budget = 6, def.width = 3e-3, def.height = 6e-3, def.seeds = 1, def.confirm_seeds = 0;
  def.out = dir / "run";
  const auto c = calibrate(def);
  REQUIRE(c.best);
  write_calibration(c);
  const auto calibrated = dem::load_material(def.out / "calibrated.toml");
  CHECK(calibrated.contact.E_c == approx(c.evaluations[*c.best].values[0]));
  CHECK(calibrated.genesis_E_c == dem::load_material(kIntact).contact.E_c);
  dem::SpecimenDef sd;
  sd.width = def.width, sd.height = def.height, sd.seed = 1;
  const auto alone = dem::make_specimen(calibrated, sd);
  const auto searched = dem::load_specimen(def.out / "specimens" / "seed1");
  REQUIRE(alone.x.size() == searched.x.size());
  for (std::size_t i = 0; i < alone.x.size(); ++i) {
    CHECK(alone.x[i] == approx(searched.x[i]));
    CHECK(alone.r[i] == approx(searched.r[i]));
  }
}

TEST_CASE("calibration: a confined test still rising at the strain limit is a failed evaluation, not a strength, unless it "
          "is to be read there") {
  // Bonds this strong in shear leave a 35 MPa biaxial specimen elastic up to the strain limit;
  // its "peak" (~1 GPa at 2 % strain) once went into the surrogates as a strength.
  CalibrationDef def;
  def.material = kIntact;
  def.free = {parse_free_key("parallel_bond.c_Pa=1e9:2e9", kIntact, {}), parse_free_key("smooth_joint.c_b_Pa=1e9:2e9", kIntact, {})};
  def.overrides = {"parallel_bond.sigma_c_Pa=1e9", "smooth_joint.sigma_b_Pa=1e9"};
  def.targets = {{"sigma1_MPa@35", 185, 9, 35}};
  def.width = 3e-3, def.height = 6e-3;
  def.out = scratch("calibration_no_peak");
  const auto e = evaluate_points(def, {{1.5e9, 1.5e9}}, 0, "e", 1, 1);
  REQUIRE(e.size() == 1);
  CHECK_FALSE(e[0].ok);
  CHECK(e[0].error.find("no peak before the strain limit") != std::string::npos);
  // Read as a lab reads a ductile specimen (the DEM diagnosis does): the largest stress within the
  // limit, counted. The kept test is reread, not rerun.
  def.strength_at_strain_limit = true;
  const auto read = evaluate_points(def, {{1.5e9, 1.5e9}}, 0, "e", 1, 1);
  REQUIRE(read[0].ok);
  CHECK(read[0].at_strain_limit == 1);
  const auto summary = dem::load_lab_summary(def.out / "evaluations" / "e000" / "seed1" / "biaxial_35MPa" / "summary.json");
  CHECK(read[0].responses.at("sigma1_MPa@35") == summary.at("sigma1_MPa").get<double>());
  CHECK(summary.at("stop_reason") == "strain limit");
}

TEST_CASE("calibration: specimens and tests kept from another specimen size are refused, not mixed in") {
  CalibrationDef def;
  def.material = kIntact;
  def.free = {parse_free_key("smooth_joint.c_b_Pa=2e7:1.5e8", kIntact, {})};
  def.targets = {{"UCS_MPa", 70, 3.5}, {"E_GPa", 1.7, 0.085, 0, "", true}};  // E reported, not searched
  def.width = 3e-3, def.height = 6e-3;
  def.out = scratch("calibration_kept_size");
  const auto first = evaluate_points(def, {{5e7}}, 0, "e", 1, 1);
  REQUIRE(first.size() == 1);
  REQUIRE(first[0].ok);
  CHECK(first[0].responses.at("E_GPa") > 1);                                                    // measured ...
  CHECK(first[0].worst == std::abs(first[0].responses.at("UCS_MPa") - 70) / 3.5);               // ... and not searched for
  CHECK(evaluate_points(def, {{5e7}}, 0, "e", 1, 1)[0].responses.at("UCS_MPa") == first[0].responses.at("UCS_MPa"));  // kept

  auto other = def;
  other.width = 4e-3, other.height = 8e-3;
  CHECK(error_of([&] { evaluate_points(other, {{5e7}}, 0, "e", 1, 1); })
            .find("specimen.json: width_m: kept from a 3 x 6 mm specimen of seed 1; this run asks for 4 x 8 mm, seed 1") != std::string::npos);
  std::filesystem::remove_all(def.out / "specimens");  // new specimens, the old test still there
  CHECK(error_of([&] { evaluate_points(other, {{5e7}}, 0, "e", 1, 1); })
            .find("summary.json: specimen_width_m: kept from a 3 x 6 mm specimen") != std::string::npos);
}
