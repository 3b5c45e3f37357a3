#pragma once
// Smooth joint (spec 3): a contact that acts in the joint plane's frame, not along the centre
// line, so two particles on either side of a grain boundary slide along the boundary instead of
// riding over each other. Bonded, it breaks in tension at sigma_b and in shear at
// C_b + sigma tan(phi_b); unbonded, it carries no tension, slides at mu Fn and dilates at psi
// while it slips. On grain boundaries of a grain-based model (Bahrani et al.), its stiffness
// inherited from the linear contact and parallel bond it replaces.
#include <cmath>
#include <optional>
#include <utility>

#include "common/error.hpp"
#include "common/units.hpp"
#include "dem/engine/contacts.hpp"

namespace gbmlab::dem {

// ---------------------------------------------------------------- kernel
struct JointParams {
  double Kn = 0;         // normal stiffness, k_n_bar A [N/m]
  double Ks = 0;         // shear stiffness, k_s_bar A [N/m]
  double A = 0;          // joint area 2 R_bar t [m^2]
  double sigma_b = 0;    // bond tensile strength [Pa]
  double cohesion = 0;   // bond cohesion C_b [Pa]
  double tan_phi_b = 0;  // tan of the bond friction angle [-]
  double mu = 0;         // sliding friction coefficient of the unbonded joint [-]
  double tan_psi = 0;    // tan of the dilation angle [-]
};

struct JointState {
  double Fn = 0;   // [N] joint-normal force, compression positive
  double Fs = 0;   // [N] joint-plane shear force
  double gap = 0;  // [m] opening of an unbonded joint beyond zero force (0 when closed)
  bool bonded = true;
};

struct JointUpdate {
  JointState state;
  BreakMode broke = BreakMode::none;
  double Fn_at_break = 0, Fs_at_break = 0;
  double plastic_slip = 0;  // [m] slip beyond the elastic limit this step
};

// What an unbonded joint can carry in shear at a normal force, and how it dilates while it slips.
struct SlipLimit {
  double Fs_max = 0;        // [N]
  double tan_dilation = 0;  // [-] normal opening per unit plastic slip
};

// The smooth joint's slip law: Coulomb at mu Fn with a constant dilation angle psi.
struct CoulombSlip {
  double mu = 0, tan_psi = 0;
  SlipLimit operator()(double Fn) const { return {mu * Fn, tan_psi}; }
};

namespace detail {
// Slip beyond the law's limit is plastic, and dilation raises Fn by Kn tan(dilation) per unit
// plastic slip (spec 3.6). A law whose dilation angle changes along the slip (worn asperities)
// gives the opening over the step's slip itself: in a snap-back one step slips far more than its
// imposed increment, and the angle at the step's start overstated the opening (4 %, rough joint test d).
template <typename SlipLaw>
JointUpdate joint_slip(const JointParams& p, const SlipLaw& law, JointUpdate u) {
  const auto limit = law(u.state.Fn);
  if (std::abs(u.state.Fs) > limit.Fs_max) {
    u.plastic_slip = (std::abs(u.state.Fs) - limit.Fs_max) / p.Ks;
    u.state.Fs = std::copysign(limit.Fs_max, u.state.Fs);
    if constexpr (requires { law.opening(0.0); })
      if (limit.tan_dilation > 0 && law.wears()) {
        u.state.Fn += p.Kn * law.opening(u.plastic_slip);
        return u;
      }
    u.state.Fn += p.Kn * u.plastic_slip * limit.tan_dilation;
  }
  return u;
}
}  // namespace detail

// A joint of any slip law (the smooth joint's Coulomb law, a rough joint's Patton law): bonded,
// elastic until it breaks; unbonded, no tension and slip at the law's limit.
template <typename SlipLaw>
JointUpdate joint_kernel(const JointParams& p, JointState s, const Increment& d, const SlipLaw& law) {
  JointUpdate u;
  if (s.bonded) {
    s.Fn += p.Kn * d.closing;
    s.Fs -= p.Ks * d.shear;
    const double sigma = s.Fn / p.A;
    if (-sigma >= p.sigma_b) {  // tensile break: the joint is left open by its elastic stretch
      u.broke = BreakMode::tension;
      u.Fn_at_break = s.Fn;
      u.Fs_at_break = s.Fs;
      u.state = {0, 0, -s.Fn / p.Kn, false};
      return u;
    }
    if (std::abs(s.Fs) / p.A < p.cohesion + sigma * p.tan_phi_b) {
      u.state = s;
      return u;
    }
    // Shear break: continue as an unbonded joint in the same step, shear force capped.
    u.broke = BreakMode::shear;
    u.Fn_at_break = s.Fn;
    u.Fs_at_break = s.Fs;
    s.bonded = false;
    if (s.Fn < 0) {
      u.state = {0, 0, -s.Fn / p.Kn, false};
      return u;
    }
    u.state = s;
    return detail::joint_slip(p, law, u);
  }
  // Unbonded: no tension; an open joint first has to close its gap.
  if (s.gap > 0) {
    s.gap -= d.closing;
    if (s.gap >= 0) {
      u.state = {0, 0, s.gap, false};
      return u;
    }
    u.state = {p.Kn * -s.gap, 0, 0, false};
    return u;
  }
  s.Fn += p.Kn * d.closing;
  if (s.Fn < 0) {
    u.state = {0, 0, -s.Fn / p.Kn, false};
    return u;
  }
  s.Fs -= p.Ks * d.shear;
  u.state = s;
  return detail::joint_slip(p, law, u);
}

inline JointUpdate smooth_joint(const JointParams& p, JointState s, const Increment& d) {
  return joint_kernel(p, s, d, CoulombSlip{p.mu, p.tan_psi});
}

// ---------------------------------------------------------------- definition
// Stiffness per area given, or inherited (inherited_joint_stiffness).
struct JointDef {
  double nx = 0, ny = 1;   // joint-plane normal (normalised; oriented from i's side to j's)
  double kn = 0, ks = 0;   // [Pa/m]
  double sigma_b = 0;      // [Pa]
  double cohesion = 0;     // [Pa]
  double phi_b_deg = 0;    // [deg] bond friction angle
  std::optional<double> mu;  // sliding friction [-]; default tan(phi_b) (Bahrani et al.)
  double psi_deg = 0;      // [deg] dilation
  double lambda = 1;       // radius multiplier [-]
  bool bonded = true;
  // [m] an unbonded joint's initial opening: it carries nothing until closed by this much (a
  // boundary the heating left open).
  double aperture = 0;
  // PFC's large-strain mode (sj_large, spec 3.7): unbonded and open, the joint is deleted at the
  // next neighbour-list rebuild (PFC: at the next cycle); default small-strain, never deleted.
  bool large_strain = false;
};

// What a grain-boundary joint inherits its stiffness from (Bahrani et al. 3.4): the linear contact
// and the parallel bond it replaces.
struct JointInheritance {
  double factor = 1;                 // [-]
  double E_c = 0, kratio = 1;        // the linear contact's modulus [Pa] and kn/ks [-]
  double E_bar = 0, kratio_bar = 1;  // the parallel bond's [Pa], [-]
  StiffnessConvention convention = StiffnessConvention::pfc4;
};

// Joint stiffness per area (kn, ks) [Pa/m]: k_bar = factor (k_linear / A + k_bar_pb), with the
// joint area A = 2 lambda min(R_A, R_B) t. The one place this rule is computed (materials, scenes
// and the benchmark all call it).
inline std::pair<double, double> inherited_joint_stiffness(const JointInheritance& h, double lambda, double R_A,
                                                           double R_B, double thickness) {
  const double A = 2 * lambda * std::min(R_A, R_B) * thickness;
  const double kn_lin = linear_kn(h.convention, h.E_c, R_A, R_B, thickness);
  const double kn_pb = bond_kn(h.E_bar, R_A, R_B);
  return {h.factor * (kn_lin / A + kn_pb), h.factor * (kn_lin / h.kratio / A + kn_pb / h.kratio_bar)};
}

inline void validate(const JointDef& d) {
  require_finite(d.nx, "normal");
  require_finite(d.ny, "normal");
  if (!(std::hypot(d.nx, d.ny) > 0)) throw_input_error("", 0, "normal", "the joint normal must not be zero");
  require_positive(d.kn, "kn");
  require_positive(d.ks, "ks");
  require_non_negative(d.sigma_b, "sigma_b");
  require_non_negative(d.cohesion, "c_b");
  require_range(d.phi_b_deg, 0, 89.999, "phi_b_deg");
  require_range(d.psi_deg, 0, 89.999, "psi_deg");
  require_positive(d.lambda, "lambda");
  if (d.mu) require_non_negative(*d.mu, "mu");
  require_non_negative(d.aperture, "aperture");
  if (d.bonded && d.aperture > 0) throw_input_error("", 0, "aperture", "a bonded joint is closed; only an unbonded one has an aperture");
}

// Whether a rebuild keeps a joint (smooth or rough): a grain boundary stays, bonded or not, except
// in large-strain mode (PFC's sj_large), where an unbonded one that is open is deleted and its
// pair, if it touches again, gets a new linear contact.
inline bool joint_kept(bool large_strain, BondState bond, double gap) {
  return !(large_strain && bond != BondState::intact && gap > 0);
}

// The columns every joint model has: its plane, its stiffness and its opening.
struct JointGeometry {
  double nx = 0, ny = 0;  // normal in global axes, from the stored A (= i) to B
  double A = 0;           // [m^2]
  double Kn = 0, Ks = 0;  // [N/m]
};
inline JointGeometry joint_geometry(const JointDef& d, const PairInfo& pair) {
  const double norm = std::hypot(d.nx, d.ny);
  const double s = pair.swapped ? -1.0 : 1.0;  // the caller oriented it from its i to its j
  JointGeometry g;
  g.nx = s * d.nx / norm;
  g.ny = s * d.ny / norm;
  g.A = 2 * d.lambda * std::min(pair.R_A, pair.R_B) * pair.thickness;
  g.Kn = d.kn * g.A;
  g.Ks = d.ks * g.A;
  return g;
}

// The output slots of a joint-frame force (Fn along the joint normal (jx, jy)) on B, with its
// moments about A's and B's centres.
inline void joint_output(const ForcePass& f, std::uint32_t k, const PairMotion& m, double jx, double jy, double Fn, double Fs) {
  const double fx = Fn * jx - Fs * jy, fy = Fn * jy + Fs * jx;
  const double cross = m.nx * fy - m.ny * fx;  // n x F
  f.c.out[k] = {fx, fy, -m.LA * cross, -m.LB * cross};
}

// ---------------------------------------------------------------- model
struct SmoothJoint {
  static constexpr const char* name = "smooth_joint";
  static constexpr ContactKind kind = ContactKind::joint;
  using Def = JointDef;

  struct Props {
    double sigma_b = 0, cohesion = 0;  // [Pa]
    double tan_phi_b = 0, mu = 0, tan_psi = 0;  // [-]
    bool large_strain = false;
    bool operator==(const Props&) const = default;
  };
  struct Table : ModelTable<Props> {
    std::vector<double> nx, ny, A, Kn, Ks;  // see JointGeometry
    std::vector<double> gap;                // [m] opening of an unbonded joint
    std::vector<double> break_Fn, break_Fs;  // loads of a break this step
    static constexpr auto columns = std::make_tuple(&Table::contact, &Table::prop, &Table::nx, &Table::ny, &Table::A,
                                                    &Table::Kn, &Table::Ks, &Table::gap, &Table::break_Fn,
                                                    &Table::break_Fs);
    JointParams params(std::size_t r) const {
      const auto& q = props[prop[r]];
      return {Kn[r], Ks[r], A[r], q.sigma_b, q.cohesion, q.tan_phi_b, q.mu, q.tan_psi};
    }
  };

  static void validate(const Def& d) { dem::validate(d); }
  static BondState initial_state(const Def& d) { return d.bonded ? BondState::intact : BondState::none; }
  static void init(Table& t, std::size_t r, const Def& d, const PairInfo& pair) {
    const auto g = joint_geometry(d, pair);
    t.nx[r] = g.nx, t.ny[r] = g.ny, t.A[r] = g.A, t.Kn[r] = g.Kn, t.Ks[r] = g.Ks;
    const double tan_phi_b = std::tan(rad(d.phi_b_deg));
    t.prop[r] = t.intern({d.sigma_b, d.cohesion, tan_phi_b, d.mu.value_or(tan_phi_b), std::tan(rad(d.psi_deg)), d.large_strain});
    t.gap[r] = d.aperture;
  }

  static void forces(ForcePass& f, Table& t) {
    auto& c = f.c;
    const std::size_t n = t.size();
#pragma omp for schedule(static) nowait
    for (std::size_t r = 0; r < n; ++r) {
      const std::uint32_t k = t.contact[r];
      const auto m = f.motion(k);
      const double jx = t.nx[r], jy = t.ny[r];
      c.out_break[k] = BreakMode::none;
      const auto u = smooth_joint(t.params(r), {c.Fn[k], c.Fs[k], t.gap[r], c.bond[k] == BondState::intact}, m.in_frame(jx, jy));
      c.Fn[k] = u.state.Fn;
      c.Fs[k] = u.state.Fs;
      t.gap[r] = u.state.gap;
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
  static void on_break(Table& t, std::size_t r, BreakEvent& e) {  // crack plane: the joint's
    e.Fn = t.break_Fn[r], e.Fs = t.break_Fs[r], e.M = 0;
    e.nx = t.nx[r], e.ny = t.ny[r];
    t.break_Fn[r] = t.break_Fs[r] = 0;
  }
  static ContactState state(const Table& t, std::size_t r) { return {0, 0, 0, t.gap[r]}; }
};

}  // namespace gbmlab::dem
