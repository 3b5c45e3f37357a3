#pragma once
// The contact store's shared part and the shape of a contact model (LAMMPS' granular sub-model
// idea: one file per model, one registration row in contact_models.hpp).
//
// Every contact has a row in ContactColumns, sorted by (i, j): its pair, its model, its bond
// state, its force (the linear part of a bond, the joint-frame force of a joint) and its output
// slots, which sum_forces adds per particle in a fixed order. Everything else a model needs lives
// in the model's own Table, one row per contact of that model (ContactColumns::row points at it),
// rows in contact order: a model's force loop reads only its own columns. Properties most contacts
// share (strengths, friction, dilation) are a few property sets (Table::props) indexed per row;
// what depends on the pair's radii (stiffness, bond radius, joint area) is computed once, when the
// contact is made, into the row.
//
// A model M provides (see models/parallel_bond.hpp for a full one):
//   name, kind                    its scene name; contact, bond or joint (joints are grain boundaries)
//   Def, validate(Def)            what a user gives, with units; InputError naming the field
//   Table                         its columns (a ModelTable), `columns` listing every per-row one
//   init(Table&, row, Def, Pair)  fills a new row; initial_state(Def) its bond state
//   forces(ForcePass&, Table&)    the kernel over every row (an `omp for nowait` loop)
//   add_stiffness(...)            its share of a particle's stiffness sums (critical timestep)
//   add_energy(...)               its stored strain energy
//   kept(Table&, row, BondState, candidate)  whether a rebuild keeps the contact (candidate: the
//                                 broad phase lists the pair; a dropped candidate becomes a new linear contact)
//   on_break(Table&, row, BreakEvent&)  the loads and crack normal of a break; clears them
//   state(Table&, row)            the state beyond Fn, Fs (bond loads, joint gap): output and hash
#include <cstdint>
#include <tuple>
#include <vector>

#include "dem/engine/laws.hpp"
#include "dem/engine/particles.hpp"

namespace gbmlab::dem {

using ModelId = std::uint8_t;
enum class ContactKind : std::uint8_t { contact, bond, joint };

// A contact's output slot, read by the per-particle sums: force on B, moments on A and B, packed
// because the sums read them together (one cache line per contact instead of four). The moments
// are indexed by side (0: A, 1: B) so that a particle's sum picks its own without a branch.
struct ContactOutput {
  double fx = 0, fy = 0;  // [N]
  double m[2] = {0, 0};   // [N m] on A, on B
};

struct ContactColumns {
  std::vector<std::uint32_t> i, j;  // i < j; A = i, B = j
  std::vector<ModelId> model;
  std::vector<BondState> bond;
  std::vector<std::uint32_t> row;   // in the model's table
  std::vector<double> Fn, Fs;       // [N]
  // per-step output slots (summed per particle afterwards)
  std::vector<ContactOutput> out;
  std::vector<BreakMode> out_break;

  std::size_t size() const { return i.size(); }
  static constexpr auto columns = std::make_tuple(&ContactColumns::i, &ContactColumns::j, &ContactColumns::model,
                                                  &ContactColumns::bond, &ContactColumns::row, &ContactColumns::Fn,
                                                  &ContactColumns::Fs, &ContactColumns::out, &ContactColumns::out_break);
};

// What a new contact's init sees of its pair.
struct PairInfo {
  double R_A = 0, R_B = 0;  // [m]
  double thickness = 1;     // [m]
  StiffnessConvention convention = StiffnessConvention::pfc4;
  bool swapped = false;     // the caller's i was stored as B (a joint normal is then flipped)
};

// What a model's force loop reads and writes besides its own table.
struct ForcePass {
  const Kinematics* particles;  // packed copy of the particles' hot state
  ContactColumns& c;
  double dt = 0;         // [s]
  double thickness = 1;  // [m]

  PairMotion motion(std::uint32_t k) const { return pair_motion(particles[c.i[k]], particles[c.j[k]], dt); }
  // The output slot of contact k from a force (Fn, Fs) in the contact frame and a moment M on B.
  void output(std::uint32_t k, const PairMotion& m, double Fn, double Fs, double M = 0) const {
    c.out[k] = {Fn * m.nx - Fs * m.ny, Fn * m.ny + Fs * m.nx, -m.LA * Fs - M, -m.LB * Fs + M};
  }
};

// A particle's stiffness sums [N/m], [N m/rad] (spec 1.6).
struct StiffnessSum {
  double k_tran = 0, k_rot = 0;
};

// The state a model keeps beyond (Fn, Fs), in one shape for output and the state hash.
struct ContactState {
  double bond_Fn = 0, bond_Fs = 0, bond_M = 0;  // [N], [N], [N m] of a parallel bond
  double gap = 0;                               // [m] opening of an unbonded joint
  double slip = 0;                              // [m] accumulated plastic slip of a wearing joint
};

// A bond or joint failure, reported by the step in contact order.
struct BreakEvent {
  std::int64_t step = 0;
  double time = 0;  // [s]
  std::uint32_t i = 0, j = 0;
  ModelId model = 0;
  ContactKind kind = ContactKind::bond;  // joint: a grain-boundary (inter-grain) crack
  BreakMode mode = BreakMode::tension;
  double Fn = 0, Fs = 0, M = 0;  // loads at failure [N], [N], [N m]
  double x = 0, y = 0;           // where: the contact point [m]
  double nx = 0, ny = 0;         // the crack plane's normal (contact or joint normal)
};

// Energy of a spring of stiffness k carrying F [J]; none for a zero stiffness.
inline double spring_energy(double F, double k) { return k > 0 ? 0.5 * F * F / k : 0.0; }

// The rows of one model: the contact each row belongs to, and a property-set index.
template <typename Props>
struct ModelTable {
  std::vector<std::uint32_t> contact;
  std::vector<std::uint32_t> prop;
  std::vector<Props> props;  // the property sets (few: one per material)

  std::size_t size() const { return contact.size(); }
  // The index of p in the property sets, added when new. Looks back a bounded way: a scene with
  // thousands of distinct sets stays linear, and equal sets in a row share one entry.
  std::uint32_t intern(const Props& p) {
    for (std::size_t n = props.size(), k = n; k > 0 && n - k < 64; --k)
      if (props[k - 1] == p) return static_cast<std::uint32_t>(k - 1);
    props.push_back(p);
    return static_cast<std::uint32_t>(props.size() - 1);
  }
};

namespace detail {
// Appends one default row to every listed column and returns its index.
template <typename Store, typename Columns>
std::size_t append_row(Store& s, const Columns& columns) {
  std::apply([&](auto... column) { ((s.*column).emplace_back(), ...); }, columns);
  return (s.*std::get<0>(columns)).size() - 1;
}
// out row n = in row source[n], for every listed column.
template <typename Store, typename Columns>
void gather_rows(const Store& in, Store& out, const Columns& columns, const std::vector<std::uint32_t>& source) {
  std::apply(
      [&](auto... column) {
        (
            [&] {
              auto& dst = out.*column;
              const auto& src = in.*column;
              dst.resize(source.size());
              for (std::size_t n = 0; n < source.size(); ++n) dst[n] = src[source[n]];
            }(),
            ...);
      },
      columns);
}
}  // namespace detail

}  // namespace gbmlab::dem
