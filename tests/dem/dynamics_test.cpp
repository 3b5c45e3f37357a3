// Integration and damping (spec section 8, items 4 and energy), and instability detection.
#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/error.hpp"
#include "fixtures.hpp"

using namespace gbmlab::dem;
using namespace gbmlab::dem::testing;

namespace {

// A disk pushed by a constant force into a fixed one oscillates about overlap F/kn. Returns the
// ratios of successive extremal distances from equilibrium (parabolic peak interpolation).
std::vector<double> half_cycle_ratios(double alpha, double dt_fraction) {
  auto w = two_disks(1e-3, 1e-3);
  w.def.damping = alpha;
  LinearDef lin;
  lin.kn = 1e9, lin.ks = 4e8, lin.mu = 0.5;
  w.def.new_contacts = lin;
  fix_particle(w, 0);
  const double F = 100.0, eq = F / 1e9;
  apply_force(w, 1, -F, 0);
  prepare(w);
  w.def.dt = dt_fraction * w.dt_critical;
  w.dt = *w.def.dt;
  std::vector<double> dev;
  for (int k = 0; k < 20000; ++k) {
    step(w);
    dev.push_back(-(w.particles.x[1] - 2e-3) - eq);  // overlap - equilibrium
  }
  std::vector<double> peaks;
  for (std::size_t k = 1; k + 1 < dev.size() && peaks.size() < 6; ++k) {
    const double a = dev[k - 1], b = dev[k], c = dev[k + 1];
    if (std::abs(b) >= std::abs(a) && std::abs(b) > std::abs(c) && std::abs(b) > 1e-6 * eq) {
      const double denom = a - 2 * b + c;  // vertex of the parabola through the three samples
      peaks.push_back(std::abs(denom != 0 ? b - 0.125 * (c - a) * (c - a) / denom : b));
    }
  }
  std::vector<double> ratios;
  for (std::size_t k = 1; k < peaks.size(); ++k) ratios.push_back(peaks[k] / peaks[k - 1]);
  return ratios;
}

}  // namespace

TEST_CASE("damping: local damping shrinks each half cycle by sqrt((1-a)/(1+a)), whatever the timestep") {
  const double alpha = 0.7, expected = std::sqrt((1 - alpha) / (1 + alpha));
  for (double fraction : {0.05, 0.0125}) {
    const auto ratios = half_cycle_ratios(alpha, fraction);
    REQUIRE(ratios.size() >= 3);
    for (double r : ratios) {
      CAPTURE(fraction);
      CHECK(r == approx(expected).epsilon(0.02));
    }
  }
  const auto undamped = half_cycle_ratios(0.0, 0.05);
  REQUIRE_FALSE(undamped.empty());
  CHECK(undamped[0] == approx(1.0).epsilon(1e-3));
}

namespace {

// Worst relative departure from the initial energy over 1e5 steps of an undamped, prestressed,
// bonded lattice set vibrating, at dt = fraction x critical: fixed at the start, or automatic
// (WorldDef::safety_factor, recomputed at every rebuild).
double worst_energy_error(double fraction, double* exchanged = nullptr, bool automatic = false) {
  // Pre-overlapped linear parts (absolute mode, softer than the bonds) stay closed all along: a
  // contact that opens drops its stored shear energy, which is physics, not integration error.
  LinearDef lin;
  lin.E_c = 6e9, lin.kratio = 2.5, lin.mu = 100;
  BondDef bond;
  bond.E_bar = 60e9, bond.kratio = 2.5, bond.sigma_c = 1e12, bond.cohesion = 1e12, bond.phi_deg = 40;
  auto L = bonded_lattice(6, 6, 1e-3, lin, bond);
  auto& w = L.world;
  for (auto& r : w.particles.radius) r *= 1.002;
  w.def.damping = 0;
  w.def.new_contacts = lin;
  for (std::uint32_t q = 0; q < w.particles.size(); ++q) {
    const double x = w.particles.x[q] - 5e-3, y = w.particles.y[q] - 4.3e-3;
    set_velocity(w, q, 0.02 * x / 5e-3 + 0.01 * y / 4.3e-3, -0.015 * y / 4.3e-3, 3.0 * std::sin(q));
  }
  if (automatic) {
    w.def.safety_factor = fraction;
    prepare(w);
  } else {
    prepare(w);
    w.def.dt = fraction * w.dt_critical;
    w.dt = *w.def.dt;
  }
  // Energy at whole steps: strain energy at x_n, kinetic energy from the mean of the half-step
  // velocities either side (leapfrog's own second-order estimate).
  auto total_over_step = [&] {
    const double strain = energy(w).strain;
    const auto vx = w.particles.vx, vy = w.particles.vy, om = w.particles.w;
    step(w);
    double kinetic = 0;
    for (std::size_t q = 0; q < vx.size(); ++q) {
      const double ux = 0.5 * (vx[q] + w.particles.vx[q]), uy = 0.5 * (vy[q] + w.particles.vy[q]);
      const double wq = 0.5 * (om[q] + w.particles.w[q]);
      kinetic += 0.5 * w.particles.mass[q] * (ux * ux + uy * uy) + 0.5 * w.particles.inertia[q] * wq * wq;
    }
    return strain + kinetic;
  };
  const double E0 = total_over_step();
  double worst = 0, lowest = energy(w).strain, highest = lowest;
  while (w.step < 100000) {
    run(w, 99);
    worst = std::max(worst, std::abs(total_over_step() - E0) / E0);
    const double s = energy(w).strain;
    lowest = std::min(lowest, s), highest = std::max(highest, s);
  }
  REQUIRE(w.events.empty());
  if (exchanged) *exchanged = (highest - lowest) / E0;
  return worst;
}

}  // namespace

TEST_CASE("energy: a bonded elastic assembly without damping conserves energy to 0.1 % over 1e5 steps") {
  double exchanged = 0;
  const double fine = worst_energy_error(0.1, &exchanged);
  CHECK(fine < 1e-3);
  CHECK(exchanged > 0.05);  // energy really moved between strain and motion
  // The error is the integrator's bounded O(dt^2) oscillation, not a drift or a force-law leak:
  // doubling dt quadruples it (at the default 0.8 x critical it is a few per cent).
  const double coarse = worst_energy_error(0.2);
  CHECK(coarse / fine == approx(4.0).epsilon(0.25));
}

TEST_CASE("instability: a fixed timestep above critical is refused, naming the particle") {
  auto w = two_disks(1e-3, 1e-3);
  LinearDef lin;
  lin.E_c = 60e9;
  w.def.new_contacts = lin;
  w.def.dt = 1e-3;
  CHECK_THROWS_WITH_AS(prepare(w), doctest::Contains("exceeds the critical timestep"), gbmlab::InputError);
  try {
    prepare(w);
  } catch (const gbmlab::InputError& e) {
    CHECK(std::string(e.what()).find("set by particle") != std::string::npos);
    CHECK(e.field() == "dt_s");
  }
}

TEST_CASE("instability: a blow-up stops the run with the step and the particle") {
  auto w = two_disks(1e-3, 1e-3);
  LinearDef lin;
  lin.E_c = 60e9;
  w.def.new_contacts = lin;
  prepare(w);
  w.particles.vx[1] = 1e4;  // ~ a radius per step
  CHECK_THROWS_WITH_AS(run(w, 200), doctest::Contains("blow-up: particle 1"), SimulationError);
}

TEST_CASE("settings: bad world definitions are refused with the field name") {
  auto w = two_disks(1e-3, 1e-3);
  w.def.damping = 1.2;
  CHECK_THROWS_WITH_AS(prepare(w), "damping: must lie in [0, 1), got 1.2", gbmlab::InputError);
  CHECK_THROWS_AS(add_particle(w, 0, 0, -1, 2700), gbmlab::InputError);
  CHECK_THROWS_AS(add_contact<Linear>(w, 0, 7, LinearDef{1e9}), gbmlab::InputError);
  CHECK_THROWS_AS(add_contact<Linear>(w, 0, 0, LinearDef{1e9}), gbmlab::InputError);
}

TEST_CASE("density scaling: any timestep is stable, and the static equilibrium is the real one") {
  auto strain_under_load = [](bool scaled, std::int64_t steps) {
    LinearDef lin;
    lin.E_c = 30e9, lin.kratio = 2.5, lin.mu = 100, lin.incremental = true;
    BondDef bond;
    bond.E_bar = 30e9, bond.kratio = 2.5, bond.sigma_c = 1e12, bond.cohesion = 1e12, bond.phi_deg = 40;
    auto L = bonded_lattice(9, 8, 1e-3, lin, bond);
    auto& w = L.world;
    w.def.new_contacts = lin;
    if (scaled) {
      w.def.density_scaling = true;
      w.def.dt = 1.0;  // [s]: ten million times the real critical step
    }
    for (int c = 0; c < L.cols; ++c) {
      apply_force(w, L.at(0, c), 0, 1e3);
      apply_force(w, L.at(L.rows - 1, c), 0, -1e3);
    }
    const double h0 = w.particles.y[L.at(L.rows - 1, 3)] - w.particles.y[L.at(0, 3)];
    run(w, steps);
    return (w.particles.y[L.at(L.rows - 1, 3)] - w.particles.y[L.at(0, 3)] - h0) / h0;
  };
  const double real = strain_under_load(false, 40000), scaled = strain_under_load(true, 4000);
  CHECK(real < 0);
  CHECK(scaled == approx(real).epsilon(1e-3));
}

TEST_CASE("timestep: the automatic step up to sqrt 2 of the estimate keeps the energy error bounded, as dt squared, and beyond it is refused") {
  // sqrt 2 times the estimate sqrt(m / k_tran) is a lower bound of the stable step (Gershgorin),
  // so there the leapfrog's bounded oscillation still scales as dt^2 from PFC's 0.8.
  const double pfc = worst_energy_error(0.8, nullptr, true), edge = worst_energy_error(kMaxSafetyFactor, nullptr, true);
  CHECK(edge / pfc == approx(kMaxSafetyFactor * kMaxSafetyFactor / (0.8 * 0.8)).epsilon(0.25));
  CHECK(edge < 0.15);
  auto w = two_disks(1e-3, 1e-3);
  LinearDef lin;
  lin.E_c = 60e9;
  w.def.new_contacts = lin;
  w.def.safety_factor = 1.5;
  CHECK_THROWS_WITH_AS(prepare(w), doctest::Contains("safety_factor: must lie in (0, 1.414], got 1.5"), gbmlab::InputError);
  // The one range check the engine, the lab and the cli share, each naming its own field.
  CHECK_NOTHROW(require_safety_factor(kMaxSafetyFactor, "f"));
  CHECK_THROWS_WITH_AS(require_safety_factor(0, "--dt-safety"), doctest::Contains("--dt-safety: must lie in (0, 1.414], got 0"), gbmlab::InputError);
  CHECK_THROWS_AS(require_safety_factor(std::nan(""), "f"), gbmlab::InputError);
}
