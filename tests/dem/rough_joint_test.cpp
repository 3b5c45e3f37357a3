// The rough grain-boundary law (Patton with asperity wear) on one joint, against closed forms:
// the four checks of shared/specs/rough-joint.md section 5, before any specimen uses it.
#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include <cmath>

#include "dem/engine/contact_models.hpp"
#include "dem/engine/scene.hpp"
#include "fixtures.hpp"

using namespace gbmlab::dem;
using namespace gbmlab::dem::testing;

namespace {

constexpr double kTan50 = 1.19175359259421;    // tan(phi_r + i) for phi_r = 30, i = 20 deg
constexpr double kTan30 = 0.5773502691896257;  // tan(phi_r)
constexpr double kTan20 = 0.36397023426620234; // tan(i)

// An unbonded joint of area 1e-3 m^2, Kn 1 GN/m, Ks 0.4 GN/m.
const JointParams kJoint{1e9, 4e8, 1e-3, 0, 0, 0, 0, 0};

RoughProps roughness(double sigma_T, double u_c) {
  JointDef j;
  j.kn = 1, j.ks = 1;
  RoughnessDef r;
  r.phi_r_deg = 30, r.i_deg = 20, r.sigma_T = sigma_T, r.u_c = u_c;
  return rough_props(j, r);
}

struct Slide {
  JointState s;
  double u_p = 0;      // accumulated plastic slip [m]
  double opening = 0;  // normal opening let out to hold the load [m]
};

// One shear increment du; hold_load: afterwards the blocks move apart until the normal load is
// back at Fn0 (constant normal load), else they are held (the joint's own normal stiffness is
// the constant normal stiffness).
void shear_step(const RoughProps& q, Slide& x, double du, bool hold_load, double Fn0) {
  auto u = rough_joint(kJoint, q, x.s, x.u_p, {0, du, 0});
  x.s = u.state, x.u_p += u.plastic_slip;
  if (!hold_load) return;
  const double open = (x.s.Fn - Fn0) / kJoint.Kn;
  u = rough_joint(kJoint, q, x.s, x.u_p, {-open, 0, 0});
  x.s = u.state, x.u_p += u.plastic_slip, x.opening += open;
}

// Closes the joint to Fn0, then slides it by n increments du.
Slide slide(const RoughProps& q, double Fn0, int n, double du, bool hold_load) {
  Slide x;
  x.s = rough_joint(kJoint, q, {0, 0, 0, false}, 0, {Fn0 / kJoint.Kn, 0, 0}).state;
  for (int k = 0; k < n; ++k) shear_step(q, x, du, hold_load, Fn0);
  return x;
}

}  // namespace

TEST_CASE("rough joint (a): at sigma_n << sigma_T it slides at tan(phi_r + i) and opens at tan i") {
  const auto q = roughness(1e9, 0);  // sigma_T A = 1 MN, far above the 1 kN load
  const auto x = slide(q, 1e3, 40000, 1e-10, true);
  REQUIRE(x.u_p > 0.5e-6);  // it did slide
  // Increments of 0.1 nm leave the load within 4e-5 of 1 kN between the shear and the let-out.
  CHECK(x.s.Fn == approx(1e3).epsilon(1e-4));
  CHECK(std::abs(x.s.Fs) / x.s.Fn == approx(kTan50).epsilon(1e-4));
  CHECK(x.opening / x.u_p == approx(kTan20).epsilon(1e-3));
}

TEST_CASE("rough joint (b): above sigma_T it slides at c_a + sigma_n tan(phi_r), without dilation") {
  const double sigma_T = 1e5, Fn = 1e3, A = kJoint.A;  // sigma_n = 1 MPa > 0.1 MPa
  const auto q = roughness(sigma_T, 0);
  const auto x = slide(q, Fn, 4000, 2e-9, false);
  REQUIRE(x.u_p > 5e-6);
  // c_a = 0.1 MPa x (tan 50 - tan 30) = 61,440 Pa -> Fs = 61.44 N + 577.35 N.
  CHECK(std::abs(x.s.Fs) == approx(sigma_T * A * (kTan50 - kTan30) + Fn * kTan30).epsilon(1e-9));
  CHECK(std::abs(x.s.Fs) == approx(638.79).epsilon(1e-4));
  CHECK(x.s.Fn == approx(Fn).epsilon(1e-12));  // held blocks and no dilation: Fn unchanged
  // Patton's two branches meet at sigma_T (continuity of the envelope).
  const auto law = patton_slip(q, A, 0);
  CHECK(law(sigma_T * A * (1 + 1e-12)).Fs_max == approx(law(sigma_T * A).Fs_max).epsilon(1e-9));
}

TEST_CASE("rough joint (c): under constant normal stiffness the normal stress rises by K tan i per unit slip") {
  const auto q = roughness(1e9, 0);
  const auto x = slide(q, 1e3, 4000, 2e-9, false);  // blocks held: K = Kn / A of the joint itself
  const double K = kJoint.Kn / kJoint.A;           // 1e12 Pa/m
  const double dsigma = (x.s.Fn - 1e3) / kJoint.A;
  REQUIRE(x.u_p > 1e-6);
  CHECK(dsigma / x.u_p == approx(K * kTan20).epsilon(1e-9));
  // Still at tan(phi_r + i), but for the dilation of the last increment (the cap follows Fn a step later).
  CHECK(std::abs(x.s.Fs) / x.s.Fn == approx(kTan50).epsilon(1e-4));
}

TEST_CASE("rough joint (c), through the step: two disks, B driven along the joint, dFn = Kn tan i du_p") {
  const double R = 1e-3, d = 2 * R;
  World w;
  add_particle(w, 0, 0, R, kDensity);
  add_particle(w, d * std::sin(M_PI / 6), d * std::cos(M_PI / 6), R, kDensity);  // centre line 30 deg off the normal
  RoughJointDef j;
  j.joint.nx = 0, j.joint.ny = 1, j.joint.kn = 1e13, j.joint.ks = 4e12, j.joint.bonded = false;
  j.roughness.phi_r_deg = 30, j.roughness.i_deg = 20;
  add_contact<RoughJoint>(w, 0, 1, j);
  fix_particle(w, 0);
  prescribe_velocity(w, 1, 0, -1e-3);  // close
  prepare(w);
  run(w, static_cast<std::int64_t>(1e-7 / (1e-3 * w.dt)));
  prescribe_velocity(w, 1, -1e-3, 0);  // slide along the plane
  run(w, 3000);
  const auto& t = w.contacts.of<RoughJoint>();
  const double Fn1 = w.contacts.Fn[0], up1 = t.slip[0];
  run(w, 3000);
  REQUIRE(t.slip[0] > up1);
  CHECK((w.contacts.Fn[0] - Fn1) / (t.slip[0] - up1) == approx(t.Kn[0] * kTan20).epsilon(1e-9));
  CHECK(std::abs(w.contacts.Fs[0]) / w.contacts.Fn[0] == approx(kTan50).epsilon(1e-4));
}

TEST_CASE("rough joint (d): with wear the dilation stops after a few u_c") {
  const double u_c = 1e-6;
  const auto q = roughness(1e9, u_c);
  auto x = slide(q, 1e3, 100000, 1e-10, true);  // 3 um elastic, then ~ 7 u_c of plastic slip
  REQUIRE(x.u_p > 5 * u_c);
  // What the next bit of slip does: opening rate tan(i0 e^{-u_p/u_c}), friction tan(phi_r + i).
  const double i_now = 20 * M_PI / 180 * std::exp(-x.u_p / u_c);
  const double open0 = x.opening, up0 = x.u_p;
  for (int k = 0; k < 10; ++k) shear_step(q, x, 1e-10, true, 1e3);
  CHECK((x.opening - open0) / (x.u_p - up0) == approx(std::tan(i_now)).epsilon(1e-3));
  CHECK(std::tan(i_now) < 0.01 * kTan20);  // past 5 u_c: under 1 % of the unworn rate
  CHECK(std::abs(x.s.Fs) / x.s.Fn == approx(std::tan(M_PI / 6 + i_now)).epsilon(1e-6));
  // The whole dilation is the integral of tan i over the plastic slip, u_c times that of tan(t)/t
  // from i_now to i0 (0.354 u_c; i0 u_c = 0.349 u_c for a small angle), bounded as slip goes on,
  // though the joint snaps back (its limit falls faster than the shear spring unloads, so single
  // steps slip far more than the 1e-10 m imposed, and an opening at each step's starting angle
  // came out 4 % high).
  double integral = 0;
  const int n = 100000;
  for (int k = 0; k < n; ++k) {
    const double t = i_now + (k + 0.5) * (20 * M_PI / 180 - i_now) / n;
    integral += std::tan(t) / t * (20 * M_PI / 180 - i_now) / n;
  }
  CHECK(integral * u_c == approx(0.354 * u_c).epsilon(1e-3));
  CHECK(x.opening == approx(integral * u_c).epsilon(1e-3));
}

TEST_CASE("rough joint: bonded, it is the smooth joint (same loads, same breaks)") {
  JointParams bonded = kJoint;
  bonded.sigma_b = 5e6, bonded.cohesion = 50e6, bonded.tan_phi_b = 0.7;
  JointParams smooth = bonded;
  smooth.mu = kTan50;
  auto q = roughness(1e9, 0);
  q.sigma_b = 5e6, q.cohesion = 50e6, q.tan_phi_b = 0.7;
  JointState a{0, 0, 0, true}, b{0, 0, 0, true};
  for (int k = 0; k < 200; ++k) {
    const Increment inc{-1e-9, 3e-6, 0};  // opening and shearing: it breaks in shear within ~40 steps
    const auto ua = smooth_joint(smooth, a, inc), ub = rough_joint(bonded, q, b, 0, inc);
    CHECK(ua.broke == ub.broke);
    CHECK(ua.state.Fn == ub.state.Fn);
    a = ua.state, b = ub.state;
    if (ua.broke != BreakMode::none) break;
  }
  CHECK_FALSE(a.bonded);
}

TEST_CASE("rough joint: scenes take it with its keys and refuse mu or a bad roughness") {
  const std::string two = R"("particles": [{"x": 0, "y": 0, "r": 1e-3, "fixed": true}, {"x": 0, "y": 2e-3, "r": 1e-3}])";
  auto scene = [&](const std::string& contact) {
    return parse_scene(R"({"steps": 1, )" + two + R"(, "contacts": [)" + contact + "]}", "s.json");
  };
  const auto s = scene(R"({"i": 0, "j": 1, "model": "rough_joint", "normal": [0, 1], "kn": 1e13, "ks": 4e12,
                          "phi_r_deg": 30, "i_deg": 20, "sigma_T": 5e7, "u_c": 1e-5})");
  REQUIRE(s.world.contacts.model[0] == model_id<RoughJoint>);
  const auto& t = s.world.contacts.of<RoughJoint>();
  CHECK(t.props[t.prop[0]].sigma_T == 5e7);
  CHECK(t.props[t.prop[0]].tan_phi_ri0 == approx(kTan50));
  auto error_of = [&](const std::string& contact) {
    try {
      scene(contact);
    } catch (const gbmlab::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(error_of(R"({"i": 0, "j": 1, "model": "rough_joint", "normal": [0, 1], "kn": 1, "ks": 1, "phi_r_deg": 30,
                     "i_deg": 20, "mu": 0.5})") == "s.json: contacts[0].mu: unknown key");
  CHECK(error_of(R"({"i": 0, "j": 1, "model": "rough_joint", "normal": [0, 1], "kn": 1, "ks": 1, "phi_r_deg": 60,
                     "i_deg": 40})")
            .find("contacts[0].i_deg: phi_r_deg + i_deg must stay below 90") != std::string::npos);
  CHECK(error_of(R"({"i": 0, "j": 1, "model": "linear", "E_c": 1e9, "sigma_c": 1})") == "s.json: contacts[0].sigma_c: unknown key");
}
