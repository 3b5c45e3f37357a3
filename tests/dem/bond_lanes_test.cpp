// The eight-lane parallel-bond kernel (models/parallel_bond_lanes.cpp) against the row kernel it
// mirrors: the same bits in every output, on rows made to take every branch of the row kernel.
#include <doctest/doctest.h>

#include <cstring>
#include <random>
#include <vector>

#include "fixtures.hpp"

using namespace gbmlab::dem;
using namespace gbmlab::dem::testing;

namespace {

template <typename T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

}  // namespace

TEST_CASE("bond lanes: eight bonds at a time give the row kernel's bits, through slips, openings, tension and shear breaks") {
  LinearDef lin;
  lin.E_c = 60e9, lin.kratio = 2.5, lin.mu = 0.5;
  BondDef bond;
  bond.E_bar = 60e9, bond.kratio = 2.5, bond.sigma_c = 50e6, bond.cohesion = 60e6, bond.phi_deg = 30, bond.lambda = 1;
  bond.beta = 0.8;
  auto L = bonded_lattice(9, 10, 1e-3, lin, bond, 0.2, 7);  // jittered radii: some bonds at a distance
  World& w = L.world;
  prepare(w);
  auto& c = w.contacts;
  auto& t = c.of<ParallelBond>();
  const std::size_t n = t.size();
  REQUIRE(n > 3 * kLanes);
  REQUIRE(n % kLanes != 0);  // a short last block: the rows' path too

  // A second property set, incremental and slipperier, on every third row.
  auto q = t.props[0];
  q.linear.incremental = !q.linear.incremental, q.linear.mu = 0.2, q.sigma_c *= 0.5;
  t.props.push_back(q);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Kinematics> kin(w.particles.size());
  for (std::size_t p = 0; p < kin.size(); ++p)  // moving fast enough for one step to matter; radii
    kin[p] = {w.particles.x[p], w.particles.y[p], 0.5 * u(rng), 0.5 * u(rng), 500 * u(rng),  // +-10 %: overlaps and gaps
              w.particles.radius[p] * (1 + 0.1 * u(rng))};
  for (std::size_t r = 0; r < n; ++r) {
    const std::uint32_t k = t.contact[r];
    if (r % 3 == 0) t.prop[r] = 1;
    t.strength[r] = 1 + 0.3 * u(rng);
    const double A = 2 * t.R_bar[r] * w.def.thickness;
    t.Fn_bar[r] = 2 * bond.sigma_c * A * u(rng);  // tension breaks below about -sigma_c A
    t.Fs_bar[r] = 2 * bond.cohesion * A * u(rng);
    t.M_bar[r] = 1e-3 * bond.sigma_c * A * t.R_bar[r] * u(rng);
    c.Fn[k] = 1e3 * (1 + u(rng));
    c.Fs[k] = 2e3 * u(rng);  // often past mu Fn: a slip
    if (r % 5 == 0) c.bond[k] = BondState::broken_shear;
  }
  ContactStore rows_store = c;
  ContactStore lanes_store = c;
  const double dt = 1e-7;
  ForcePass rows{kin.data(), rows_store, dt, w.def.thickness};
  ForcePass lanes{kin.data(), lanes_store, dt, w.def.thickness};
  auto& rt = rows_store.of<ParallelBond>();
  auto& lt = lanes_store.of<ParallelBond>();
  for (std::size_t r = 0; r < n; ++r) ParallelBond::force_row(rows, rt, r);
  ParallelBond::forces(lanes, lt);  // the step's own dispatch: lanes where it can, rows for the last
  if (!lanes_available()) MESSAGE("this CPU has no AVX-512: both sides ran the row kernel");

  // Every branch of the row kernel was taken.
  int tension = 0, shear = 0, open = 0, slipped = 0, broken_before = 0;
  for (std::size_t r = 0; r < n; ++r) {
    const std::uint32_t k = rt.contact[r];
    tension += rows_store.out_break[k] == BreakMode::tension;
    shear += rows_store.out_break[k] == BreakMode::shear;
    open += rows_store.Fn[k] == 0 && rows_store.Fs[k] == 0;
    const double mu = rt.props[rt.prop[r]].linear.mu;
    slipped += rows_store.Fn[k] > 0 && std::abs(rows_store.Fs[k]) == mu * rows_store.Fn[k];
    broken_before += c.bond[k] != BondState::intact;
  }
  CHECK(tension > 0);
  CHECK(shear > 0);
  CHECK(open > 0);
  CHECK(slipped > 0);
  CHECK(broken_before > 0);

  CHECK(same_bits(rows_store.Fn, lanes_store.Fn));
  CHECK(same_bits(rows_store.Fs, lanes_store.Fs));
  CHECK(same_bits(rows_store.out, lanes_store.out));
  CHECK(same_bits(rows_store.out_break, lanes_store.out_break));
  CHECK(same_bits(rt.Fn_bar, lt.Fn_bar));
  CHECK(same_bits(rt.Fs_bar, lt.Fs_bar));
  CHECK(same_bits(rt.M_bar, lt.M_bar));
  CHECK(same_bits(rt.break_Fn, lt.break_Fn));
  CHECK(same_bits(rt.break_Fs, lt.break_Fs));
  CHECK(same_bits(rt.break_M, lt.break_M));
}
