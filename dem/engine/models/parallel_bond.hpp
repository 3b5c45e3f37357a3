#pragma once
// Parallel bond (spec 2): a linear contact plus an elastic beam of cross-section 2 R_bar x t that
// carries force and moment until its peripheral stress reaches the tensile strength or its shear
// stress the Coulomb strength. Once broken it stays a linear contact (its own linear part, from
// zero at bonding) for as long as the pair touches. Inside a grain of a grain-based model.
#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "common/units.hpp"
#include "dem/engine/lanes.hpp"
#include "dem/engine/models/linear.hpp"

namespace gbmlab::dem {

// ---------------------------------------------------------------- kernel
// Rectangular cross-section 2 R_bar x t: A = 2 R_bar t, I = (2/3) R_bar^3 t.
struct BondParams {
  double kn = 0;        // normal stiffness per area, E_bar / (R_A + R_B) [Pa/m]
  double ks = 0;        // shear stiffness per area [Pa/m]
  double R = 0;         // bond radius R_bar = lambda_bar min(R_A, R_B) [m]
  double t = 1;         // thickness [m]
  double sigma_c = 0;   // tensile strength [Pa]
  double cohesion = 0;  // c_bar [Pa]
  double tan_phi = 0;   // tan of the bond friction angle phi_bar [-]
  double beta = 1;      // moment contribution factor [-]

  double area() const { return 2 * R * t; }
  double inertia() const { return 2.0 / 3.0 * R * R * R * t; }
};

struct BondForce {
  double Fn = 0;  // [N] compression positive; a bond carries tension
  double Fs = 0;  // [N]
  double M = 0;   // [N m] bending moment acting on B
};

struct BondUpdate {
  BondForce force;             // after the step (zero once broken)
  BreakMode broke = BreakMode::none;
  BondForce at_break;          // the loads that broke it
};

// Peripheral stresses (spec 2.4): sigma = -Fn/A + beta |M| R/I (tension positive), tau = |Fs|/A.
// Tensile break at sigma >= sigma_c, else shear break at tau >= c + (Fn/A) tan(phi).
inline BondUpdate parallel_bond(const BondParams& p, BondForce f, const Increment& d) {
  const double A = p.area(), I = p.inertia();
  f.Fn += p.kn * A * d.closing;
  f.Fs -= p.ks * A * d.shear;
  f.M -= p.kn * I * d.rotation;
  const double sigma = -f.Fn / A + p.beta * std::abs(f.M) * p.R / I;
  if (sigma >= p.sigma_c) return {{}, BreakMode::tension, f};
  if (std::abs(f.Fs) / A >= p.cohesion + f.Fn / A * p.tan_phi) return {{}, BreakMode::shear, f};
  return {f, BreakMode::none, {}};
}

// ---------------------------------------------------------------- definition
struct BondDef {
  double E_bar = 0;        // [Pa]
  double kratio = 1;       // kn_bar / ks_bar [-]
  double sigma_c = 0;      // [Pa]
  double cohesion = 0;     // [Pa]
  double phi_deg = 0;      // [deg]
  double lambda = 1;       // radius multiplier [-]
  double beta = 1;         // moment contribution [-]
};

struct ParallelBondDef {
  LinearDef linear;  // the linear part (lin_mode incremental: from zero at bonding, spec 1.1)
  BondDef bond;
  double strength_factor = 1;  // this bond's sigma_c and c are the set's times this (heterogeneous grains) [-]
};

// ---------------------------------------------------------------- model
struct ParallelBond {
  static constexpr const char* name = "parallel_bond";
  static constexpr ContactKind kind = ContactKind::bond;
  using Def = ParallelBondDef;

  struct Props {
    LinearProps linear;
    double sigma_c = 0, cohesion = 0;  // [Pa]
    double tan_phi = 0, beta = 1;      // [-]
    bool operator==(const Props&) const = default;
  };
  struct Table : ModelTable<Props> {
    std::vector<double> kn, ks;                 // linear part [N/m]
    std::vector<double> kn_bar, ks_bar, R_bar;  // [Pa/m], [Pa/m], [m]
    std::vector<double> Fn_bar, Fs_bar, M_bar;  // bond loads [N], [N], [N m]
    std::vector<double> break_Fn, break_Fs, break_M;  // loads of a break this step
    std::vector<double> strength;               // factor on the set's sigma_c and c [-]
    static constexpr auto columns =
        std::make_tuple(&Table::contact, &Table::prop, &Table::kn, &Table::ks, &Table::kn_bar, &Table::ks_bar,
                        &Table::R_bar, &Table::Fn_bar, &Table::Fs_bar, &Table::M_bar, &Table::break_Fn,
                        &Table::break_Fs, &Table::break_M, &Table::strength);
  };

  static void validate(const Def& d) {
    dem::validate(d.linear);
    const auto& b = d.bond;
    require_positive(b.E_bar, "E_bar");
    require_positive(b.kratio, "kratio_bar");
    require_positive(b.sigma_c, "sigma_c");
    require_positive(b.cohesion, "c");
    require_range(b.phi_deg, 0, 89.999, "phi_deg");
    require_positive(b.lambda, "lambda");
    require_range(b.beta, 0, 1, "beta");
    require_positive(d.strength_factor, "strength_factor");
  }
  static BondState initial_state(const Def&) { return BondState::intact; }
  static void init(Table& t, std::size_t r, const Def& d, const PairInfo& pair) {
    const auto lp = linear_params(d.linear, pair);
    t.kn[r] = lp.kn, t.ks[r] = lp.ks;
    t.kn_bar[r] = bond_kn(d.bond.E_bar, pair.R_A, pair.R_B);
    t.ks_bar[r] = t.kn_bar[r] / d.bond.kratio;
    t.R_bar[r] = d.bond.lambda * std::min(pair.R_A, pair.R_B);
    t.strength[r] = d.strength_factor;
    t.prop[r] = t.intern({{lp.mu, lp.incremental}, d.bond.sigma_c, d.bond.cohesion, std::tan(rad(d.bond.phi_deg)), d.bond.beta});
  }

  // One row: the linear part, then the bond while intact. The reference kernel.
  static void force_row(ForcePass& f, Table& t, std::size_t r) {
    auto& c = f.c;
    const std::uint32_t k = t.contact[r];
    const auto m = f.motion(k);
    const auto inc = m.in_contact_frame();
    const auto& q = t.props[t.prop[r]];
    c.out_break[k] = BreakMode::none;
    const auto lin = linear_contact({t.kn[r], t.ks[r], q.linear.mu, q.linear.incremental}, {c.Fn[k], c.Fs[k]}, m.gap, inc);
    c.Fn[k] = lin.Fn;
    c.Fs[k] = lin.Fs;
    double Fn = lin.Fn, Fs = lin.Fs, M = 0;
    if (c.bond[k] == BondState::intact) {
      const double g = t.strength[r];  // 1 but for heterogeneous grains: x 1 leaves the bits
      const BondParams bp{t.kn_bar[r], t.ks_bar[r], t.R_bar[r], f.thickness, q.sigma_c * g, q.cohesion * g, q.tan_phi, q.beta};
      const auto u = parallel_bond(bp, {t.Fn_bar[r], t.Fs_bar[r], t.M_bar[r]}, inc);
      t.Fn_bar[r] = u.force.Fn, t.Fs_bar[r] = u.force.Fs, t.M_bar[r] = u.force.M;
      if (u.broke != BreakMode::none) {
        c.out_break[k] = u.broke;
        t.break_Fn[r] = u.at_break.Fn, t.break_Fs[r] = u.at_break.Fs, t.break_M[r] = u.at_break.M;
      } else {
        Fn += u.force.Fn;
        Fs += u.force.Fs;
        M = u.force.M;
      }
    }
    f.output(k, m, Fn, Fs, M);
  }

  // kLanes rows at a time (AVX-512, models/parallel_bond_lanes.cpp): force_row's IEEE operations
  // in its order, lane by lane, so the same bits. The bond kernel was half a step, bound by its
  // instruction count rather than its divisions (bench/RESULTS.md): eight lanes share one
  // instruction stream. Only where lanes_available() (dem/engine/lanes.hpp).
  static void force_lanes(ForcePass& f, Table& t, std::size_t r);

  static void forces(ForcePass& f, Table& t) {
    const std::size_t n = t.size(), blocks = (n + kLanes - 1) / kLanes;
    const bool lanes = lanes_available();
#pragma omp for schedule(static) nowait
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::size_t r = b * kLanes;
      if (lanes && r + kLanes <= n) {
        force_lanes(f, t, r);
      } else {
        for (std::size_t q = r; q < std::min(n, r + kLanes); ++q) force_row(f, t, q);
      }
    }
  }

  static void add_stiffness(const Table& t, std::size_t r, BondState bond, double R2, double thickness, StiffnessSum& s) {
    s.k_tran += t.kn[r] + t.ks[r];
    s.k_rot += t.ks[r] * R2;
    if (bond != BondState::intact) return;
    const BondParams bp{t.kn_bar[r], t.ks_bar[r], t.R_bar[r], thickness};
    s.k_tran += (t.kn_bar[r] + t.ks_bar[r]) * bp.area();
    s.k_rot += t.kn_bar[r] * bp.inertia() + t.ks_bar[r] * bp.area() * R2;
  }
  static void add_energy(const Table& t, std::size_t r, BondState bond, double Fn, double Fs, double thickness, double& e) {
    e += spring_energy(Fn, t.kn[r]) + spring_energy(Fs, t.ks[r]);
    if (bond != BondState::intact) return;
    const BondParams bp{t.kn_bar[r], t.ks_bar[r], t.R_bar[r], thickness};
    e += spring_energy(t.Fn_bar[r], t.kn_bar[r] * bp.area()) + spring_energy(t.Fs_bar[r], t.ks_bar[r] * bp.area()) +
         spring_energy(t.M_bar[r], t.kn_bar[r] * bp.inertia());
  }
  static bool kept(const Table&, std::size_t, BondState bond, bool candidate) { return candidate || bond == BondState::intact; }
  static void on_break(Table& t, std::size_t r, BreakEvent& e) {  // crack plane: the contact's
    e.Fn = t.break_Fn[r], e.Fs = t.break_Fs[r], e.M = t.break_M[r];
    t.break_Fn[r] = t.break_Fs[r] = t.break_M[r] = 0;
  }
  static ContactState state(const Table& t, std::size_t r) { return {t.Fn_bar[r], t.Fs_bar[r], t.M_bar[r], 0}; }
};

}  // namespace gbmlab::dem
