// Golden values (Box2D's EXPECTED_HASH practice): a breaking bonded scene and small grain-based
// lab tests, with their final state hash and their results written as literals. A refactor must
// keep every one of them bit-identical; a change that must move them is its own commit that says
// why (and updates this file). The lab tests run fixed loading at 0.025 m/s, the settings the
// values were pinned with.
// Moved once, on purpose: the post-peak stop now needs 5 records in a row below the stop fraction
// (a granulated specimen at 35 MPa stopped on a slip burst at 6.9 MPa): each test runs 800 steps
// longer; peak, E, nu and the cracks at the peak are the same bits.
// Moved again, on purpose: the stop also needs the axial strain 20 % past the peak's (the adaptive
// loading slows near a peak until 5 records are 2 % of the peak strain; a granulated specimen at
// 35 MPa stopped so at a 5 MPa slip drop): the UCS test runs 8,600 steps longer, the biaxial one
// 29,400; peak, E, nu and the cracks at the peak are again the same bits.
#include <doctest/doctest.h>

#include <cstdio>

#include "dem/lab/lab.hpp"
#include "dem/lab/specimen.hpp"
#include "dem/engine/step.hpp"
#include "fixtures.hpp"

using namespace gbmlab::dem;
using namespace gbmlab::dem::testing;

namespace {

void print_golden(const char* what, std::uint64_t hash, const LabResult* r) {
  std::printf("golden %s: hash 0x%016llxull", what, static_cast<unsigned long long>(hash));
  if (r)
    std::printf(" peak %.17g E %.17g nu %.17g steps %lld cracks %zu %zu %zu %zu at peak %zu", r->peak_stress, r->E, r->nu,
                static_cast<long long>(r->steps), r->cracks.inter_tensile, r->cracks.inter_shear, r->cracks.intra_tensile,
                r->cracks.intra_shear, r->cracks_at_peak.total());
  std::printf("\n");
}

LabResult lab_run(const char* material, LabTest test, double sigma3, std::uint64_t seed, std::uint64_t& hash) {
  const auto m = load_material(std::string(GBMLAB_SOURCE_DIR "/data/dem/") + material);
  SpecimenDef d;
  d.width = 4e-3, d.height = 10e-3, d.seed = seed;
  auto w = build_world(make_specimen(m, d), m);
  LabDef L;
  L.test = test;
  L.sigma3 = sigma3;
  L.loading = Loading::fixed;  // the settings the values were pinned with
  L.platen_velocity = 0.025;
  auto r = run_lab_test(w, L);
  hash = state_hash(w);
  return r;
}

}  // namespace

TEST_CASE("golden: a crushed bonded lattice (bonds break, contacts form) keeps its state hash") {
  LinearDef lin;
  lin.E_c = 30e9, lin.kratio = 2.5, lin.mu = 0.5, lin.incremental = true;
  BondDef bond;
  bond.E_bar = 30e9, bond.kratio = 2.5, bond.sigma_c = 20e6, bond.cohesion = 40e6, bond.phi_deg = 30;
  auto L = bonded_lattice(30, 20, 1e-3, lin, bond, 0.05, 7);
  auto& w = L.world;
  LinearDef fresh = lin;
  fresh.incremental = false;
  w.def.new_contacts = fresh;
  for (int c = 0; c < L.cols; ++c) {
    fix_particle(w, L.at(0, c));
    prescribe_velocity(w, L.at(L.rows - 1, c), 0, -2.0);
  }
  run(w, 6000);
  const auto hash = state_hash(w);
  print_golden("lattice", hash, nullptr);
  CHECK(w.events.size() == 1274u);
  CHECK(hash == 0x4fca672a1cc96b0full);
}

TEST_CASE("golden: a small grain-based UCS test of the intact marble keeps its hash, peak, E and cracks") {
  std::uint64_t hash = 0;
  const auto r = lab_run("marble_intact.toml", LabTest::ucs, 0, 7, hash);
  print_golden("intact ucs", hash, &r);
  CHECK(hash == 0x016f7098586e9bf7ull);
  CHECK(r.peak_stress == 128199281.71320553);
  CHECK(r.E == 60032019674.00248);
  CHECK(r.nu == 0.41049518480350256);
  CHECK(r.steps == 57400);
  CHECK(r.cracks.inter_tensile == 55);
  CHECK(r.cracks.inter_shear == 29);
  CHECK(r.cracks.intra_tensile == 28);
  CHECK(r.cracks.intra_shear == 0);
  CHECK(r.cracks_at_peak.total() == 52);
}

TEST_CASE("golden: a small biaxial test of the granulated marble keeps its hash, peak, E and cracks") {
  std::uint64_t hash = 0;
  const auto r = lab_run("marble_granulated.toml", LabTest::biaxial, 5e6, 7, hash);
  print_golden("granulated biaxial 5 MPa", hash, &r);
  CHECK(hash == 0x3f55a50cd6397528ull);
  CHECK(r.peak_stress == 117268903.27226219);
  CHECK(r.E == 15200479759.121618);
  CHECK(r.nu == 0.35448172506693354);
  CHECK(r.steps == 186634);
  CHECK(r.cracks.inter_tensile == 0);
  CHECK(r.cracks.inter_shear == 54);
  CHECK(r.cracks.intra_tensile == 25);
  CHECK(r.cracks.intra_shear == 0);
  CHECK(r.cracks_at_peak.total() == 53);
}
