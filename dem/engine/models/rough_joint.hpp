#pragma once
// Rough joint: a smooth joint whose unbonded sliding follows Patton's (1966) bilinear law with
// asperity wear (shared/specs/rough-joint.md sections 1, 4 and 5). Below the transitional normal
// stress sigma_T the asperities override: the joint slides at tan(phi_r + i) and opens at tan i
// per unit plastic slip; above it they are sheared through: it slides at c_a + sigma_n tan(phi_r),
// c_a = sigma_T (tan(phi_r + i) - tan(phi_r)) (continuous at sigma_T), without dilation. Sliding
// wears the asperities, i = i_0 exp(-u_p / u_c) with u_p the accumulated plastic slip, so a joint
// stops dilating after a few u_c. Bonded, it is the smooth joint (same strengths, same breaks).
// This is what Bahrani et al. folded into a 75 deg apparent friction on the granulated marble's
// grain boundaries (35 deg + 40 deg of roughness).
#include <algorithm>
#include <cmath>
#include <limits>

#include "dem/engine/models/smooth_joint.hpp"

namespace gbmlab::dem {

// ---------------------------------------------------------------- kernel
struct RoughnessDef {
  double phi_r_deg = 30;  // residual (basic) friction angle of the asperity faces [deg]
  double i_deg = 0;       // asperity angle of the unworn boundary [deg]
  double sigma_T = std::numeric_limits<double>::infinity();  // transitional normal stress [Pa]
  double u_c = 0;         // wear length [m]; 0: no wear
};

// Patton's limit at one state of wear.
struct PattonSlip {
  double A = 0;                                   // joint area [m^2]
  double tan_phi_r = 0, tan_phi_ri = 0, tan_i = 0;  // [-]
  double sigma_T = 0;                             // [Pa]
  double i = 0, u_c = 0;                          // the asperity angle now [rad], the wear length [m] (0: none)
  SlipLimit operator()(double Fn) const {
    if (Fn <= sigma_T * A) return {Fn * tan_phi_ri, tan_i};
    return {Fn * tan_phi_r + A * sigma_T * (tan_phi_ri - tan_phi_r), 0.0};
  }
  bool wears() const { return u_c > 0; }
  // The opening over a further plastic slip du [m], the angle wearing as it goes: the integral
  // of tan(i e^{-u/u_c}) over [0, du] by composite Simpson, a panel per 0.1 u_c (at most 64).
  double opening(double du) const {
    const int n = 2 * std::clamp(static_cast<int>(std::ceil(5 * du / u_c)), 1, 32);
    const double h = du / n;
    double sum = tan_i + std::tan(i * std::exp(-du / u_c));
    for (int k = 1; k < n; ++k) sum += (k % 2 ? 4 : 2) * std::tan(i * std::exp(-k * h / u_c));
    return sum * h / 3;
  }
};

struct RoughProps {
  double sigma_b = 0, cohesion = 0, tan_phi_b = 0;  // the bond [Pa], [Pa], [-]
  double phi_r = 0, i0 = 0;                          // [rad]
  double sigma_T = 0, u_c = 0;                       // [Pa], [m]
  double tan_phi_r = 0, tan_phi_ri0 = 0, tan_i0 = 0; // unworn [-]
  bool large_strain = false;
  bool operator==(const RoughProps&) const = default;
};

inline RoughProps rough_props(const JointDef& j, const RoughnessDef& r) {
  RoughProps q;
  q.sigma_b = j.sigma_b, q.cohesion = j.cohesion, q.tan_phi_b = std::tan(rad(j.phi_b_deg));
  q.large_strain = j.large_strain;
  q.phi_r = rad(r.phi_r_deg), q.i0 = rad(r.i_deg), q.sigma_T = r.sigma_T, q.u_c = r.u_c;
  q.tan_phi_r = std::tan(q.phi_r), q.tan_phi_ri0 = std::tan(q.phi_r + q.i0), q.tan_i0 = std::tan(q.i0);
  return q;
}

// The slip law after u_p of plastic slip [m].
inline PattonSlip patton_slip(const RoughProps& q, double A, double u_p) {
  if (q.u_c <= 0 || u_p <= 0) return {A, q.tan_phi_r, q.tan_phi_ri0, q.tan_i0, q.sigma_T, q.i0, q.u_c};
  const double i = q.i0 * std::exp(-u_p / q.u_c);
  return {A, q.tan_phi_r, std::tan(q.phi_r + i), std::tan(i), q.sigma_T, i, q.u_c};
}

// One step of a rough joint: the joint kernel with Patton's law at the current wear.
inline JointUpdate rough_joint(const JointParams& p, const RoughProps& q, JointState s, double u_p, const Increment& d) {
  return joint_kernel(p, s, d, patton_slip(q, p.A, u_p));
}

// ---------------------------------------------------------------- definition
struct RoughJointDef {
  JointDef joint;          // plane, stiffness, bond (its mu and psi_deg must be left unset: roughness replaces them)
  RoughnessDef roughness;
};

inline void validate(const RoughnessDef& r) {
  require_range(r.phi_r_deg, 0, 89.999, "phi_r_deg");
  require_range(r.i_deg, 0, 89.999, "i_deg");
  if (r.phi_r_deg + r.i_deg >= 90)
    throw_input_error("", 0, "i_deg", "phi_r_deg + i_deg must stay below 90, got {}", r.phi_r_deg + r.i_deg);
  if (!(r.sigma_T > 0)) throw_input_error("", 0, "sigma_T", "must be positive (or absent: never sheared through), got {}", r.sigma_T);
  require_non_negative(r.u_c, "u_c");
}

// ---------------------------------------------------------------- model
struct RoughJoint {
  static constexpr const char* name = "rough_joint";
  static constexpr ContactKind kind = ContactKind::joint;
  using Def = RoughJointDef;

  struct Table : ModelTable<RoughProps> {
    std::vector<double> nx, ny, A, Kn, Ks;   // see JointGeometry
    std::vector<double> gap;                 // [m] opening of an unbonded joint
    std::vector<double> slip;                // [m] accumulated plastic slip (wear)
    std::vector<double> break_Fn, break_Fs;  // loads of a break this step
    static constexpr auto columns = std::make_tuple(&Table::contact, &Table::prop, &Table::nx, &Table::ny, &Table::A,
                                                    &Table::Kn, &Table::Ks, &Table::gap, &Table::slip,
                                                    &Table::break_Fn, &Table::break_Fs);
  };

  static void validate(const Def& d) {
    dem::validate(d.joint);
    if (d.joint.mu || d.joint.psi_deg != 0)
      throw_input_error("", 0, d.joint.mu ? "mu" : "psi_deg", "a rough joint slides by phi_r_deg and i_deg, not mu or psi_deg");
    dem::validate(d.roughness);
  }
  static BondState initial_state(const Def& d) { return d.joint.bonded ? BondState::intact : BondState::none; }
  static void init(Table& t, std::size_t r, const Def& d, const PairInfo& pair) {
    const auto g = joint_geometry(d.joint, pair);
    t.nx[r] = g.nx, t.ny[r] = g.ny, t.A[r] = g.A, t.Kn[r] = g.Kn, t.Ks[r] = g.Ks;
    t.prop[r] = t.intern(rough_props(d.joint, d.roughness));
    t.gap[r] = d.joint.aperture;
  }

  static void forces(ForcePass& f, Table& t) {
    auto& c = f.c;
    const std::size_t n = t.size();
#pragma omp for schedule(static) nowait
    for (std::size_t r = 0; r < n; ++r) {
      const std::uint32_t k = t.contact[r];
      const auto m = f.motion(k);
      const double jx = t.nx[r], jy = t.ny[r];
      const auto& q = t.props[t.prop[r]];
      const JointParams jp{t.Kn[r], t.Ks[r], t.A[r], q.sigma_b, q.cohesion, q.tan_phi_b, 0, 0};
      c.out_break[k] = BreakMode::none;
      const auto u = rough_joint(jp, q, {c.Fn[k], c.Fs[k], t.gap[r], c.bond[k] == BondState::intact}, t.slip[r],
                                 m.in_frame(jx, jy));
      c.Fn[k] = u.state.Fn;
      c.Fs[k] = u.state.Fs;
      t.gap[r] = u.state.gap;
      t.slip[r] += u.plastic_slip;
      if (u.broke != BreakMode::none) {
        c.out_break[k] = u.broke;
        t.break_Fn[r] = u.Fn_at_break, t.break_Fs[r] = u.Fs_at_break;
      }
      joint_output(f, k, m, jx, jy, u.state.Fn, u.state.Fs);
    }
  }

  static void add_stiffness(const Table& t, std::size_t r, BondState, double R2, double, StiffnessSum& s) {
    s.k_tran += t.Kn[r] + t.Ks[r];
    s.k_rot += t.Ks[r] * R2;
  }
  static void add_energy(const Table& t, std::size_t r, BondState, double Fn, double Fs, double, double& e) {
    e += spring_energy(Fn, t.Kn[r]) + spring_energy(Fs, t.Ks[r]);
  }
  static bool kept(const Table& t, std::size_t r, BondState bond, bool) {
    return joint_kept(t.props[t.prop[r]].large_strain, bond, t.gap[r]);
  }
  static void on_break(Table& t, std::size_t r, BreakEvent& e) {
    e.Fn = t.break_Fn[r], e.Fs = t.break_Fs[r], e.M = 0;
    e.nx = t.nx[r], e.ny = t.ny[r];
    t.break_Fn[r] = t.break_Fs[r] = 0;
  }
  static ContactState state(const Table& t, std::size_t r) { return {0, 0, 0, t.gap[r], t.slip[r]}; }
};

}  // namespace gbmlab::dem
