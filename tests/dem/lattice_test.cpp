// Elastic modulus and Poisson's ratio of a bonded triangular lattice against the closed form
// (spec section 8, item 7): E_2D = 2 sqrt(3) kn (kn + ks) / ((3 kn + ks) t),
// nu_2D = (kn - ks) / (3 kn + ks), kn and ks the total pair stiffnesses.
#include <doctest/doctest.h>

#include "tests/approx.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "dem/lab/gauge.hpp"
#include "fixtures.hpp"

using namespace gbmlab::dem;
using namespace gbmlab::dem::testing;

namespace {

struct Moduli {
  double E = 0, nu = 0, kn = 0, ks = 0;
};

Moduli closed_form(double kn, double ks) {
  return {2 * std::sqrt(3.0) * kn * (kn + ks) / (3 * kn + ks), (kn - ks) / (3 * kn + ks), kn, ks};  // t = 1
}

BondDef stiff_bond(double kratio) {
  BondDef bond;
  bond.E_bar = 30e9, bond.kratio = kratio, bond.sigma_c = 1e12, bond.cohesion = 1e12, bond.phi_deg = 40;
  return bond;
}

// Pair stiffnesses of the first bond (all pairs are alike).
void pair_stiffness(const World& w, Moduli& m) {
  const auto& b = w.contacts.of<ParallelBond>();
  if (b.size() == 0) return;
  const double A = 2 * b.R_bar[0] * w.def.thickness;
  m.kn = b.kn[0] + b.kn_bar[0] * A;
  m.ks = b.ks[0] + b.ks_bar[0] * A;
}

// Uniaxial compression by equal and opposite forces on the top and bottom rows, sides free,
// relaxed with local damping; strain read by the virtual lab's central gauges (dem/lab/gauge.hpp).
// prestressed: linear parts (absolute mode) on slightly overlapped pairs, so they act in tension
// too, as the closed form assumes; otherwise the linear part is negligible and the bonds carry
// everything. The strain is taken between the unloaded and the loaded equilibrium.
Moduli relaxed(int cols, double kratio_linear, double kratio_bond, bool prestressed) {
  const double R = 1e-3, t = 1;
  LinearDef lin;
  lin.kratio = kratio_linear, lin.mu = 100;
  if (prestressed) {
    lin.E_c = 30e9;
  } else {
    lin.kn = 1.0, lin.ks = 1.0 / kratio_linear;
  }
  const int rows = 2 * (cols * 2 / 3) + 1;  // odd: top and bottom rows aligned, so no couple
  auto L = bonded_lattice(rows, cols, R, lin, stiff_bond(kratio_bond));
  auto& w = L.world;
  if (prestressed)
    for (auto& r : w.particles.radius) r *= 1.001;
  w.def.new_contacts = lin;
  prepare(w);
  if (prestressed) run(w, 30000);  // the prestress relaxes into a self-equilibrated state
  double x_lo = w.particles.x[0], x_hi = x_lo, y_lo = w.particles.y[0], y_hi = y_lo;
  for (std::size_t q = 0; q < w.particles.size(); ++q)
    x_lo = std::min(x_lo, w.particles.x[q]), x_hi = std::max(x_hi, w.particles.x[q]),
    y_lo = std::min(y_lo, w.particles.y[q]), y_hi = std::max(y_hi, w.particles.y[q]);
  const auto gauge = place_gauge(w.particles, x_lo - R, y_lo - R, x_hi + R, y_hi + R);  // the virtual lab's gauges
  const double sigma = 1e6, f = sigma * 2 * R * t;
  for (int c = 0; c < L.cols; ++c) {
    apply_force(w, L.at(0, c), 0, f);
    apply_force(w, L.at(L.rows - 1, c), 0, -f);
  }
  run(w, 40000);
  const auto strain = read_gauge(gauge, w.particles);
  Moduli m{sigma / strain.axial, -strain.lateral / strain.axial};
  pair_stiffness(w, m);
  return m;
}

}  // namespace

namespace {
// sigma_ab = (1/V) sum over the interior particles' contacts of 1/2 f_a l_b (f on B, l = x_B - x_A,
// compression positive), V = 2 sqrt(3) R^2 t per particle.
Eigen::Matrix2d interior_stress(const Lattice& L, int margin) {
  const auto& w = L.world;
  Eigen::Matrix2d s = Eigen::Matrix2d::Zero();
  int n = 0;
  for (int r = margin; r < L.rows - margin; ++r)
    for (int c = margin; c < L.cols - margin; ++c, ++n) {
      const auto q = L.at(r, c);
      for (std::uint32_t e = w.neighbours.offset[q]; e < w.neighbours.offset[q + 1]; ++e) {
        const auto k = w.neighbours.contact[e];
        const auto a = w.contacts.i[k], b = w.contacts.j[k];
        const Eigen::Vector2d f(w.contacts.out[k].fx, w.contacts.out[k].fy);
        const Eigen::Vector2d l(w.particles.x[b] - w.particles.x[a], w.particles.y[b] - w.particles.y[a]);
        s += 0.5 * f * l.transpose();
      }
    }
  return s / (n * 2 * std::sqrt(3.0) * L.R * L.R * w.def.thickness);
}
}  // namespace

TEST_CASE("lattice: an imposed uniaxial strain gives the closed-form stresses and interior equilibrium") {
  // Exact check of the implemented pair laws: every particle is moved affinely for one step
  // (eps_yy = -e, eps_xx = 0, no spin). Linear parts sit on slightly overlapped pairs so they
  // act both ways; their prestress is isotropic and is subtracted.
  for (double kratio : {2.5, 1.0, 4.0}) {
    LinearDef lin;
    lin.E_c = 30e9, lin.kratio = kratio, lin.mu = 100;
    const double e = 1e-5;
    auto L = bonded_lattice(15, 14, 1e-3, lin, stiff_bond(kratio));
    auto& w = L.world;
    for (auto& r : w.particles.radius) r *= 1.001;
    w.def.new_contacts = lin;
    prepare(w);
    const Eigen::Matrix2d prestress = interior_stress(L, 3);
    const std::vector<double> f0x = w.particles.fx, f0y = w.particles.fy;
    const double y_mid = w.particles.y[L.at(7, 0)];
    for (std::uint32_t q = 0; q < w.particles.size(); ++q)
      prescribe_velocity(w, q, 0, -e * (w.particles.y[q] - y_mid) / w.dt);
    step(w);
    const Eigen::Matrix2d ds = interior_stress(L, 3) - prestress;
    Moduli m;
    pair_stiffness(w, m);
    const auto expected = closed_form(m.kn, m.ks);
    CAPTURE(kratio);
    // eps_xx = 0: sigma_yy = E/(1 - nu^2) e and sigma_xx = nu sigma_yy (2D isotropic Hooke)
    CHECK(ds(1, 1) / e == approx(expected.E / (1 - expected.nu * expected.nu)).epsilon(2e-3));
    CHECK(std::abs(ds(0, 0) / ds(1, 1) - expected.nu) < 2e-3);
    CHECK(std::abs(ds(0, 1)) < 1e-6 * std::abs(ds(1, 1)));
    double imbalance = 0, scale = 0;
    for (int r = 3; r < L.rows - 3; ++r)
      for (int c = 3; c < L.cols - 3; ++c) {
        const auto q = L.at(r, c);
        imbalance = std::max(imbalance, std::hypot(w.particles.fx[q] - f0x[q], w.particles.fy[q] - f0y[q]));
      }
    for (std::size_t k = 0; k < w.contacts.size(); ++k) scale = std::max(scale, std::abs(w.contacts.state(k).bond_Fn));
    CHECK(imbalance < 1e-6 * scale);  // affine with zero spin is equilibrium
  }
}

TEST_CASE("lattice: relaxed under uniaxial stress, E and nu extrapolate to the closed form within 2 %") {
  // Free edges carry a surface effect that fades as 1/width; two widths remove it (Richardson).
  for (bool prestressed : {false, true}) {
    const auto small = relaxed(16, 2.5, 2.5, prestressed), large = relaxed(32, 2.5, 2.5, prestressed);
    const auto expected = closed_form(large.kn, large.ks);
    const double E = 2 * large.E - small.E, nu = 2 * large.nu - small.nu;
    CAPTURE(prestressed);
    CHECK(large.E == approx(expected.E).epsilon(0.02));  // E hardly feels the edges
    CHECK(E == approx(expected.E).epsilon(0.02));
    CHECK(nu == approx(expected.nu).epsilon(0.02));
    CHECK(std::abs(large.nu - expected.nu) < std::abs(small.nu - expected.nu));  // converging with size
  }
}
