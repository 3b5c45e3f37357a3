#include "dem/engine/step.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <fmt/format.h>

#include "common/error.hpp"
#include "dem/engine/broad_phase.hpp"
#include "dem/engine/integrate.hpp"

namespace gbmlab::dem {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double min_radius(const World& w) {
  double r = kInf;
  for (double v : w.particles.radius) r = std::min(r, v);
  return r;
}

void validate(const WorldDef& d) {
  require_positive(d.thickness, "thickness_m");
  require_finite(d.damping, "damping");
  if (d.damping < 0 || d.damping >= 1) throw_input_error("", 0, "damping", "must lie in [0, 1), got {}", d.damping);
  if (d.dt) require_positive(*d.dt, "dt_s");
  require_safety_factor(d.safety_factor, "safety_factor");
  require_finite(d.skin, "skin_m");
  if (d.skin < 0) throw_input_error("", 0, "skin_m", "must not be negative, got {}", d.skin);
  if (d.watchdog_every < 1) throw_input_error("", 0, "watchdog_every", "must be at least 1");
}

// ---------------------------------------------------------------- neighbours

// Closest point of segment (x0,y0)-(x1,y1) to (px,py).
void closest_on_segment(double x0, double y0, double x1, double y1, double px, double py, double& qx, double& qy) {
  const double ex = x1 - x0, ey = y1 - y0;
  const double s = std::clamp(((px - x0) * ex + (py - y0) * ey) / (ex * ex + ey * ey), 0.0, 1.0);
  qx = x0 + s * ex;
  qy = y0 + s * ey;
}

// The contact store after a broad-phase merge: contact k of the result is the old contact
// source[k], or a new linear contact (source[k] == kNew) for the next of the fresh pair keys.
// Shared columns and every model's table are gathered into the new contact order.
constexpr std::size_t kNew = std::numeric_limits<std::size_t>::max();

ContactStore merged_contacts(World& w, const std::vector<std::size_t>& source, const std::vector<std::uint64_t>& fresh) {
  auto& c = w.contacts;
  const auto& p = w.particles;
  const auto n = static_cast<std::uint32_t>(source.size());
  ContactStore merged;
  std::vector<std::uint32_t> shared(n);
  const auto zero = static_cast<std::uint32_t>(c.size());  // a default row to gather new contacts from
  bool has_new = false;
  for (std::uint32_t k = 0; k < n; ++k) {
    shared[k] = source[k] == kNew ? zero : static_cast<std::uint32_t>(source[k]);
    has_new |= source[k] == kNew;
  }
  if (has_new) detail::append_row(c, ContactColumns::columns);
  detail::gather_rows<ContactColumns>(c, merged, ContactColumns::columns, shared);
  for (std::uint32_t k = 0, f = 0; k < n; ++k) {
    if (source[k] != kNew) continue;
    merged.i[k] = key_i(fresh[f]);
    merged.j[k] = key_j(fresh[f++]);
    merged.model[k] = model_id<Linear>;
    merged.bond[k] = BondState::none;
  }
  for_each_model([&]<typename M>() {
    auto& old_table = c.of<M>();
    auto& table = merged.of<M>();
    table.props = std::move(old_table.props);
    std::vector<std::uint32_t> rows, contacts;
    const auto blank = static_cast<std::uint32_t>(old_table.size());
    bool blank_needed = false;
    for (std::uint32_t k = 0; k < n; ++k) {
      if (merged.model[k] != model_id<M>) continue;
      rows.push_back(source[k] == kNew ? blank : c.row[source[k]]);
      blank_needed |= source[k] == kNew;
      contacts.push_back(k);
    }
    if (blank_needed) detail::append_row(old_table, M::Table::columns);
    detail::gather_rows(old_table, table, M::Table::columns, rows);
    for (std::uint32_t r = 0; r < contacts.size(); ++r) {
      const std::uint32_t k = contacts[r];
      table.contact[r] = k;
      merged.row[k] = r;
      if constexpr (std::is_same_v<M, Linear>)
        if (source[k] == kNew)
          Linear::init(table, r, w.def.new_contacts,
                       {p.radius[merged.i[k]], p.radius[merged.j[k]], w.def.thickness, w.def.stiffness_convention});
    }
  });
  return merged;
}

void rebuild(World& w) {
  auto& p = w.particles;
  auto& c = w.contacts;
  auto& nb = w.neighbours;
  const std::size_t n = p.size();
  nb.skin = w.def.skin > 0 ? w.def.skin : 0.25 * min_radius(w);

  // Contacts: sort what exists (new explicit contacts are appended unsorted), refuse duplicates.
  std::vector<std::size_t> order(c.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return pair_key(c.i[a], c.j[a]) < pair_key(c.i[b], c.j[b]); });
  for (std::size_t k = 1; k < order.size(); ++k)
    if (pair_key(c.i[order[k]], c.j[order[k]]) == pair_key(c.i[order[k - 1]], c.j[order[k - 1]]))
      throw_input_error("", 0, "contacts", "two contacts join particles {} and {}", c.i[order[k]], c.j[order[k]]);

  // Merge with the broad phase: each model says what it keeps (bonds and joints always, a linear
  // contact while its pair is a candidate); the new candidates are added as (not yet touching)
  // linear contacts.
  const auto keeps = [&](std::size_t k, bool candidate) {
    bool kept = false;
    visit_model(c.model[k], [&]<typename M>() { kept = M::kept(c.template of<M>(), c.row[k], c.bond[k], candidate); });
    return kept;
  };
  const auto candidates = candidate_pairs(p.x, p.y, p.radius, nb.skin);
  std::vector<std::size_t> source;
  std::vector<std::uint64_t> fresh;
  source.reserve(candidates.size() + c.size());
  std::size_t a = 0, b = 0;
  while (a < order.size() || b < candidates.size()) {
    const std::uint64_t ka = a < order.size() ? pair_key(c.i[order[a]], c.j[order[a]]) : ~0ull;
    const std::uint64_t kb = b < candidates.size() ? candidates[b] : ~0ull;
    if (ka == kb) {
      const std::size_t k = order[a++];
      if (keeps(k, true)) {
        source.push_back(k);
      } else {  // a joint deleted in large-strain mode: the touching pair starts over as a linear contact
        source.push_back(kNew);
        fresh.push_back(kb);
      }
      ++b;
    } else if (ka < kb) {
      const std::size_t k = order[a++];
      if (keeps(k, false)) source.push_back(k);
    } else {
      source.push_back(kNew);
      fresh.push_back(kb);
      ++b;
    }
  }
  c = merged_contacts(w, source, fresh);

  // Wall contacts: particles within reach of each wall, sorted by (particle, wall).
  auto& wc = w.wall_contacts;
  WallContactStore next;
  std::size_t old = 0;
  for (std::uint32_t q = 0; q < n; ++q)
    for (std::uint32_t s = 0; s < w.walls.size(); ++s) {
      double qx, qy;
      closest_on_segment(w.walls.x0[s], w.walls.y0[s], w.walls.x1[s], w.walls.y1[s], p.x[q], p.y[q], qx, qy);
      const double reach = p.radius[q] + nb.skin;
      if ((p.x[q] - qx) * (p.x[q] - qx) + (p.y[q] - qy) * (p.y[q] - qy) >= reach * reach) continue;
      while (old < wc.size() && (wc.particle[old] < q || (wc.particle[old] == q && wc.wall[old] < s))) ++old;
      const bool kept = old < wc.size() && wc.particle[old] == q && wc.wall[old] == s;
      next.particle.push_back(q);
      next.wall.push_back(s);
      next.Fn.push_back(kept ? wc.Fn[old] : 0.0);
      next.Fs.push_back(kept ? wc.Fs[old] : 0.0);
    }
  next.out_fx.assign(next.size(), 0.0);
  next.out_fy.assign(next.size(), 0.0);
  next.out_m.assign(next.size(), 0.0);
  wc = std::move(next);

  // CSR adjacency in contact order: the per-particle sums never depend on threads.
  nb.offset.assign(n + 1, 0);
  for (std::size_t k = 0; k < c.size(); ++k) ++nb.offset[c.i[k] + 1], ++nb.offset[c.j[k] + 1];
  for (std::size_t q = 0; q < n; ++q) nb.offset[q + 1] += nb.offset[q];
  nb.contact.resize(nb.offset[n]);
  nb.is_B.resize(nb.offset[n]);
  std::vector<std::uint32_t> fill(nb.offset.begin(), nb.offset.end() - 1);
  for (std::size_t k = 0; k < c.size(); ++k) {
    nb.contact[fill[c.i[k]]] = static_cast<std::uint32_t>(k), nb.is_B[fill[c.i[k]]++] = 0;
    nb.contact[fill[c.j[k]]] = static_cast<std::uint32_t>(k), nb.is_B[fill[c.j[k]]++] = 1;
  }
  nb.wall_offset.assign(n + 1, 0);
  for (std::size_t k = 0; k < wc.size(); ++k) ++nb.wall_offset[wc.particle[k] + 1];
  for (std::size_t q = 0; q < n; ++q) nb.wall_offset[q + 1] += nb.wall_offset[q];

  nb.x_ref = p.x;
  nb.y_ref = p.y;
  nb.wall_ref.assign(w.walls.size(), 0.0);
  nb.valid = true;
}

void update_timestep(World& w) {
  auto& p = w.particles;
  if (w.def.density_scaling) {
    if (!w.def.dt) throw_input_error("", 0, "dt_s", "density scaling needs a given timestep");
    std::vector<double> k_tran, k_rot;
    stiffness_sums(w, k_tran, k_rot);
    const double f = *w.def.dt / w.def.safety_factor;
    for (std::size_t q = 0; q < p.size(); ++q) {
      if (p.kind[q] != ParticleKind::free) continue;
      p.inv_mass[q] = k_tran[q] > 0 ? 1.0 / (k_tran[q] * f * f) : 1.0 / p.mass[q];
      p.inv_inertia[q] = k_rot[q] > 0 ? 1.0 / (k_rot[q] * f * f) : 1.0 / p.inertia[q];
    }
    w.dt = *w.def.dt;
    w.dt_critical = f;
    return;
  }
  for (std::size_t q = 0; q < p.size(); ++q)  // real inertia (also after a density-scaled phase)
    if (p.kind[q] == ParticleKind::free) p.inv_mass[q] = 1.0 / p.mass[q], p.inv_inertia[q] = 1.0 / p.inertia[q];
  std::uint32_t who = 0;
  w.dt_critical = critical_timestep(w, &who);
  w.dt_critical_particle = who;
  if (!std::isfinite(w.dt_critical)) {  // nothing touches anything: any step is stable
    if (w.def.dt) w.dt = *w.def.dt;
    if (w.dt > 0) return;
    throw_input_error("", 0, "dt_s", "no particle has a contact or wall: give dt_s, the critical timestep is undefined");
  }
  if (!w.def.dt) {
    w.dt = w.def.safety_factor * w.dt_critical;
    if (!(w.dt > 0) || !std::isfinite(w.dt))
      throw_input_error("", 0, "dt_s", "the critical timestep of particle {} is {} s: the run would not advance", who, w.dt_critical);
    return;
  }
  w.dt = *w.def.dt;
  if (w.dt > w.dt_critical) {
    const auto why = fmt::format("{:.4g} s exceeds the critical timestep {:.4g} s set by particle {}", w.dt,
                                 w.dt_critical, who);
    if (w.step == 0) throw_input_error("", 0, "dt_s", "{}", why);
    throw SimulationError(w.step, "unstable timestep: " + why);
  }
}

bool moved_beyond_skin(const World& w) {
  const auto& p = w.particles;
  const auto& nb = w.neighbours;
  const double limit2 = 0.25 * nb.skin * nb.skin;
  double worst = 0;
#pragma omp parallel for schedule(static) reduction(max : worst)
  for (std::size_t q = 0; q < p.size(); ++q) {
    const double dx = p.x[q] - nb.x_ref[q], dy = p.y[q] - nb.y_ref[q];
    worst = std::max(worst, dx * dx + dy * dy);
  }
  for (double d : nb.wall_ref) worst = std::max(worst, d * d);
  return worst > limit2;
}

// ---------------------------------------------------------------- forces

// Every model's kernel over its own rows, all in one parallel region (each loop is an
// `omp for nowait`): a contact writes only its own slots.
void contact_forces(World& w, double dt) {
  const auto& p = w.particles;
  auto& kin = w.kinematics;
  kin.resize(p.size());
  ForcePass f{kin.data(), w.contacts, dt, w.def.thickness};
  const std::size_t n = p.size();
#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (std::size_t q = 0; q < n; ++q) kin[q] = {p.x[q], p.y[q], p.vx[q], p.vy[q], p.w[q], p.radius[q]};
    for_each_model([&]<typename M>() { M::forces(f, w.contacts.of<M>()); });
  }
}

void wall_forces(World& w, double dt) {
  const auto& p = w.particles;
  const auto& s = w.walls;
  auto& wc = w.wall_contacts;
  const std::size_t n = wc.size();
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t q = wc.particle[k], v = wc.wall[k];
    double qx, qy;
    closest_on_segment(s.x0[v], s.y0[v], s.x1[v], s.y1[v], p.x[q], p.y[q], qx, qy);
    const double dx = p.x[q] - qx, dy = p.y[q] - qy;  // from the wall (A) to the ball (B)
    const double d = std::sqrt(dx * dx + dy * dy);
    const double nx = d > 0 ? dx / d : 0.0, ny = d > 0 ? dy / d : 1.0;
    const double gap = d - p.radius[q];
    const double LB = p.radius[q] + 0.5 * gap;
    const double dUx = (p.vx[q] + p.w[q] * LB * ny - s.vx[v]) * dt;
    const double dUy = (p.vy[q] - p.w[q] * LB * nx - s.vy[v]) * dt;
    const Increment inc{-(dUx * nx + dUy * ny), -dUx * ny + dUy * nx, 0};
    const auto lin = linear_contact({s.kn[v], s.ks[v], s.mu[v], false}, {wc.Fn[k], wc.Fs[k]}, gap, inc);
    wc.Fn[k] = lin.Fn;
    wc.Fs[k] = lin.Fs;
    wc.out_fx[k] = lin.Fn * nx - lin.Fs * ny;
    wc.out_fy[k] = lin.Fn * ny + lin.Fs * nx;
    wc.out_m[k] = -LB * lin.Fs;
  }
}

void sum_forces(World& w) {
  auto& p = w.particles;
  const auto& c = w.contacts;
  const auto& wc = w.wall_contacts;
  const auto& nb = w.neighbours;
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
  for (std::size_t q = 0; q < n; ++q) {
    double fx = 0, fy = 0, m = 0;
    for (std::uint32_t e = nb.offset[q]; e < nb.offset[q + 1]; ++e) {
      const std::uint32_t k = nb.contact[e];
      const auto& o = c.out[k];
      // Without a branch: which side a particle is of its next contact is a coin toss, and each
      // misprediction dropped the loads in flight. Once the slots outgrow the cache (40k
      // particles) that made these sums a quarter of a step; branch-free, 1.12x the whole step.
      // The force times +-1 has the bits of fx -= o.fx on A.
      const std::uint8_t b = nb.is_B[e];
      const double side = 2.0 * b - 1.0;
      fx += side * o.fx, fy += side * o.fy, m += o.m[b];
    }
    for (std::uint32_t k = nb.wall_offset[q]; k < nb.wall_offset[q + 1]; ++k)
      fx += wc.out_fx[k], fy += wc.out_fy[k], m += wc.out_m[k];
    p.fx[q] = fx, p.fy[q] = fy, p.m[q] = m;
  }
  auto& s = w.walls;
  std::fill(s.fx.begin(), s.fx.end(), 0.0);
  std::fill(s.fy.begin(), s.fy.end(), 0.0);
  for (std::size_t k = 0; k < wc.size(); ++k) s.fx[wc.wall[k]] -= wc.out_fx[k], s.fy[wc.wall[k]] -= wc.out_fy[k];
}

void collect_breaks(World& w) {
  auto& c = w.contacts;
  const auto& p = w.particles;
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (c.out_break[k] == BreakMode::none) continue;
    const auto a = c.i[k], b = c.j[k];
    const double dx = p.x[b] - p.x[a], dy = p.y[b] - p.y[a], d = std::hypot(dx, dy);
    const double gap = d - p.radius[a] - p.radius[b], s = d > 0 ? (p.radius[a] + 0.5 * gap) / d : 0.5;
    BreakEvent e{w.step, w.time, a, b, c.model[k], model_kind(c.model[k]), c.out_break[k], 0, 0, 0,
                 p.x[a] + s * dx, p.y[a] + s * dy, dx / d, dy / d};
    visit_model(c.model[k], [&]<typename M>() { M::on_break(c.of<M>(), c.row[k], e); });
    w.events.push_back(e);
    c.bond[k] = c.out_break[k] == BreakMode::tension ? BondState::broken_tension : BondState::broken_shear;
  }
}

void forces(World& w, double dt) {
  contact_forces(w, dt);
  wall_forces(w, dt);
  sum_forces(w);
  collect_breaks(w);
}

void integrate(World& w) {
  const double dt = w.dt;
  integrate_particles(w.particles, dt, w.def.damping);
  auto& s = w.walls;
  for (std::size_t v = 0; v < s.size(); ++v) {
    s.x0[v] += s.vx[v] * dt, s.x1[v] += s.vx[v] * dt;
    s.y0[v] += s.vy[v] * dt, s.y1[v] += s.vy[v] * dt;
    w.neighbours.wall_ref[v] += std::hypot(s.vx[v], s.vy[v]) * dt;
  }
}

void watchdog(const World& w) {
  const auto& p = w.particles;
  for (std::size_t q = 0; q < p.size(); ++q) {
    const double vals[] = {p.x[q], p.y[q], p.vx[q], p.vy[q], p.w[q], p.fx[q], p.fy[q], p.m[q]};
    for (double v : vals)
      if (!std::isfinite(v))
        throw SimulationError(w.step, fmt::format("particle {} has a non-finite position, velocity or force", q));
    // A quasi-static DEM never moves a particle a tenth of its radius in one step.
    const double travel = std::hypot(p.vx[q], p.vy[q]) * w.dt;
    if (travel > w.def.max_travel * p.radius[q])
      throw SimulationError(w.step, fmt::format("blow-up: particle {} moved {:.3g} m in one step ({:.3g} of its radius)",
                                                q, travel, travel / p.radius[q]));
  }
}

}  // namespace

SimulationError::SimulationError(std::int64_t step, const std::string& why)
    : std::runtime_error(fmt::format("step {}: {}", step, why)), step_(step) {}

void prepare(World& w) {
  validate(w.def);
  if (w.particles.size() == 0) throw_input_error("", 0, "particles", "the world has no particles");
  rebuild(w);
  update_timestep(w);
  forces(w, 0.0);
  w.ready = true;
}

void step(World& w) {
  if (!w.ready) prepare(w);
  integrate(w);
  w.time += w.dt;
  ++w.step;
  if (!w.neighbours.valid || moved_beyond_skin(w)) {  // invalid: radii, particles or contacts changed
    rebuild(w);
    update_timestep(w);
  }
  forces(w, w.dt);
  if (w.step % w.def.watchdog_every == 0) watchdog(w);
}

void run(World& w, std::int64_t steps) {
  for (std::int64_t s = 0; s < steps; ++s) step(w);
}

void stiffness_sums(const World& w, std::vector<double>& k_tran, std::vector<double>& k_rot) {
  const auto& p = w.particles;
  const auto& c = w.contacts;
  const auto& nb = w.neighbours;
  const double t = w.def.thickness;
  k_tran.assign(p.size(), 0.0);
  k_rot.assign(p.size(), 0.0);
  for (std::uint32_t q = 0; q < p.size(); ++q) {
    const double R2 = p.radius[q] * p.radius[q];
    StiffnessSum s;
    for (std::uint32_t e = nb.offset[q]; e < nb.offset[q + 1]; ++e) {
      const std::uint32_t k = nb.contact[e];
      visit_model(c.model[k], [&]<typename M>() { M::add_stiffness(c.of<M>(), c.row[k], c.bond[k], R2, t, s); });
    }
    for (std::uint32_t k = nb.wall_offset[q]; k < nb.wall_offset[q + 1]; ++k) {
      const auto v = w.wall_contacts.wall[k];
      s.k_tran += w.walls.kn[v] + w.walls.ks[v];
      s.k_rot += w.walls.ks[v] * R2;
    }
    k_tran[q] = s.k_tran, k_rot[q] = s.k_rot;
  }
}

double critical_timestep(const World& w, std::uint32_t* particle) {
  const auto& p = w.particles;
  std::vector<double> k_tran, k_rot;
  stiffness_sums(w, k_tran, k_rot);
  double best = kInf;
  std::uint32_t who = 0;
  for (std::uint32_t q = 0; q < p.size(); ++q) {
    if (p.kind[q] == ParticleKind::fixed) continue;  // driven particles count: they set the increments
    const double dt_q = std::min(k_tran[q] > 0 ? std::sqrt(p.mass[q] / k_tran[q]) : kInf,
                                 k_rot[q] > 0 ? std::sqrt(p.inertia[q] / k_rot[q]) : kInf);
    if (dt_q < best) best = dt_q, who = q;
  }
  if (particle) *particle = who;
  return best;
}

Energy energy(const World& w) {
  const auto& p = w.particles;
  const auto& c = w.contacts;
  Energy e;
  for (std::size_t q = 0; q < p.size(); ++q)
    if (p.kind[q] != ParticleKind::fixed)
      e.kinetic += 0.5 * p.mass[q] * (p.vx[q] * p.vx[q] + p.vy[q] * p.vy[q]) + 0.5 * p.inertia[q] * p.w[q] * p.w[q];
  for (std::size_t k = 0; k < c.size(); ++k)
    visit_model(c.model[k], [&]<typename M>() {
      M::add_energy(c.of<M>(), c.row[k], c.bond[k], c.Fn[k], c.Fs[k], w.def.thickness, e.strain);
    });
  const auto& wc = w.wall_contacts;
  for (std::size_t k = 0; k < wc.size(); ++k)
    e.strain += spring_energy(wc.Fn[k], w.walls.kn[wc.wall[k]]) + spring_energy(wc.Fs[k], w.walls.ks[wc.wall[k]]);
  return e;
}

std::uint64_t state_hash(const World& w) {
  // Field by field, contact by contact: the hash names the state, not the store's layout, so a
  // change of layout that keeps the physics keeps the hash.
  std::uint64_t h = 1469598103934665603ull;
  auto byte = [&](std::uint64_t bits, int n) {
    for (int b = 0; b < n; ++b) h = (h ^ ((bits >> (8 * b)) & 0xff)) * 1099511628211ull;
  };
  auto real = [&](double d) {
    std::uint64_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    byte(bits, 8);
  };
  auto integer = [&](std::uint64_t v) { byte(v, 8); };
  integer(static_cast<std::uint64_t>(w.step));
  real(w.time);
  const auto& p = w.particles;
  for (std::size_t q = 0; q < p.size(); ++q) real(p.x[q]), real(p.y[q]), real(p.vx[q]), real(p.vy[q]), real(p.w[q]);
  const auto& c = w.contacts;
  for (std::size_t k = 0; k < c.size(); ++k) {
    integer(c.i[k]), integer(c.j[k]), integer(c.model[k]), integer(static_cast<std::uint64_t>(c.bond[k]));
    const auto s = c.state(k);
    real(c.Fn[k]), real(c.Fs[k]), real(s.bond_Fn), real(s.bond_Fs), real(s.bond_M), real(s.gap);
    if (s.slip != 0) real(s.slip);  // only wearing joints have it: the hashes of the others stay as pinned
  }
  const auto& s = w.walls;
  for (std::size_t v = 0; v < s.size(); ++v) real(s.x0[v]), real(s.y0[v]), real(s.x1[v]), real(s.y1[v]), real(s.vx[v]), real(s.vy[v]);
  const auto& wc = w.wall_contacts;
  for (std::size_t k = 0; k < wc.size(); ++k) integer(wc.particle[k]), integer(wc.wall[k]), real(wc.Fn[k]), real(wc.Fs[k]);
  for (const auto& e : w.events) {
    integer(static_cast<std::uint64_t>(e.step)), integer(e.i), integer(e.j);
    integer(e.model), integer(static_cast<std::uint64_t>(e.mode));
    real(e.Fn), real(e.Fs), real(e.M);
  }
  return h;
}

void set_wall_velocity(World& w, std::uint32_t wall, double vx, double vy) {
  if (wall >= w.walls.size()) throw_input_error("", 0, "wall", "wall {} does not exist", wall);
  w.walls.vx[wall] = vx;
  w.walls.vy[wall] = vy;
}

}  // namespace gbmlab::dem
