// Each force law on a single pair against its closed form (spec section 8, items 1-3).
#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include <cmath>

#include "dem/engine/contact_models.hpp"

using namespace gbmlab::dem;

TEST_CASE("linear: F = kn overlap, no tension, Coulomb slip at mu Fn") {
  const LinearParams p{2e9, 1e9, 0.5, false};
  CHECK(linear_contact(p, {}, -1e-6, {}).Fn == approx(2e3));
  CHECK(linear_contact(p, {5, 3}, 1e-9, {}).Fn == 0.0);
  CHECK(linear_contact(p, {5, 3}, 1e-9, {}).Fs == 0.0);  // an open contact forgets its shear force
  LinearForce f{};
  double slid = 0;
  for (int k = 0; k < 100; ++k) {
    f = linear_contact(p, f, -1e-6, {0, 1e-8, 0});
    slid += 1e-8;
    if (std::abs(f.Fs) < 0.5 * 2e3) CHECK(f.Fs == approx(-1e9 * slid));  // sticking: elastic
  }
  CHECK(f.Fs == approx(-0.5 * 2e3));  // slipping at mu Fn, opposing B's motion
  const LinearParams inc{2e9, 1e9, 0.5, true};
  auto g = linear_contact(inc, {}, -1e-6, {3e-7, 0, 0});
  CHECK(g.Fn == approx(600.0));  // incremental: from zero at creation, not from the overlap
  g = linear_contact(inc, g, -1e-6, {-5e-7, 0, 0});
  CHECK(g.Fn == 0.0);  // clamped, never tensile
}

TEST_CASE("linear: the PFC4 series rule and the PFC5 deformability rule for unequal radii") {
  const double E = 60e9, t = 1, RA = 0.12e-3, RB = 0.2e-3;
  CHECK(linear_kn(StiffnessConvention::pfc4, E, RA, RB, t) == approx(t * E));
  CHECK(linear_kn(StiffnessConvention::pfc4, E, RA, RA, t) == approx(t * E));
  CHECK(linear_kn(StiffnessConvention::pfc5, E, RA, RA, t) == approx(t * E));
  const double ratio = linear_kn(StiffnessConvention::pfc5, E, RA, RB, t) / linear_kn(StiffnessConvention::pfc4, E, RA, RB, t);
  CHECK(ratio == approx(2 * RA / (RA + RB)).epsilon(1e-14));
  CHECK(ratio == approx(0.75).epsilon(0.01));
}

TEST_CASE("parallel bond: tension breaks at sigma_c A, in tension mode") {
  const BondParams p{1e14, 4e13, 1e-4, 1, 150e6, 300e6, std::tan(40 * M_PI / 180), 1};
  const double A = p.area(), step = 1e-10;
  BondForce f{};
  for (int k = 0; k < 100000; ++k) {
    const auto u = parallel_bond(p, f, {-step, 0, 0});
    if (u.broke != BreakMode::none) {
      CHECK(u.broke == BreakMode::tension);
      CHECK(-u.at_break.Fn == approx(150e6 * A).epsilon(p.kn * A * step / (150e6 * A)));
      CHECK(u.force.Fn == 0.0);
      return;
    }
    f = u.force;
  }
  FAIL("never broke");
}

TEST_CASE("parallel bond: pure bending breaks when beta |M| R/I = sigma_c") {
  for (double beta : {1.0, 0.5}) {
    const BondParams p{1e14, 4e13, 1e-4, 1, 150e6, 300e6, std::tan(40 * M_PI / 180), beta};
    BondForce f{};
    bool broke = false;
    for (int k = 0; k < 1000000 && !broke; ++k) {
      const auto u = parallel_bond(p, f, {0, 0, 1e-7});
      if (u.broke != BreakMode::none) {
        broke = true;
        CHECK(u.broke == BreakMode::tension);
        CHECK(beta * std::abs(u.at_break.M) * p.R / p.inertia() == approx(150e6).epsilon(1e-4));
      }
      f = u.force;
    }
    CHECK(broke);
  }
}

TEST_CASE("parallel bond: shear under compression breaks at c + (Fn/A) tan(phi), in shear mode") {
  const double tan_phi = std::tan(40 * M_PI / 180);
  const BondParams p{1e14, 4e13, 1e-4, 1, 150e6, 300e6, tan_phi, 1};
  const double A = p.area();
  BondForce f = parallel_bond(p, {}, {1e-6, 0, 0}).force;  // compression first
  const double sigma_n = f.Fn / A;
  CHECK(sigma_n == approx(1e14 * 1e-6));
  for (int k = 0; k < 1000000; ++k) {
    const auto u = parallel_bond(p, f, {0, 2e-10, 0});
    if (u.broke != BreakMode::none) {
      CHECK(u.broke == BreakMode::shear);
      CHECK(std::abs(u.at_break.Fs) / A == approx(300e6 + sigma_n * tan_phi).epsilon(1e-4));
      return;
    }
    f = u.force;
  }
  FAIL("never broke");
}

TEST_CASE("smooth joint: bonded strength in tension and shear") {
  const double A = 2e-4, tan_phi_b = std::tan(35 * M_PI / 180);
  const JointParams p{1e10, 4e9, A, 5e6, 50e6, tan_phi_b, tan_phi_b, 0};
  JointState s{};
  JointUpdate u;
  int steps = 0;
  for (; steps < 100000 && u.broke == BreakMode::none; ++steps) {
    u = smooth_joint(p, s, {-1e-9, 0, 0});
    if (u.broke == BreakMode::none) s = u.state;
  }
  // sigma_b A = 5 MPa x 2e-4 m^2 = 1 kN, reached after 1 kN / (Kn 1 nm) = 100 increments.
  REQUIRE(u.broke == BreakMode::tension);
  CHECK(steps == 100);
  CHECK(-u.Fn_at_break == approx(1e3).epsilon(1e-9));
  CHECK_FALSE(u.state.bonded);
  CHECK(u.state.gap == approx(1e-7));  // left open by its elastic stretch, 1 kN / Kn
  s = smooth_joint(p, {}, {2e-6, 0, 0}).state;  // compressed: sigma = Kn 2e-6 / A
  const double sigma = s.Fn / A;
  for (int k = 0; k < 1000000; ++k) {
    const auto sheared = smooth_joint(p, s, {0, 1e-9, 0});
    if (sheared.broke != BreakMode::none) {
      CHECK(sheared.broke == BreakMode::shear);
      CHECK(std::abs(sheared.Fs_at_break) / A == approx(50e6 + sigma * tan_phi_b).epsilon(1e-3));
      CHECK(std::abs(sheared.state.Fs) == approx(p.mu * sheared.state.Fn));  // capped in the same step
      return;
    }
    s = sheared.state;
  }
  FAIL("never broke in shear");
}

TEST_CASE("smooth joint: unbonded sliding, dilation Kn tan(psi) per unit plastic slip, no tension") {
  const double psi = 10 * M_PI / 180;
  const JointParams p{1e10, 4e9, 2e-4, 0, 0, 0, 0.5, std::tan(psi)};
  JointState s{0, 0, 0, false};
  s = smooth_joint(p, s, {1e-6, 0, 0}).state;
  const double Fn0 = s.Fn;
  CHECK(Fn0 == approx(1e4));
  double plastic = 0;
  for (int k = 0; k < 2000; ++k) {
    const auto u = smooth_joint(p, s, {0, 1e-8, 0});
    plastic += u.plastic_slip;
    s = u.state;
  }
  CHECK(plastic > 0);
  CHECK(s.Fn - Fn0 == approx(p.Kn * std::tan(psi) * plastic).epsilon(1e-9));
  // capped at mu Fn before this step's dilation raised Fn
  CHECK(std::abs(s.Fs) == approx(0.5 * s.Fn).epsilon(1e-3));
  CHECK(std::abs(s.Fs) < 0.5 * s.Fn);
  // No dilation: the normal force does not move while sliding.
  const JointParams flat{1e10, 4e9, 2e-4, 0, 0, 0, 0.5, 0};
  auto f = smooth_joint(flat, {0, 0, 0, false}, {1e-6, 0, 0}).state;
  for (int k = 0; k < 2000; ++k) f = smooth_joint(flat, f, {0, 1e-8, 0}).state;
  CHECK(f.Fn == approx(1e4).epsilon(1e-12));
  // Opening: no tension, and the gap must close before force returns.
  auto o = smooth_joint(flat, f, {-3e-6, 0, 0});
  CHECK(o.state.Fn == 0.0);
  CHECK(o.state.gap == approx(2e-6));
  o = smooth_joint(flat, o.state, {1.5e-6, 0, 0});
  CHECK(o.state.Fn == 0.0);
  o = smooth_joint(flat, o.state, {1.0e-6, 0, 0});
  CHECK(o.state.Fn == approx(flat.Kn * 0.5e-6));
}

TEST_CASE("smooth joint: inherited stiffness per area, by hand for a 0.12 / 0.2 mm pair") {
  // A = 2 x 0.12 mm x 1 m = 0.24e-3 m^2; pfc4 k_lin = t E_c = 60 GN/m, so k_lin / A = 2.5e14 Pa/m;
  // k_pb = 60 GPa / 0.32 mm = 1.875e14 Pa/m; intact factor 0.6 -> 0.6 x 4.375e14 = 2.625e14 Pa/m.
  // Shear with both ratios 2.5: 0.6 x (1e14 + 0.75e14) = 1.05e14 Pa/m.
  const JointInheritance intact{0.6, 60e9, 2.5, 60e9, 2.5, StiffnessConvention::pfc4};
  const auto [kn, ks] = inherited_joint_stiffness(intact, 1.0, 0.12e-3, 0.2e-3, 1.0);
  CHECK(kn == approx(2.625e14).epsilon(1e-12));
  CHECK(ks == approx(1.05e14).epsilon(1e-12));
  // pfc5: k_lin = 2 r_min t E_c / (R_A + R_B) = 45 GN/m -> k_lin / A = 1.875e14; 0.6 x 3.75e14.
  auto pfc5 = intact;
  pfc5.convention = StiffnessConvention::pfc5;
  CHECK(inherited_joint_stiffness(pfc5, 1.0, 0.12e-3, 0.2e-3, 1.0).first == approx(2.25e14).epsilon(1e-12));
  // A larger joint radius (lambda 2) halves the linear share: 0.6 x (1.25e14 + 1.875e14).
  CHECK(inherited_joint_stiffness(intact, 2.0, 0.12e-3, 0.2e-3, 1.0).first == approx(1.875e14).epsilon(1e-12));
}
