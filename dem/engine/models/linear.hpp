#pragma once
// Linear contact (spec 1.1): normal force k_n x overlap (or accumulated from zero: PFC lin_mode 1),
// shear force from increments, Coulomb slip at mu Fn; no tension. Also the contact every touching
// pair gets from the broad phase, with WorldDef::new_contacts.
#include <cmath>
#include <optional>

#include "common/error.hpp"
#include "dem/engine/contacts.hpp"

namespace gbmlab::dem {

// ---------------------------------------------------------------- kernel
struct LinearParams {
  double kn = 0;             // normal stiffness [N/m]
  double ks = 0;             // shear stiffness [N/m]
  double mu = 0;             // Coulomb friction coefficient [-]
  bool incremental = false;  // force from increments starting at zero (PFC lin_mode 1), else kn * overlap
};

struct LinearForce {
  double Fn = 0;  // [N] >= 0, no tension
  double Fs = 0;  // [N]
};

// gap < 0 is overlap. An open contact carries nothing and forgets its shear force.
inline LinearForce linear_contact(const LinearParams& p, LinearForce f, double gap, const Increment& d) {
  if (gap > 0) return {};
  const double Fn = p.incremental ? std::max(0.0, f.Fn + p.kn * d.closing) : p.kn * -gap;
  double Fs = f.Fs - p.ks * d.shear;
  const double limit = p.mu * Fn;
  if (std::abs(Fs) > limit) Fs = std::copysign(limit, Fs);  // slip
  return {Fn, Fs};
}

// ---------------------------------------------------------------- definition
struct LinearDef {
  double E_c = 0;                // effective modulus [Pa]; used when kn is not given
  double kratio = 1;             // kn / ks [-]
  double mu = 0;                 // friction [-]
  std::optional<double> kn, ks;  // explicit stiffnesses [N/m]
  bool incremental = false;
};

inline void validate(const LinearDef& lin) {
  if (lin.kn) require_positive(*lin.kn, "kn");
  if (lin.ks) require_non_negative(*lin.ks, "ks");
  if (!lin.kn) require_positive(lin.E_c, "E_c");
  require_positive(lin.kratio, "kratio");
  require_non_negative(lin.mu, "mu");
}

// Stiffnesses of a pair under a convention.
inline LinearParams linear_params(const LinearDef& lin, const PairInfo& pair) {
  LinearParams p;
  p.kn = lin.kn ? *lin.kn : linear_kn(pair.convention, lin.E_c, pair.R_A, pair.R_B, pair.thickness);
  p.ks = lin.ks ? *lin.ks : p.kn / lin.kratio;
  p.mu = lin.mu;
  p.incremental = lin.incremental;
  return p;
}

// The linear part's columns, shared by the linear contact and the parallel bond.
struct LinearProps {
  double mu = 0;  // [-]
  bool incremental = false;
  bool operator==(const LinearProps&) const = default;
};

// ---------------------------------------------------------------- model
struct Linear {
  static constexpr const char* name = "linear";
  static constexpr ContactKind kind = ContactKind::contact;
  using Def = LinearDef;

  struct Table : ModelTable<LinearProps> {
    std::vector<double> kn, ks;  // [N/m]
    static constexpr auto columns = std::make_tuple(&Table::contact, &Table::prop, &Table::kn, &Table::ks);
    LinearParams params(std::size_t r) const {
      const auto& q = props[prop[r]];
      return {kn[r], ks[r], q.mu, q.incremental};
    }
  };

  static void validate(const Def& d) { dem::validate(d); }
  static BondState initial_state(const Def&) { return BondState::none; }
  static void init(Table& t, std::size_t r, const Def& d, const PairInfo& pair) {
    const auto p = linear_params(d, pair);
    t.kn[r] = p.kn, t.ks[r] = p.ks;
    t.prop[r] = t.intern({p.mu, p.incremental});
  }

  static void forces(ForcePass& f, Table& t) {
    auto& c = f.c;
    const std::size_t n = t.size();
#pragma omp for schedule(static) nowait
    for (std::size_t r = 0; r < n; ++r) {
      const std::uint32_t k = t.contact[r];
      const auto m = f.motion(k);
      c.out_break[k] = BreakMode::none;
      const auto lin = linear_contact(t.params(r), {c.Fn[k], c.Fs[k]}, m.gap, m.in_contact_frame());
      c.Fn[k] = lin.Fn;
      c.Fs[k] = lin.Fs;
      f.output(k, m, lin.Fn, lin.Fs);
    }
  }

  static void add_stiffness(const Table& t, std::size_t r, BondState, double R2, double, StiffnessSum& s) {
    s.k_tran += t.kn[r] + t.ks[r];
    s.k_rot += t.ks[r] * R2;
  }
  static void add_energy(const Table& t, std::size_t r, BondState, double Fn, double Fs, double, double& e) {
    e += spring_energy(Fn, t.kn[r]) + spring_energy(Fs, t.ks[r]);
  }
  static bool kept(const Table&, std::size_t, BondState, bool candidate) { return candidate; }  // while the broad phase lists the pair
  static void on_break(Table&, std::size_t, BreakEvent&) {}
  static ContactState state(const Table&, std::size_t) { return {}; }
};

}  // namespace gbmlab::dem
