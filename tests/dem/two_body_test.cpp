// Two-body checks through the whole step (spec section 8, items 1-3): geometry, increments,
// integration and break events, against closed forms.
#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include <cmath>

#include "fixtures.hpp"

using namespace gbmlab::dem;
using namespace gbmlab::dem::testing;

namespace {

LinearDef linear(double E_c, double mu, bool incremental = false) {
  LinearDef d;
  d.E_c = E_c;
  d.kratio = 2.5;
  d.mu = mu;
  d.incremental = incremental;
  return d;
}

BondDef bond() {
  BondDef b;
  b.E_bar = 60e9;
  b.kratio = 2.5;
  b.sigma_c = 150e6;
  b.cohesion = 300e6;
  b.phi_deg = 40;
  return b;
}

// Moves B at (vx, vy) for a given displacement, A fixed.
void drive(World& w, double vx, double vy, double distance) {
  prescribe_velocity(w, 1, vx, vy);
  prepare(w);
  const auto steps = static_cast<std::int64_t>(std::round(distance / (std::hypot(vx, vy) * w.dt)));
  run(w, steps);
}

}  // namespace

TEST_CASE("two disks: static compression gives F = kn overlap under both stiffness rules, slip at mu Fn") {
  for (auto rule : {StiffnessConvention::pfc4, StiffnessConvention::pfc5}) {
    const double RA = 1e-3, RB = 2e-3, E = 1e9;
    auto w = two_disks(RA, RB);
    w.def.stiffness_convention = rule;
    w.def.new_contacts = linear(E, 0.3);
    fix_particle(w, 0);
    drive(w, -1e-3, 0, 2e-6);  // approach along the centre line
    const double overlap = -(w.particles.x[1] - w.particles.x[0] - RA - RB);
    const double kn = rule == StiffnessConvention::pfc4 ? E : 2 * RA * E / (RA + RB);
    REQUIRE(w.contacts.size() == 1);
    CHECK(w.contacts.of<Linear>().kn[w.contacts.row[0]] == approx(kn));
    CHECK(w.contacts.Fn[0] == approx(kn * overlap).epsilon(1e-12));
    CHECK(w.particles.fx[0] == approx(-kn * overlap));  // A is pushed away from B
    // Slide B sideways: the shear force grows elastically, then stays at mu Fn.
    prescribe_velocity(w, 1, 0, 1e-3);
    run(w, 4000);
    CHECK(std::abs(w.contacts.Fs[0]) == approx(0.3 * w.contacts.Fn[0]).epsilon(1e-9));
    CHECK(w.contacts.Fs[0] < 0);  // opposes B's motion along +t
  }
}

TEST_CASE("parallel bond: pulled apart, it breaks at sigma_c A and reports a tensile break") {
  auto w = two_disks(1e-3, 1e-3);
  add_contact<ParallelBond>(w, 0, 1, {linear(60e9, 0.5, true), bond()});
  fix_particle(w, 0);
  drive(w, 1e-2, 0, 1e-5);
  REQUIRE(w.events.size() == 1);
  const auto& e = w.events[0];
  CHECK(e.mode == BreakMode::tension);
  CHECK(e.model == model_id<ParallelBond>);
  const double A = 2 * 1e-3 * 1.0;
  const double per_step = w.contacts.of<ParallelBond>().kn_bar[0] * A * 1e-2 * w.dt;
  CHECK(-e.Fn == approx(150e6 * A).epsilon(per_step / (150e6 * A) + 1e-9));
  CHECK(w.contacts.bond[0] == BondState::broken_tension);
}

TEST_CASE("parallel bond: pure bending (opposite spins, equal disks) breaks at |M| R/I = sigma_c") {
  auto w = two_disks(1e-3, 1e-3);
  add_contact<ParallelBond>(w, 0, 1, {linear(60e9, 0.5, true), bond()});
  prescribe_velocity(w, 0, 0, 0, -2.0);
  prescribe_velocity(w, 1, 0, 0, 2.0);
  prepare(w);
  for (int k = 0; k < 200000 && w.events.empty(); ++k) step(w);
  REQUIRE(w.events.size() == 1);
  const auto& e = w.events[0];
  CHECK(e.mode == BreakMode::tension);
  const double R = 1e-3, I = 2.0 / 3.0 * R * R * R;
  CHECK(std::abs(e.M) * R / I == approx(150e6).epsilon(2e-3));
  CHECK(std::abs(e.Fs) < 1e-9 * std::abs(e.M) / R);  // no shear at the contact point
}

TEST_CASE("parallel bond: sheared under compression it breaks at c + (Fn/A) tan(phi), in shear") {
  auto w = two_disks(1e-3, 1e-3);
  add_contact<ParallelBond>(w, 0, 1, {linear(60e9, 0.5, true), bond()});
  fix_particle(w, 0);
  drive(w, -1e-2, 0, 1e-6);
  REQUIRE(w.events.empty());
  const double A = 2e-3, Fn = w.contacts.state(0).bond_Fn;
  CHECK(Fn > 0);
  prescribe_velocity(w, 1, 0, 1e-2);
  for (int k = 0; k < 400000 && w.events.empty(); ++k) step(w);
  REQUIRE(w.events.size() == 1);
  const auto& e = w.events[0];
  CHECK(e.mode == BreakMode::shear);
  CHECK(std::abs(e.Fs) / A == approx(300e6 + e.Fn / A * std::tan(40 * M_PI / 180)).epsilon(2e-3));
  CHECK(w.contacts.bond[0] == BondState::broken_shear);
}

namespace {
// A smooth joint with a horizontal plane between two disks whose centre line is 30 degrees off
// the joint normal.
World inclined_pair(double psi_deg, bool bonded, double aperture = 0, bool large_strain = false) {
  const double R = 1e-3, d = 2 * R;
  World w;
  add_particle(w, 0, 0, R, kDensity);
  add_particle(w, d * std::sin(M_PI / 6), d * std::cos(M_PI / 6), R, kDensity);
  JointDef j;
  j.nx = 0, j.ny = 1;
  j.kn = 1e13, j.ks = 4e12;
  j.sigma_b = 5e6, j.cohesion = 50e6, j.phi_b_deg = 35;
  j.mu = 0.5;
  j.psi_deg = psi_deg;
  j.bonded = bonded;
  j.aperture = aperture;
  j.large_strain = large_strain;
  add_contact<SmoothJoint>(w, 0, 1, j);
  fix_particle(w, 0);
  return w;
}
}  // namespace

TEST_CASE("smooth joint: sliding along the joint plane makes no normal force, unlike a linear contact") {
  auto w = inclined_pair(0, true);
  const double x_start = w.particles.x[1];
  drive(w, -1e-3, 0, 1e-7);  // along t_j = (-1, 0)
  const double slid = x_start - w.particles.x[1];
  CHECK(w.contacts.Fn[0] == 0.0);
  CHECK(w.contacts.Fs[0] == approx(-w.contacts.of<SmoothJoint>().Ks[0] * slid).epsilon(1e-9));
  // Same motion with a linear contact: moving B along -x shortens the centre line, so it pushes.
  auto lin = two_disks(1e-3, 1e-3);
  lin.particles.x[1] = x_start, lin.particles.y[1] = w.particles.y[1];
  lin.def.new_contacts = linear(1e9, 0.5);
  fix_particle(lin, 0);
  drive(lin, -1e-3, 0, 1e-7);
  const double overlap = 2e-3 - std::hypot(lin.particles.x[1], lin.particles.y[1]);
  const double slid_lin = x_start - lin.particles.x[1];  // its own: another timestep, another whole number of steps
  CHECK(overlap == approx(slid_lin * std::sin(M_PI / 6)).epsilon(1e-3));
  CHECK(lin.contacts.Fn[0] == approx(1e9 * overlap).epsilon(1e-12));
}

TEST_CASE("smooth joint: with dilation the normal force rises by Kn tan(psi) per unit plastic slip") {
  const double psi = 8.0;
  auto w = inclined_pair(psi, false);
  const double y_start = w.particles.y[1];
  drive(w, 0, -1e-3, 1e-7);  // close the joint along -n_j
  const double Fn0 = w.contacts.Fn[0];
  CHECK(Fn0 == approx(w.contacts.of<SmoothJoint>().Kn[0] * (y_start - w.particles.y[1])).epsilon(1e-9));
  prescribe_velocity(w, 1, -1e-3, 0);
  run(w, 2000);  // past the elastic range: sliding
  const double Fn1 = w.contacts.Fn[0], x1 = w.particles.x[1];
  run(w, 2000);
  const double rate = (w.contacts.Fn[0] - Fn1) / (x1 - w.particles.x[1]);
  // dFn = Kn tan(psi) du_p while the growing cap mu Fn stores du_e = mu dFn / Ks elastically.
  const double Kn = w.contacts.of<SmoothJoint>().Kn[0], Ks = w.contacts.of<SmoothJoint>().Ks[0], t = std::tan(psi * M_PI / 180);
  CHECK(rate == approx(Kn * t / (1 + 0.5 * Kn * t / Ks)).epsilon(1e-6));
  CHECK(std::abs(w.contacts.Fs[0]) == approx(0.5 * w.contacts.Fn[0]).epsilon(1e-3));
}

TEST_CASE("smooth joint: an unbonded joint with an aperture carries nothing until closed by it, then Kn per unit closure") {
  const double g0 = 2e-7;
  auto w = inclined_pair(0, false, g0);
  const double y_start = w.particles.y[1];
  drive(w, 0, -1e-3, 0.9 * g0);  // close 90 % of the aperture along -n_j
  CHECK(w.contacts.Fn[0] == 0.0);
  CHECK(w.contacts.of<SmoothJoint>().gap[0] == approx(g0 - (y_start - w.particles.y[1])).epsilon(1e-9));
  drive(w, 0, -1e-3, 0.2 * g0);  // and 10 % beyond it
  const double closed = y_start - w.particles.y[1];
  REQUIRE(closed > g0);
  CHECK(w.contacts.Fn[0] == approx(w.contacts.of<SmoothJoint>().Kn[0] * (closed - g0)).epsilon(1e-9));
  CHECK_THROWS_WITH_AS(inclined_pair(0, true, g0), doctest::Contains("only an unbonded one has an aperture"), gbmlab::InputError);
}

TEST_CASE("smooth joint: in large-strain mode an unbonded joint that opened is deleted, the pair meets again as a linear contact") {
  for (const bool large : {false, true}) {
    auto w = inclined_pair(0, false, 0, large);
    w.def.skin = 2e-8;  // rebuilds every 1e-8 m of motion
    w.def.new_contacts = linear(1e9, 0.5);
    prepare(w);
    w.def.dt = w.dt;  // the joint's timestep throughout: with no contact the automatic one has no stiffness to follow
    drive(w, 0, 1e-3, 3e-7);  // open along n_j, well past the skin
    CHECK(w.contacts.size() == (large ? 0u : 1u));
    drive(w, 0, -1e-3, 6e-7);  // and close it again, 3e-7 into overlap along n_j
    REQUIRE(w.contacts.size() == 1);
    CHECK(w.contacts.model[0] == (large ? model_id<Linear> : model_id<SmoothJoint>));
    if (large) {  // the centre line is 30 deg off n_j: F = k_n (overlap along it)
      const double overlap = 2e-3 - std::hypot(w.particles.x[1], w.particles.y[1]);
      CHECK(w.contacts.Fn[0] == approx(1e9 * overlap).epsilon(1e-6));
    } else {
      CHECK(w.contacts.Fn[0] > 0);
    }
  }
}

TEST_CASE("smooth joint: bonded, it breaks in tension at sigma_b A and in shear at (C_b + sigma tan phi_b) A") {
  auto w = inclined_pair(0, true);
  drive(w, 0, 1e-2, 1e-6);  // open along n_j
  REQUIRE(w.events.size() == 1);
  CHECK(w.events[0].mode == BreakMode::tension);
  CHECK(w.events[0].model == model_id<SmoothJoint>);
  const double A = w.contacts.of<SmoothJoint>().A[0];
  CHECK(-w.events[0].Fn / A == approx(5e6).epsilon(0.01));

  auto s = inclined_pair(0, true);
  drive(s, 0, -1e-2, 2e-8);  // compress a little
  const double sigma = s.contacts.Fn[0] / A;
  prescribe_velocity(s, 1, 1e-2, 0);
  for (int k = 0; k < 400000 && s.events.empty(); ++k) step(s);
  REQUIRE(s.events.size() == 1);
  CHECK(s.events[0].mode == BreakMode::shear);
  CHECK(std::abs(s.events[0].Fs) / A == approx(50e6 + sigma * std::tan(35 * M_PI / 180)).epsilon(0.01));
}
