// The virtual lab on small specimens (seconds each): genesis, grains, overlay, a deterministic UCS,
// the servo, and material files.
#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <fmt/format.h>

#include "common/error.hpp"
#include "dem/lab/lab.hpp"
#include "dem/lab/membrane.hpp"
#include "dem/lab/specimen.hpp"
#include "dem/engine/step.hpp"

using namespace gbmlab::dem;

namespace {

const MaterialDef& intact() {
  static const auto m = load_material(GBMLAB_SOURCE_DIR "/data/dem/marble_intact.toml");
  return m;
}

const Specimen& small_specimen() {
  static const auto s = [] {
    SpecimenDef d;
    d.width = 6e-3, d.height = 15e-3, d.seed = 3;
    return make_specimen(intact(), d);
  }();
  return s;
}

// A 4 x 10 mm specimen of a material: the size of the golden and stop-rule tests.
Specimen specimen_4x10(const MaterialDef& m, std::uint64_t seed) {
  SpecimenDef d;
  d.width = 4e-3, d.height = 10e-3, d.seed = seed;
  return make_specimen(m, d);
}

// A 3 x 6 mm specimen (seconds per test) and an empty scratch folder, for the checkpoint tests.
Specimen tiny_specimen(std::uint64_t seed) {
  SpecimenDef d;
  d.width = 3e-3, d.height = 6e-3, d.seed = seed;
  return make_specimen(intact(), d);
}

// A granulated material calibrated as the paper's step 3 on an intact one: the same grains, the
// boundaries at the residual 35 deg and all but broken.
void check_step3_pair(const MaterialDef& intact_m, const MaterialDef& granulated) {
  CHECK(granulated.bond.sigma_c == intact_m.bond.sigma_c);
  CHECK(granulated.bond.cohesion == intact_m.bond.cohesion);
  CHECK(granulated.bond.E_bar == intact_m.bond.E_bar);
  CHECK(granulated.contact.E_c == intact_m.contact.E_c);
  CHECK(granulated.contact.mu == intact_m.contact.mu);
  CHECK(granulated.joint.phi_b_deg == 35.0);
  CHECK(granulated.joint.sigma_b < 0.01 * intact_m.joint.sigma_b);
}

std::filesystem::path fresh_folder(const char* name) {
  const auto dir = std::filesystem::temp_directory_path() / "gbmlab_tests" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace

TEST_CASE("genesis: a dense packing near the target porosity, few floaters, a low locked-in stress") {
  PackingDef d;
  d.width = 4e-3, d.height = 8e-3, d.seed = 5;
  const auto p = pack_disks(d, uniform_radius(0.12e-3, 0.2e-3));
  double area = 0;
  for (double r : p.r) area += std::numbers::pi * r * r;
  const double porosity = 1 - area / ((p.x1 - p.x0) * (p.y1 - p.y0));
  CHECK(porosity == approx(0.16).epsilon(0.15));  // 2D frictionless jamming sits at 0.16-0.18
  CHECK(p.floaters < 0.1 * static_cast<double>(p.r.size()));
  CHECK(p.sigma_mean > 0.3 * d.sigma0);
  CHECK(p.sigma_mean < d.floater_stress_cap * d.sigma0);  // sigma0, plus what the floaters' growth adds back
  for (double r : p.r) {  // the stress installation scales all radii by a few per cent; floaters grow
    CHECK(r >= 0.12e-3 * 0.95);
    CHECK(r <= 0.2e-3 * 1.2);
  }
}

TEST_CASE("genesis: a disk shot out through a wall is dropped and counted, every particle of the specimen is in its box") {
  // Scatter seed 100006 of the DEM diagnosis' trials (coarse granulated marble, 5 x 12 mm): one of
  // its base disks left the box, the tests' platens followed it out and its confining servo failed.
  const auto m = load_material(GBMLAB_SOURCE_DIR "/data/dem/marble_granulated.toml",
                               {"particles.R_min_m=0.2e-3", "grains.diameters_m=[0.8e-3,1.6e-3]"});
  SpecimenDef d;
  d.width = 5e-3, d.height = 12e-3, d.seed = 100006;
  const auto s = make_specimen(m, d);
  CHECK(s.escaped == 1);
  for (std::size_t k = 0; k < s.x.size(); ++k) {
    CHECK(s.x[k] > 0);
    CHECK(s.x[k] < d.width);
    CHECK(s.y[k] > 0);
    CHECK(s.y[k] < d.height);
  }
  CHECK(specimen_files(s).front().second.find("\"escaped\": 1") != std::string::npos);
  d.seed = 100005;  // its neighbour lost none
  CHECK(make_specimen(m, d).escaped == 0);
}

TEST_CASE("genesis: the packing follows contacts.genesis_E_c_Pa (default the contact modulus), so a changed E_c can keep its packings") {
  const std::string file = GBMLAB_SOURCE_DIR "/data/dem/marble_intact.toml";
  const double E_c = intact().contact.E_c;
  CHECK(intact().genesis_E_c == E_c);
  const auto stiffer = fmt::format("contacts.E_c_Pa={}", 1.2 * E_c), kept = fmt::format("contacts.genesis_E_c_Pa={}", E_c);
  CHECK(load_material(file, {stiffer, kept}).contact.E_c == 1.2 * E_c);
  SpecimenDef d;
  d.width = 3e-3, d.height = 6e-3, d.seed = 4;
  const auto given = make_specimen(intact(), d), held = make_specimen(load_material(file, {stiffer, kept}), d),
             moved = make_specimen(load_material(file, {stiffer}), d);
  CHECK(held.x == given.x);
  CHECK(held.r == given.r);
  CHECK(moved.x != given.x);  // why the key exists: genesis is dynamic, a stiffer contact packs otherwise
  bool refused = false;
  try {
    load_material(file, {"contacts.genesis_E_c_Pa=-1"});
  } catch (const gbmlab::InputError& e) {
    refused = std::string(e.what()).find("contacts.genesis_E_c_Pa") != std::string::npos;
  }
  CHECK(refused);
}

TEST_CASE("grains: two sizes in equal numbers, Laguerre cells tile the box, 2 mm grains hold most of the area") {
  const auto& s = small_specimen();
  // Two classes (genesis scales the radii a little, so sizes are near 0.5 and 1 mm, not exact).
  int small = 0;
  for (double r : s.grains.radius) {
    CHECK((std::abs(r - 0.5e-3) < 0.05e-3 || std::abs(r - 1e-3) < 0.1e-3));
    small += r < 0.75e-3;
  }
  const double n = static_cast<double>(s.grains.size());
  CHECK(small / n == approx(0.5).epsilon(0.3));  // binomial scatter of ~40 grains
  double total = 0, large = 0;
  for (std::size_t g = 0; g < s.grains.size(); ++g) {
    total += s.grains.area(g);
    if (s.grains.radius[g] > 0.75e-3) large += s.grains.area(g);
  }
  CHECK(total == approx(s.def.width * s.def.height).epsilon(1e-9));
  CHECK(large / total > 0.6);  // by number, the large grains hold ~80 % of the area
}

TEST_CASE("overlay: inside a grain a parallel bond, across a boundary a smooth joint along the boundary") {
  const auto& s = small_specimen();
  const auto w = build_world(s, intact());
  const auto c = counts(s);
  std::size_t pb = 0, sj = 0;
  for (std::size_t k = 0; k < w.contacts.size(); ++k) {
    const auto i = w.contacts.i[k], j = w.contacts.j[k];
    const auto r = w.contacts.row[k];
    if (w.contacts.model[k] == model_id<ParallelBond>) {
      ++pb;
      CHECK(s.grain[i] == s.grain[j]);
    } else if (w.contacts.model[k] == model_id<SmoothJoint>) {
      const auto& joints = w.contacts.of<SmoothJoint>();
      ++sj;
      CHECK(s.grain[i] != s.grain[j]);
      const auto [nx, ny] = boundary_normal(s.grains, s.grain[i], s.grain[j]);
      CHECK(joints.nx[r] * nx + joints.ny[r] * ny == approx(1.0));
      // 0.6 x inherited (Bahrani et al. Table 2, intact)
      const double A = joints.A[r], R = std::min(s.r[i], s.r[j]);
      CHECK(joints.Kn[r] / A == approx(0.6 * (60e9 / (2 * R) + 60e9 / (s.r[i] + s.r[j]))).epsilon(1e-12));
    }
  }
  CHECK(pb == c.parallel_bonds);
  CHECK(sj == c.smooth_joints);
  CHECK(pb + sj == s.bonds.size());
  CHECK(sj > 0.1 * static_cast<double>(pb));
  CHECK(c.coordination > 3.0);
  // Every bonded pair whose particles lie in different grains is a joint (no parallel bond crosses).
  for (const auto& b : s.bonds) CHECK(b.boundary == (s.grain[b.i] != s.grain[b.j]));
}

TEST_CASE("lab: a small UCS test is deterministic for a seed and breaks mostly grain boundaries in tension") {
  auto run = [](std::uint64_t seed) {
    auto w = build_world(specimen_4x10(intact(), seed), intact());
    LabDef L;
    L.test = LabTest::ucs;
    L.loading = Loading::fixed, L.platen_velocity = 0.025;  // the golden test's settings
    return run_lab_test(w, L);
  };
  const auto a = run(7), b = run(7), c = run(8);
  CHECK(a.peak_stress == b.peak_stress);
  CHECK(a.events.size() == b.events.size());
  CHECK(a.peak_stress != c.peak_stress);
  // The golden values of this test (tests/dem/golden_test.cpp pins them bit for bit): a refactor
  // that moves them by more than 1e-9 changed the physics.
  CHECK(a.peak_stress == approx(128.19928171320553e6).epsilon(1e-9));
  CHECK(a.E == approx(60.032019674e9).epsilon(1e-9));
  CHECK(c.peak_stress > 0.5 * a.peak_stress);  // another specimen, the same material
  CHECK(c.peak_stress < 2 * a.peak_stress);
  CHECK(a.cracks.inter_tensile > a.cracks.intra_tensile);
  CHECK(a.stop_reason.find("post-peak") == 0);
  // The central gauges miss the platens' seating and the outline's spalled edge particles: a
  // stiffer E and a smaller nu than the platen/outline reading, as a lab's gauges give.
  CHECK(a.E_gauge > a.E);
  CHECK(a.nu_gauge > 0);
  CHECK(a.nu_gauge < a.nu);
}

TEST_CASE("lab: the lateral servo holds sigma3 within 2 % through a biaxial test") {
  auto w = build_world(small_specimen(), intact());
  LabDef L;
  L.test = LabTest::biaxial;
  L.sigma3 = 5e6;
  const auto r = run_lab_test(w, L);
  CHECK(r.sigma3_mean == approx(5e6).epsilon(0.01));
  CHECK(r.sigma3_worst_error < 0.02);
  CHECK(r.peak_stress > 0);
}

TEST_CASE("membrane: each side carries sigma3 t H on its outermost particle per strip, inwards, nothing inside") {
  // A 6-wide grid of disks, 10 rows of 1 mm pitch, one row missing, and a loose disk left of row 0.
  World w;
  const double R = 0.5e-3, t = 1;
  for (int r = 0; r < 10; ++r)
    for (int c = 0; c < 6; ++c)
      if (r != 6) add_particle(w, R + 2 * R * c, R + 2 * R * r, R, 2700);
  const auto loose = add_particle(w, -3 * R, R, R, 2700);
  const auto fixed = add_particle(w, 20 * R, 3 * R, R, 2700);  // a driven particle is never loaded
  prescribe_velocity(w, fixed, 0, 0);
  apply_force(w, 0, 5.0, 7.0);  // an earlier force is replaced, not added to
  const double sigma3 = 10e6, H = 10e-3;
  const auto load = apply_membrane(w, sigma3, 0, H, 2 * R, t);
  CHECK(load.strips == 10);
  const double F = sigma3 * t * H / 10;
  CHECK(load.left == approx(9 * F).epsilon(1e-12));  // the strip without particles carries nothing
  CHECK(load.right == approx(load.left).epsilon(1e-12));
  const auto& p = w.particles;
  for (std::uint32_t q = 0; q < p.size(); ++q) {
    CHECK(p.applied_fy[q] == 0);
    const bool leftmost = (q == loose) || (q % 6 == 0 && q != 0 && q < loose), rightmost = q % 6 == 5 && q < loose;
    if (leftmost) CHECK(p.applied_fx[q] == approx(F).epsilon(1e-12));
    else if (rightmost) CHECK(p.applied_fx[q] == approx(-F).epsilon(1e-12));
    else CHECK(p.applied_fx[q] == 0);
  }
}

TEST_CASE("lab: a biaxial test under the membrane holds sigma3 exactly, has no lateral walls and is weaker than between rigid walls") {
  auto walled = build_world(small_specimen(), intact());
  auto membrane = walled;
  LabDef L;
  L.test = LabTest::biaxial;
  L.sigma3 = 5e6;
  const auto rigid = run_lab_test(walled, L);
  L.confinement = Confinement::membrane;
  const auto flexible = run_lab_test(membrane, L);
  CHECK(membrane.walls.size() == 2);  // the platens only
  CHECK(walled.walls.size() == 4);
  // exact but for one step's platen travel: the forces are set on the height before the step
  CHECK(flexible.sigma3_mean == approx(5e6).epsilon(1e-6));
  CHECK(flexible.sigma3_worst_error < 1e-6);
  CHECK(rigid.sigma3_worst_error > 1e-3);  // a servo's
  CHECK(flexible.records.front().lateral_stress == approx(5e6).epsilon(1e-6));  // from the first record on
  CHECK(flexible.peak_confirmed);
  CHECK(flexible.E == approx(rigid.E).epsilon(0.1));  // the same elastic specimen
  // Rigid walls hold the sides straight, so the membrane's specimen is the weaker one.
  CHECK(flexible.peak_stress < rigid.peak_stress);
  // The width bulges: the lateral strain at the end is larger than between walls that only follow.
  CHECK(flexible.records.back().lateral_strain < rigid.records.back().lateral_strain);
}

TEST_CASE("materials: the shipped calibrated granulated marble keeps the calibrated intact grains, and the intact one its search's packings") {
  const auto i = load_material(GBMLAB_SOURCE_DIR "/data/dem/marble_intact_calibrated.toml");
  const auto g = load_material(GBMLAB_SOURCE_DIR "/data/dem/marble_granulated_calibrated.toml");
  check_step3_pair(i, g);
  CHECK(i.contact.E_c != intact().contact.E_c);
  CHECK(i.genesis_E_c == intact().contact.E_c);     // packed as in the intact search
}

TEST_CASE("materials: the membrane-calibrated intact marble is its search's result with only sigma_b raised, packed as the search") {
  const auto shipped = material_toml(GBMLAB_SOURCE_DIR "/data/dem/marble_intact_calibrated_membrane.toml", {});
  const auto searched = material_toml(GBMLAB_SOURCE_DIR "/reports/calibration/intact_membrane/calibrated.toml",
                                      {"smooth_joint.sigma_b_Pa=6083000.0"});
  CHECK(shipped == searched);
  CHECK(load_material(GBMLAB_SOURCE_DIR "/data/dem/marble_intact_calibrated_membrane.toml").genesis_E_c == intact().contact.E_c);
}

TEST_CASE("materials: the membrane pair's granulated marble is its search's result with only sigma_b raised, on the intact grains") {
  const auto file = GBMLAB_SOURCE_DIR "/data/dem/marble_granulated_calibrated_membrane.toml";
  CHECK(material_toml(file, {}) ==
        material_toml(GBMLAB_SOURCE_DIR "/reports/calibration/granulated_membrane_grains/calibrated.toml",
                      {"smooth_joint.sigma_b_Pa=38310.0"}));
  const auto g = load_material(file);
  const auto i = load_material(GBMLAB_SOURCE_DIR "/data/dem/marble_intact_calibrated_membrane.toml");
  check_step3_pair(i, g);
  CHECK(g.genesis_E_c == i.genesis_E_c);  // the same packings
}

TEST_CASE("materials: the shipped files differ only in their smooth joints, bad files name the key and line") {
  const auto g = load_material(GBMLAB_SOURCE_DIR "/data/dem/marble_granulated.toml");
  CHECK(g.joint.stiffness_factor == 0.023);
  CHECK(g.joint.phi_b_deg == 75.0);
  CHECK(g.bond.sigma_c == intact().bond.sigma_c);
  CHECK(g.contact.E_c == intact().contact.E_c);
  CHECK(g.grain_diameters == intact().grain_diameters);
  const std::string good = R"([particles]
R_min_m = 0.12e-3
R_ratio = 1.66
[contacts]
E_c_Pa = 60e9
[parallel_bond]
E_bar_Pa = 60e9
sigma_c_Pa = 150e6
c_Pa = 300e6
[smooth_joint]
stiffness_factor = 0.6
sigma_b_Pa = 5e6
c_b_Pa = 50e6
phi_b_deg = 35
[grains]
diameters_m = [1e-3, 2e-3]
fractions = [0.5, 0.5]
[specimen]
width_m = 0.02
height_m = 0.05
)";
  CHECK_NOTHROW(parse_material(good, "m.toml"));
  auto with = [&](const std::string& from, const std::string& to) {
    auto t = good;
    t.replace(t.find(from), from.size(), to);
    try {
      parse_material(t, "m.toml");
    } catch (const gbmlab::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(with("R_ratio = 1.66", "R_ratio = 1.66\nR_rati = 2") == "m.toml:4: particles.R_rati: unknown key");
  CHECK(with("E_c_Pa = 60e9", "E_c_Pa = -1") == "m.toml:5: contacts.E_c_Pa: must lie in [1000, 1e+13] Pa, got -1");
  CHECK(with("sigma_c_Pa = 150e6", "sigma_c_Pa = 1e300").find("parallel_bond.sigma_c_Pa: must lie in") != std::string::npos);
  CHECK(with("phi_b_deg = 35", "phi_b_deg = 35\npsi_deg = 95").find("smooth_joint.psi_deg") != std::string::npos);
  CHECK(with("fractions = [0.5, 0.5]", "fractions = [0.5, 0.4]").find("must sum to 1") != std::string::npos);
  CHECK(with("c_Pa = 300e6\n", "").find("parallel_bond.c_Pa: missing") != std::string::npos);
  CHECK(with("[specimen]", "[specimens]").find("unknown table") != std::string::npos);

  // A variant is an override on the command line; it goes through the same checks and is named.
  const auto area = parse_material(good, "m.toml", {"grains.split=\"area\"", "smooth_joint.phi_b_deg=55"});
  CHECK_FALSE(area.split_by_number);
  CHECK(area.joint.phi_b_deg == 55.0);
  CHECK(area.file == "m.toml [grains.split=\"area\", smooth_joint.phi_b_deg=55]");
  auto bad = [&](const auto&... o) {  // the message of the first check these overrides fail
    try {
      parse_material(good, "m.toml", {std::string(o)...});
    } catch (const gbmlab::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(bad("grains.split=area").find("strings need quotes") != std::string::npos);
  CHECK(bad("grains.splt=\"area\"") == "m.toml: grains.splt: unknown key");
  CHECK(bad("smooth_joint.phi_b_deg=95").find("must lie in [0, 90)") != std::string::npos);
  CHECK(bad("grain.split=\"area\"").find("no table [grain]") != std::string::npos);
  CHECK(bad("phi_b_deg").find("expected TABLE.KEY=VALUE") != std::string::npos);

  // The sliding friction is tan(phi_b) (Bahrani et al.'s one angle) unless smooth_joint.mu is given.
  CHECK(grain_boundary_joint(parse_material(good, "m.toml"), 1e-3, 1e-3, 1, 0, 1).mu == approx(std::tan(35 * M_PI / 180)));
  const auto split = parse_material(good, "m.toml", {"smooth_joint.phi_b_deg=75", "smooth_joint.mu=0.7"});
  const auto split_joint = grain_boundary_joint(split, 1e-3, 1e-3, 1, 0, 1);
  CHECK(split_joint.phi_b_deg == 75.0);
  CHECK(split_joint.mu == 0.7);
  CHECK(bad("smooth_joint.mu=-0.1") == "m.toml: smooth_joint.mu: must lie in [0, 10]");
  CHECK(parse_material(good, "m.toml", {"smooth_joint.mu=0.7"}).joint.mu == 0.7);
  // Large-strain joints (PFC's sj_large) are a switch the joints carry; small-strain by default.
  CHECK_FALSE(grain_boundary_joint(parse_material(good, "m.toml"), 1e-3, 1e-3, 1, 0, 1).large_strain);
  CHECK(grain_boundary_joint(parse_material(good, "m.toml", {"smooth_joint.large_strain=true"}), 1e-3, 1e-3, 1, 0, 1).large_strain);
  CHECK(bad("smooth_joint.large_strain=1") == "m.toml: smooth_joint.large_strain: must be true or false");

  // Rough grain boundaries: a nested key switches them on; phi_r defaults to the joint's phi_b.
  const auto rough = parse_material(good, "m.toml", {"smooth_joint.roughness.i_deg=40"});
  REQUIRE(rough.joint.roughness);
  CHECK(rough.joint.roughness->i_deg == 40.0);
  CHECK(rough.joint.roughness->phi_r_deg == 35.0);
  CHECK(std::isinf(rough.joint.roughness->sigma_T));
  CHECK(bad("smooth_joint.roughness={i_deg=40, sigma_T_Pa=-1}") ==
        "m.toml: smooth_joint.roughness.sigma_T_Pa: must be positive (or absent: never sheared through), got -1");
  CHECK(bad("smooth_joint.roughness={i_deg=40, wear=1}") == "m.toml: smooth_joint.roughness.wear: unknown key");
  CHECK(bad("smooth_joint.roughness={phi_r_deg=35}").find("smooth_joint.roughness.i_deg: missing") != std::string::npos);
  CHECK(bad("smooth_joint.mu=0.7", "smooth_joint.roughness.i_deg=40")
            .find("smooth_joint.mu: rough grain boundaries slide at phi_r_deg + i_deg") != std::string::npos);
}

TEST_CASE("materials: with roughness every grain boundary is a rough joint with the material's bond") {
  const auto m = load_material(GBMLAB_SOURCE_DIR "/data/dem/marble_granulated.toml",
                               {"smooth_joint.phi_b_deg=35", "smooth_joint.roughness={i_deg=40, sigma_T_Pa=2e7}"});
  const auto w = build_world(small_specimen(), m);
  const auto& rough = w.contacts.of<RoughJoint>();
  CHECK(w.contacts.of<SmoothJoint>().size() == 0);
  REQUIRE(rough.size() == counts(small_specimen()).smooth_joints);
  const auto& q = rough.props[rough.prop[0]];
  CHECK(q.tan_phi_ri0 == approx(std::tan(75 * M_PI / 180)));  // 35 + 40 deg, the paper's 75 deg at low stress
  CHECK(q.sigma_T == 2e7);
  CHECK(q.sigma_b == m.joint.sigma_b);
}

TEST_CASE("lab: adaptive loading gives the slow fixed-rate peak within 1 % and E within 1 %, in fewer steps") {
  auto run = [](Loading loading, std::optional<double> cracking_factor = std::nullopt) {
    auto w = build_world(specimen_4x10(intact(), 7), intact());
    LabDef L;
    L.test = LabTest::ucs;
    L.loading = loading;
    L.platen_velocity = 0.0125;  // the rate study's reference; adaptive goes faster while the specimen stays quasi-static
    L.cracking_factor = cracking_factor;
    return run_lab_test(w, L);
  };
  const auto slow = run(Loading::fixed), adaptive = run(Loading::adaptive), capped = run(Loading::adaptive, 2);
  REQUIRE(slow.peak_confirmed);
  REQUIRE(adaptive.peak_confirmed);
  REQUIRE(capped.peak_confirmed);
  for (const auto* r : {&adaptive, &capped}) {
    CHECK(r->peak_stress == approx(slow.peak_stress).epsilon(0.01));
    CHECK(r->E == approx(slow.E).epsilon(0.01));
    // Crack counts at the peak follow the chaotic crack sequence: a 4 % change of a fixed rate
    // moves them by several per cent too (reports/adaptive_loading/README.md).
    CHECK(static_cast<double>(r->cracks_at_peak.total()) ==
          approx(static_cast<double>(slow.cracks_at_peak.total())).epsilon(0.1));
  }
  CHECK(adaptive.steps < capped.steps);
  CHECK(capped.steps < slow.steps);
  // The speed did change: above the reference while the specimen stayed quasi-static, never past
  // fast_factor (8) times it; with the cap, at most twice the reference from the third record
  // after the first crack on (a record slows down by at most half: 8x -> 2x takes two).
  auto fastest = [](const LabResult& r, bool once_cracked) {
    double v = 0;
    std::size_t first_cracked = 0;
    for (std::size_t k = 0; k < r.records.size(); ++k) {
      if (!first_cracked && r.records[k].cracks.total() > 0) first_cracked = k;
      if (!once_cracked || (first_cracked && k > first_cracked + 2)) v = std::max(v, r.records[k].platen_velocity);
    }
    return v;
  };
  CHECK(fastest(adaptive, false) > 1.5 * 0.0125);
  CHECK(fastest(adaptive, false) <= 8 * 0.0125 * (1 + 1e-12));
  CHECK(fastest(adaptive, true) > 2 * 0.0125);  // what the cap takes away
  CHECK(fastest(capped, true) <= 2 * 0.0125 * (1 + 1e-12));
  CHECK(fastest(capped, true) > 0);
}

TEST_CASE("lab: a timestep at 1.2 x the critical estimate takes at least a fifth fewer steps, E within 1 %, the peak within 3 %") {
  auto run = [](double dt_safety) {
    auto w = build_world(specimen_4x10(intact(), 7), intact());
    LabDef L;
    L.test = LabTest::ucs;
    L.dt_safety = dt_safety;
    return run_lab_test(w, L);
  };
  const auto pfc = run(0.8), faster = run(1.2);
  REQUIRE(pfc.peak_confirmed);
  REQUIRE(faster.peak_confirmed);
  // The same critical estimate at set-up; rebuilds move it a little as contacts come and go.
  CHECK(faster.dt / pfc.dt == approx(1.5).epsilon(0.02));
  CHECK(static_cast<double>(faster.steps) < 0.8 * static_cast<double>(pfc.steps));
  CHECK(faster.E == approx(pfc.E).epsilon(0.01));
  // At full size the peaks come out 1.5 % high, and any change of the path moves one peak by as
  // much (bench/RESULTS.md, "The timestep's safety factor" and "The cracking cap").
  CHECK(faster.peak_stress == approx(pfc.peak_stress).epsilon(0.03));
  auto w = build_world(specimen_4x10(intact(), 7), intact());
  LabDef bad;
  bad.dt_safety = 1.5;
  CHECK_THROWS_WITH_AS(run_lab_test(w, bad), doctest::Contains("dt_safety: must lie in (0, 1.414]"), gbmlab::InputError);
}

TEST_CASE("lab: a start-up fluctuation is not a peak, the post-peak stop needs a real one") {
  // A biaxial test at the slow reference rate once stopped after 3,413 steps on the start-up
  // fluctuation of the deviator (0.1 MPa) and reported it as the strength.
  auto w = build_world(small_specimen(), intact());
  LabDef L;
  L.test = LabTest::biaxial;
  L.sigma3 = 10e6;
  L.platen_velocity = 0.0125;
  L.strain_limit = 0.004;
  const auto r = run_lab_test(w, L);
  CHECK(r.peak_stress > 50e6);  // far above any start-up noise
  CHECK(r.cracks_at_peak.total() > 0);
  if (r.stop_reason.find("post-peak") == 0) CHECK(r.peak_confirmed);
}

TEST_CASE("lab: a tension test whose peak came in too few wave transits is run again slower, as a fixed-rate test at that speed") {
  // The full-size granulated marble in tension peaked within the start-up ramp, in 0.6 transits,
  // with sigma_t 23 % above its converged value; E read 49.5 GPa against 10.
  const auto m = load_material(GBMLAB_SOURCE_DIR "/data/dem/marble_granulated_calibrated.toml");
  const auto specimen = specimen_4x10(m, 1);
  auto run = [&](const LabDef& L) {
    auto w = build_world(specimen, m);
    return run_lab_test(w, L);
  };
  LabDef L;
  L.test = LabTest::tension;
  const double required = L.transits_required();
  CHECK(required == 60);
  LabDef probe_only = L;
  probe_only.quasi_static_transits = 0;
  const auto probe = run(probe_only);
  CHECK(probe.runs == 1);
  CHECK(probe.peak_transits > 0);
  CHECK(probe.peak_transits < L.quasi_static_share * required);  // the case
  const auto r = run(L);
  CHECK(r.runs == 2);
  CHECK(r.peak_transits >= L.quasi_static_share * required);
  CHECK(r.quasi_static_velocity < L.platen_velocity);
  CHECK(r.def.loading == Loading::adaptive);  // what was asked, for the summary and kept-run checks
  CHECK(r.peak_stress != probe.peak_stress);  // the probe's is a dynamic peak (here 17 % low; full size 23 % high)
  CHECK(r.steps > probe.steps);               // the steps are every run's
  // The reported run is a fixed-rate test at its speed from the same specimen, to the bit.
  LabDef fixed = L;
  fixed.loading = Loading::fixed, fixed.platen_velocity = r.quasi_static_velocity;
  // ending where the probe did, or at 4 x its peak strain
  fixed.strain_limit = std::max(std::abs(probe.records.back().axial_strain), 4 * std::abs(probe.peak_strain));
  const auto f = run(fixed);
  CHECK(f.runs == 1);
  CHECK(f.peak_stress == r.peak_stress);
  CHECK(f.E == r.E);
  CHECK(f.records.size() == r.records.size());
  CHECK(f.peak_transits == r.peak_transits);
  CHECK(r.steps == probe.steps + f.steps);
  // The transits from the records: the peak strain's time at its speed over the P-wave's
  // crossing, c = sqrt(E_p / rho) at the peak secant E_p and the bulk density.
  auto w = build_world(specimen, m);
  double mass = 0;
  for (const double q : w.particles.mass) mass += q;
  const double rho = mass / (specimen.def.width * specimen.def.height * w.def.thickness);
  const auto peak = std::max_element(f.records.begin(), f.records.end(),
                                     [](const LabRecord& a, const LabRecord& b) { return a.axial_stress > b.axial_stress; });
  const double eps = std::abs(peak->axial_strain), c = std::sqrt(f.peak_stress / eps / rho);
  CHECK(f.peak_transits == approx(eps * c / (2 * peak->platen_velocity)).epsilon(0.02));  // the box is the particles' outline
  // A compression test keeps its one run unless asked.
  LabDef ucs;
  ucs.test = LabTest::ucs;
  CHECK(ucs.transits_required() == 0);
  const auto u = run(ucs);
  CHECK(u.runs == 1);
  CHECK(u.peak_transits > 0);
}

TEST_CASE("lab: a weak specimen that peaks and breaks between two records is past its peak") {
  // The calibrated granulated marble in tension (sigma_b 37 kPa) on this packing peaks at the
  // first record, with no crack yet, and has broken by the next. The stop rule asked for cracks at
  // the peak's record, so the test once ran on to the strain limit (682,800 steps).
  const auto m = load_material(GBMLAB_SOURCE_DIR "/data/dem/marble_granulated_calibrated.toml");
  const auto specimen = specimen_4x10(m, 1);
  auto run = [&](int stop_records, double strain_limit) {
    auto w = build_world(specimen, m);
    LabDef L;
    L.test = LabTest::tension;
    L.quasi_static_transits = 0;  // the probe alone, at the reference speed
    L.stop_records = stop_records, L.strain_limit = strain_limit;
    return run_lab_test(w, L);
  };
  const auto r = run(5, 0.02);
  CHECK(r.stop_reason.find("post-peak") == 0);
  CHECK(r.peak_confirmed);
  CHECK(r.cracks_at_peak.total() == 0);  // the case: the peak's record has no crack
  CHECK(r.cracks.total() > 10);
  CHECK(r.steps < 5000);
  const auto on = run(1000000, 2e-4);  // no post-peak stop: on to a strain limit
  CHECK(on.stop_reason == "strain limit");
  CHECK(on.peak_stress == r.peak_stress);
}

TEST_CASE("lab: the post-peak stop waits until the strain is a share past the peak's, the peak is the same bits") {
  // The stop rule decides where a test ends, never its dynamics: with or without the strain
  // condition the test is the same up to the earlier stop, so the peak and E are the same bits.
  const auto m = load_material(GBMLAB_SOURCE_DIR "/data/dem/marble_intact.toml");
  const auto specimen = specimen_4x10(m, 1);
  auto run_with_share = [&](double share) {
    auto w = build_world(specimen, m);
    LabDef L;
    L.loading = Loading::fixed, L.platen_velocity = 0.025;
    L.stop_strain_share = share;
    return run_lab_test(w, L);
  };
  const auto records_only = run_with_share(0);
  const auto with_strain = run_with_share(0.2);
  REQUIRE(records_only.stop_reason.find("post-peak") == 0);
  REQUIRE(with_strain.stop_reason.find("post-peak") == 0);
  CHECK(with_strain.peak_stress == records_only.peak_stress);
  CHECK(with_strain.E == records_only.E);
  CHECK(std::abs(with_strain.records.back().axial_strain) >= 1.2 * std::abs(with_strain.peak_strain));
  CHECK(std::abs(records_only.records.back().axial_strain) < 1.2 * std::abs(records_only.peak_strain));
  CHECK(with_strain.steps > records_only.steps);
}

TEST_CASE("lab: a compression test waits a strain floor past its peak, so a seating dip is no peak") {
  // Boundaries opened by the heating (80 % of them, 0.5 um) close while the platens seat: this
  // packing's deviator rose to 0.055 MPa at 6e-6 strain, dipped as the first bonded boundaries
  // broke, and the share alone (0.2 of that strain) stopped the test there, in 2,000 steps.
  const auto m = load_material(GBMLAB_SOURCE_DIR "/data/dem/marble_granulated_calibrated.toml",
                               {"smooth_joint.phi_b_deg=75", "smooth_joint.damage_fraction=0.8", "smooth_joint.aperture_m=0.5e-6"});
  const auto specimen = specimen_4x10(m, 3);
  auto run_with_floor = [&](double floor) {
    auto w = build_world(specimen, m);
    LabDef L;
    L.test = LabTest::ucs;
    L.stop_strain_floor = floor;
    return run_lab_test(w, L);
  };
  const auto share_only = run_with_floor(0);
  const auto r = run_with_floor(LabDef{}.stop_strain_floor);
  CHECK(share_only.peak_strain < 1e-5);  // the case
  CHECK(share_only.peak_stress < 1e6);
  REQUIRE(r.stop_reason.find("post-peak") == 0);
  CHECK(r.peak_stress > 20e6);  // a UCS, not a seating dip
  CHECK(std::abs(r.peak_strain) > 1e-3);
  CHECK(std::abs(r.records.back().axial_strain) >= std::abs(r.peak_strain) + 2e-4);
  CHECK_THROWS_AS(run_with_floor(-1e-4), gbmlab::InputError);
}

TEST_CASE("materials: heating damage leaves its fraction of grain boundaries unbonded, Weibull grains have mean-1 strengths of its spread") {
  auto damaged = load_material(GBMLAB_SOURCE_DIR "/data/dem/marble_intact.toml", {"smooth_joint.damage_fraction=0.3"});
  const auto w = build_world(small_specimen(), damaged);
  const auto& joints = w.contacts.of<SmoothJoint>();
  std::size_t unbonded = 0;
  for (std::size_t r = 0; r < joints.size(); ++r) unbonded += w.contacts.bond[joints.contact[r]] == BondState::none;
  const double share = static_cast<double>(unbonded) / static_cast<double>(joints.size());
  CHECK(share == approx(0.3).epsilon(0.2));  // binomial scatter of a few hundred joints
  CHECK(build_world(small_specimen(), damaged).contacts.bond == w.contacts.bond);  // the same bonds each time (CRN)
  // With an aperture the damaged boundaries, and only they, start open by it.
  const auto open = build_world(small_specimen(), load_material(GBMLAB_SOURCE_DIR "/data/dem/marble_intact.toml",
                                                                {"smooth_joint.damage_fraction=0.3", "smooth_joint.aperture_m=2e-6"}));
  REQUIRE(open.contacts.bond == w.contacts.bond);
  const auto& gaps = open.contacts.of<SmoothJoint>();
  std::size_t opened = 0;
  for (std::size_t r = 0; r < gaps.size(); ++r) opened += gaps.gap[r] == 2e-6 && open.contacts.bond[gaps.contact[r]] == BondState::none;
  CHECK(opened == unbonded);
  // Without damage no boundary is open (an effect's fit may hold the fraction at 0 and move the aperture).
  const auto closed = build_world(small_specimen(), load_material(GBMLAB_SOURCE_DIR "/data/dem/marble_intact.toml",
                                                                  {"smooth_joint.aperture_m=2e-6"}));
  const auto& closed_gaps = closed.contacts.of<SmoothJoint>().gap;
  CHECK(std::all_of(closed_gaps.begin(), closed_gaps.end(), [](double g) { return g == 0; }));
  CHECK_THROWS_WITH_AS(load_material(GBMLAB_SOURCE_DIR "/data/dem/marble_intact.toml", {"smooth_joint.aperture_m=-1e-6"}),
                       doctest::Contains("smooth_joint.aperture_m: must lie in [0, 1e-4] m"), gbmlab::InputError);

  const auto weibull = load_material(GBMLAB_SOURCE_DIR "/data/dem/marble_intact.toml", {"parallel_bond.weibull_modulus=3"});
  const auto v = build_world(small_specimen(), weibull);
  const auto& bonds = v.contacts.of<ParallelBond>();
  double mean = 0, ss = 0;
  for (double g : bonds.strength) mean += g / static_cast<double>(bonds.size());
  for (double g : bonds.strength) ss += (g - mean) * (g - mean);
  const double cov = std::sqrt(ss / static_cast<double>(bonds.size() - 1)) / mean;
  CHECK(mean == approx(1.0).epsilon(0.05));
  // Weibull k = 3: CoV = sqrt(Gamma(1 + 2/k) / Gamma(1 + 1/k)^2 - 1) = 0.363.
  CHECK(cov == approx(0.363).epsilon(0.1));
  CHECK_THROWS_AS(load_material(GBMLAB_SOURCE_DIR "/data/dem/marble_intact.toml", {"parallel_bond.weibull_modulus=0.1"}),
                  gbmlab::InputError);
}

TEST_CASE("lab: a checkpoint of the older format is set aside (the test starts over), one of another test or a foreign file is refused") {
  const auto s = tiny_specimen(1);
  LabDef L;
  L.test = LabTest::ucs;
  auto plain_world = build_world(s, intact());
  const auto plain = run_lab_test(plain_world, L);
  const auto dir = fresh_folder("older_checkpoint");
  const LabCheckpoint cp{dir / "checkpoint.bin", "ucs", 0, 0};
  auto write = [&](std::uint64_t magic) {
    std::ofstream out(cp.path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(&magic), sizeof magic);
    out << "whatever followed";
  };
  write(0x6c61622d73746174ull);  // "lab-stat", the format before the gauges
  auto w = build_world(s, intact());
  const auto again = run_lab_test(w, L, {}, nullptr, cp);
  CHECK(again.peak_stress == plain.peak_stress);
  CHECK(again.records.size() == plain.records.size());
  // A checkpoint of another test: an error, unless its folder's owner says such a one is stale.
  {
    auto w1 = build_world(s, intact());
    const LabCheckpoint other{cp.path, "another test", 0, 0};
    std::atomic<bool> stop{true};  // stopped at once: the checkpoint of "another test" stays
    REQUIRE(run_lab_test(w1, L, {}, &stop, other).interrupted);
    auto w3 = build_world(s, intact());
    CHECK_THROWS_WITH_AS(run_lab_test(w3, L, {}, nullptr, cp), doctest::Contains("a checkpoint of another test"), gbmlab::InputError);
    auto w4 = build_world(s, intact());
    auto replacing = cp;
    replacing.replace_foreign = true;
    CHECK(run_lab_test(w4, L, {}, nullptr, replacing).peak_stress == plain.peak_stress);
  }
  write(0x1234);
  auto w2 = build_world(s, intact());
  CHECK_THROWS_WITH_AS(run_lab_test(w2, L, {}, nullptr, cp), doctest::Contains("not a test checkpoint"), gbmlab::InputError);
}

TEST_CASE("lab: a test interrupted (Ctrl-C) and resumed from its checkpoint gives the uninterrupted run's bits") {
  // The checkpoint written at the interruption once carried the interruption into the resumed
  // run, which then stopped at once and could never finish.
  const auto s = tiny_specimen(2);
  LabDef L;
  L.test = LabTest::ucs;
  L.progress_seconds = 0;  // a progress call every record: the interruption comes at a known one
  auto plain_world = build_world(s, intact());
  const auto plain = run_lab_test(plain_world, L);
  const auto dir = fresh_folder("interrupted_checkpoint");
  const LabCheckpoint cp{dir / "checkpoint.bin", "ucs", 0, 0};
  std::atomic<bool> stop{false};
  int calls = 0;
  auto w = build_world(s, intact());
  const auto first = run_lab_test(w, L, [&](const LabProgress&) { stop = ++calls == 20; }, &stop, cp);
  REQUIRE(first.interrupted);
  REQUIRE(std::filesystem::exists(cp.path));
  stop = false;
  auto w2 = build_world(s, intact());
  const auto resumed = run_lab_test(w2, L, {}, &stop, cp);
  CHECK_FALSE(resumed.interrupted);
  CHECK(resumed.peak_stress == plain.peak_stress);
  CHECK(resumed.steps == plain.steps);
  REQUIRE(resumed.records.size() == plain.records.size());
  CHECK(resumed.records.back().axial_stress == plain.records.back().axial_stress);
  CHECK_FALSE(std::filesystem::exists(cp.path));  // removed once finished
}

TEST_CASE("lab: a tension test interrupted in its quasi-static run resumes to the uninterrupted run's bits") {
  // The probe writes its own checkpoint; the slower run its own, under a fingerprint with its
  // speed. Resumed, the probe runs again without one and the slow run continues from its own.
  const auto s = tiny_specimen(2);
  LabDef L;
  L.test = LabTest::tension;
  L.progress_seconds = 0;
  auto plain_world = build_world(s, intact());
  const auto plain = run_lab_test(plain_world, L);
  REQUIRE(plain.runs >= 2);
  const auto dir = fresh_folder("quasi_static_checkpoint");
  const LabCheckpoint cp{dir / "checkpoint.bin", "tension", 0, 0};
  std::atomic<bool> stop{false};
  int slow_calls = 0;
  auto w = build_world(s, intact());
  const auto first = run_lab_test(
      w, L, [&](const LabProgress& p) { stop = p.stage == std::string("quasi-static run") && ++slow_calls == 10; }, &stop, cp);
  REQUIRE(first.interrupted);
  CHECK(first.runs == 2);
  REQUIRE(std::filesystem::exists(cp.path));
  stop = false;
  auto w2 = build_world(s, intact());
  const auto resumed = run_lab_test(w2, L, {}, &stop, cp);
  CHECK_FALSE(resumed.interrupted);
  CHECK(resumed.runs == plain.runs);
  CHECK(resumed.quasi_static_velocity == plain.quasi_static_velocity);
  CHECK(resumed.peak_stress == plain.peak_stress);
  CHECK(resumed.steps == plain.steps);
  REQUIRE(resumed.records.size() == plain.records.size());
  CHECK(resumed.records.back().axial_stress == plain.records.back().axial_stress);
  CHECK_FALSE(std::filesystem::exists(cp.path));
}
