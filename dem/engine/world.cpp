#include "dem/engine/world.hpp"

#include <cmath>
#include <numbers>

#include "common/error.hpp"

namespace gbmlab::dem {
namespace {

void check_particle(const World& w, std::uint32_t p, const char* what) {
  if (p >= w.particles.size())
    throw_input_error("", 0, what, "particle {} does not exist ({} particles)", p, w.particles.size());
}

}  // namespace

void require_safety_factor(double value, const std::string& field) {
  if (!(value > 0 && value <= kMaxSafetyFactor))
    throw_input_error("", 0, field, "must lie in (0, {:.4g}], got {}", kMaxSafetyFactor, value);
}

std::uint32_t add_particle(World& w, double x, double y, double radius, double density) {
  require_finite(x, "x");
  require_finite(y, "y");
  require_positive(radius, "r");
  require_positive(density, "density");
  auto& p = w.particles;
  const double mass = density * std::numbers::pi * radius * radius * w.def.thickness;
  const double inertia = 0.5 * mass * radius * radius;
  if (!(inertia > 0) || !std::isfinite(1.0 / inertia) || !std::isfinite(mass))
    throw_input_error("", 0, "r", "a disk of radius {} m and density {} kg/m^3 has no representable mass or inertia", radius, density);
  for (auto* col : {&p.x, &p.y, &p.vx, &p.vy, &p.w, &p.fx, &p.fy, &p.m, &p.radius, &p.inv_mass, &p.inv_inertia,
                    &p.applied_fx, &p.applied_fy, &p.mass, &p.inertia, &p.prescribed_vx, &p.prescribed_vy, &p.prescribed_w})
    col->push_back(0.0);
  const auto id = static_cast<std::uint32_t>(p.size() - 1);
  p.x[id] = x;
  p.y[id] = y;
  p.radius[id] = radius;
  p.mass[id] = mass;
  p.inertia[id] = inertia;
  p.inv_mass[id] = 1.0 / mass;
  p.inv_inertia[id] = 1.0 / inertia;
  p.kind.push_back(ParticleKind::free);
  w.neighbours.valid = false;
  w.ready = false;
  return id;
}

void set_velocity(World& w, std::uint32_t id, double vx, double vy, double omega) {
  check_particle(w, id, "particle");
  require_finite(vx, "vx");
  require_finite(vy, "vy");
  require_finite(omega, "omega");
  w.particles.vx[id] = vx;
  w.particles.vy[id] = vy;
  w.particles.w[id] = omega;
}

void fix_particle(World& w, std::uint32_t id) {
  check_particle(w, id, "particle");
  auto& p = w.particles;
  p.kind[id] = ParticleKind::fixed;
  p.vx[id] = p.vy[id] = p.w[id] = 0;
  p.inv_mass[id] = p.inv_inertia[id] = 0;
}

void prescribe_velocity(World& w, std::uint32_t id, double vx, double vy, double omega) {
  check_particle(w, id, "particle");
  require_finite(vx, "velocity");
  require_finite(vy, "velocity");
  require_finite(omega, "omega");
  auto& p = w.particles;
  p.kind[id] = ParticleKind::velocity;
  p.prescribed_vx[id] = p.vx[id] = vx;
  p.prescribed_vy[id] = p.vy[id] = vy;
  p.prescribed_w[id] = p.w[id] = omega;
  p.inv_mass[id] = p.inv_inertia[id] = 0;
}

void apply_force(World& w, std::uint32_t id, double fx, double fy) {
  check_particle(w, id, "particle");
  require_finite(fx, "force");
  require_finite(fy, "force");
  w.particles.applied_fx[id] = fx;
  w.particles.applied_fy[id] = fy;
}

void set_radius(World& w, std::uint32_t id, double radius) {
  check_particle(w, id, "particle");
  require_positive(radius, "r");
  auto& p = w.particles;
  const double scale2 = (radius * radius) / (p.radius[id] * p.radius[id]);
  p.radius[id] = radius;
  p.mass[id] *= scale2;
  p.inertia[id] *= scale2 * scale2;
  if (p.kind[id] == ParticleKind::free) p.inv_mass[id] = 1 / p.mass[id], p.inv_inertia[id] = 1 / p.inertia[id];
  w.neighbours.valid = false;
  w.ready = false;  // contacts, timestep (or scaled inertia) and forces are redone before the next step
}

namespace detail {
std::size_t new_pair(World& w, std::uint32_t i, std::uint32_t j, bool& swapped) {
  check_particle(w, i, "i");
  check_particle(w, j, "j");
  if (i == j) throw_input_error("", 0, "j", "a contact joins two different particles, got {} twice", i);
  swapped = i > j;
  if (swapped) std::swap(i, j);
  auto& c = w.contacts;
  const std::size_t k = append_row(c, ContactColumns::columns);
  c.i[k] = i;
  c.j[k] = j;
  w.neighbours.valid = false;
  w.ready = false;
  return k;
}
}  // namespace detail

std::uint32_t add_wall(World& w, double x0, double y0, double x1, double y1, double vx, double vy, double kn, double ks,
                       double mu) {
  for (double v : {x0, y0, x1, y1}) require_finite(v, "p0/p1");
  if (x0 == x1 && y0 == y1) throw_input_error("", 0, "p1", "a wall segment needs two distinct end points");
  require_finite(vx, "velocity");
  require_finite(vy, "velocity");
  require_positive(kn, "kn");
  require_finite(ks, "ks");
  if (ks < 0) throw_input_error("", 0, "ks", "must not be negative, got {}", ks);
  require_finite(mu, "mu");
  if (mu < 0) throw_input_error("", 0, "mu", "must not be negative, got {}", mu);
  auto& s = w.walls;
  s.x0.push_back(x0), s.y0.push_back(y0), s.x1.push_back(x1), s.y1.push_back(y1);
  s.vx.push_back(vx), s.vy.push_back(vy), s.kn.push_back(kn), s.ks.push_back(ks), s.mu.push_back(mu);
  s.fx.push_back(0), s.fy.push_back(0);
  w.neighbours.valid = false;
  w.ready = false;
  return static_cast<std::uint32_t>(s.size() - 1);
}

}  // namespace gbmlab::dem
