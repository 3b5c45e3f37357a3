#include "dem/lab/genesis.hpp"

#include <algorithm>
#include <cmath>
#include <array>
#include <numbers>

#include <fmt/format.h>

#include "common/error.hpp"
#include "dem/engine/step.hpp"

namespace gbmlab::dem {

double uniform01(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

std::function<double(std::uint64_t&)> uniform_radius(double r_min, double r_max) {
  return [=](std::uint64_t& s) { return r_min + (r_max - r_min) * uniform01(s); };
}

std::function<double(std::uint64_t&)> discrete_radius(std::vector<double> radii, std::vector<double> fractions) {
  return [radii = std::move(radii), fractions = std::move(fractions)](std::uint64_t& s) {
    double u = uniform01(s);
    for (std::size_t k = 0; k + 1 < radii.size(); ++k) {
      if (u < fractions[k]) return radii[k];
      u -= fractions[k];
    }
    return radii.back();
  };
}

std::vector<int> contact_counts(const World& w) {
  std::vector<int> n(w.particles.size(), 0);
  const auto& c = w.contacts;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const bool active = c.model[k] != model_id<Linear> || c.Fn[k] > 0;
    if (active) ++n[c.i[k]], ++n[c.j[k]];
  }
  for (std::size_t k = 0; k < w.wall_contacts.size(); ++k)
    if (w.wall_contacts.Fn[k] > 0) ++n[w.wall_contacts.particle[k]];
  return n;
}

Packing pack_disks(const PackingDef& def, const std::function<double(std::uint64_t&)>& draw,
                   const std::function<void(const std::string&)>& progress) {
  require_positive(def.width, "width_m");
  require_positive(def.height, "height_m");
  require_range(def.porosity, 0.05, 0.9, "porosity");
  std::uint64_t rng = def.seed;
  std::vector<double> radii;
  double area = 0;
  const double target = (1 - def.porosity) * def.width * def.height;
  while (area < target) {
    const double r = draw(rng);
    radii.push_back(r);
    area += std::numbers::pi * r * r;
  }
  double r_max = *std::max_element(radii.begin(), radii.end());
  if (2 * r_max >= std::min(def.width, def.height))
    throw_input_error("", 0, "size", "the specimen ({} x {} m) is too small for disks of radius {} m", def.width,
                      def.height, r_max);

  World w;
  w.def.thickness = 1.0;
  w.def.damping = 0.7;
  w.def.density_scaling = true;
  w.def.max_travel = 5.0;  // the first steps push random overlaps apart; only a runaway counts
  w.def.dt = 1.0;  // [s] fictitious: inertia is scaled to the stiffness (spec 1.7)
  w.def.stiffness_convention = def.convention;
  w.def.new_contacts.E_c = def.E_c;
  w.def.new_contacts.kratio = def.kratio;
  w.def.new_contacts.mu = 0;  // frictionless genesis
  for (double r : radii) {
    const double x = r + (def.width - 2 * r) * uniform01(rng), y = r + (def.height - 2 * r) * uniform01(rng);
    add_particle(w, x, y, 0.5 * r, def.density);
  }
  const double kw = linear_kn_wall(def.E_c, 1.0), W = def.width, H = def.height;
  const double m = 2 * r_max;  // walls reach past the corners
  add_wall(w, -m, 0, W + m, 0, 0, 0, kw, 0, 0);  // bottom, inward +y
  add_wall(w, W, -m, W, H + m, 0, 0, kw, 0, 0);  // right, inward -x
  add_wall(w, W + m, H, -m, H, 0, 0, kw, 0, 0);  // top, inward -y
  add_wall(w, 0, H + m, 0, -m, 0, 0, kw, 0, 0);  // left, inward +x
  Packing out;
  auto relax = [&](int steps) {
    run(w, steps);
    if (def.stop && def.stop->load()) throw Interrupted("interrupted during genesis; nothing was written");
  };

  // Grow to full size in stages, relaxing after each.
  for (int s = 1; s <= def.growth_stages; ++s) {
    const double f = 0.5 + 0.5 * s / def.growth_stages;
    for (std::uint32_t q = 0; q < radii.size(); ++q) set_radius(w, q, f * radii[q]);
    relax(def.stage_steps);
  }
  relax(def.relax_steps);
  if (progress) progress(fmt::format("{} disks grown to size", radii.size()));

  // Isotropic stress: scale all radii together (the walls stay put) until the mean stress of the
  // contacts, sigma = (1/2A) sum F_n L (Love), is near sigma0: bracket, then bisect the scale.
  auto box = [&] {
    return std::array<double, 4>{w.walls.y0[0], w.walls.x0[1], w.walls.y0[2], w.walls.x0[3]};  // bottom, right, top, left
  };
  auto mean_stress = [&] {
    const auto& c = w.contacts;
    const auto& p = w.particles;
    double sum = 0;
    for (std::size_t k = 0; k < c.size(); ++k)
      if (c.Fn[k] > 0) sum += c.Fn[k] * std::hypot(p.x[c.j[k]] - p.x[c.i[k]], p.y[c.j[k]] - p.y[c.i[k]]);
    return 0.5 * sum / (W * H * w.def.thickness);  // mean of the two normal stresses
  };
  // A controller on the radii, approached from above so the packing stays jammed (shrinking
  // below jamming and growing back is not reversible: the disks would have moved apart):
  // scale by 1 + (sigma0 - sigma)/E_c per relaxation chunk, stress ~ E_c x strain.
  auto install_stress = [&] {
    const int chunk = std::max(100, def.stage_steps / 2);
    for (int it = 0; it < 400; ++it) {
      relax(chunk);
      const double s = mean_stress();
      if (s > 0.9 * def.sigma0 && s < 1.1 * def.sigma0) return;
      const double f = s > def.sigma0 ? std::max(0.995, 1 + (def.sigma0 - s) / def.E_c)
                                      : std::min(1.001, 1 + std::max((def.sigma0 - s) / def.E_c, 1e-5));
      for (std::uint32_t q = 0; q < radii.size(); ++q) set_radius(w, q, f * w.particles.radius[q]);
    }
  };
  install_stress();

  // Floaters: a disk with fewer than three contacts grows toward its third-smallest gap (at most
  // 0.2 % of its radius a pass); repeat with relaxation until few are left or the stress has
  // passed floater_stress_cap x sigma0 (the test does not inherit it: bonds start at zero force).
  std::size_t floaters = 0;
  for (int pass = 0; pass < def.floater_passes; ++pass) {
    const auto counts = contact_counts(w);
    std::vector<std::vector<double>> gaps(radii.size());
    const auto& c = w.contacts;
    const auto& p = w.particles;
    for (std::size_t k = 0; k < c.size(); ++k) {
      const double g = std::hypot(p.x[c.j[k]] - p.x[c.i[k]], p.y[c.j[k]] - p.y[c.i[k]]) - p.radius[c.i[k]] - p.radius[c.j[k]];
      gaps[c.i[k]].push_back(g), gaps[c.j[k]].push_back(g);
    }
    floaters = 0;
    for (std::uint32_t q = 0; q < counts.size(); ++q) {
      if (counts[q] >= 3 || gaps[q].size() < 3) continue;
      ++floaters;
      std::nth_element(gaps[q].begin(), gaps[q].begin() + 2, gaps[q].end());
      // Small steps, so that the stress stays near sigma0 (P&C04: "enlarge slightly").
      const double grow = std::min(std::max(0.0, gaps[q][2]) + 1e-6 * p.radius[q], 0.002 * p.radius[q]);
      if (p.radius[q] + grow < 1.2 * radii[q]) set_radius(w, q, p.radius[q] + grow);
    }
    if (static_cast<double>(floaters) <= def.floater_fraction * static_cast<double>(radii.size())) break;
    // The stress read here is that of the previous pass's growth after only stage_steps of
    // relaxation; the cap judges it once relaxed.
    if (mean_stress() > def.floater_stress_cap * def.sigma0) {
      relax(def.relax_steps);
      if (mean_stress() > def.floater_stress_cap * def.sigma0) break;
      continue;
    }
    relax(def.stage_steps);
  }
  relax(def.relax_steps);  // the floaters' growth adds a little stress; shrinking it away would free them again

  // A disk shot through a wall (two deep random overlaps of the first steps can push one out
  // faster than its wall contact holds it) is no part of the specimen: left in, it would set the
  // platens a metre away. It is dropped and counted; more than 1 % of the disks (and more than
  // three: a few large grain disks do leave the small packings) is a genesis gone wrong.
  const auto b = box();
  const auto& p = w.particles;
  const auto counts = contact_counts(w);
  for (std::uint32_t q = 0; q < p.size(); ++q) {
    if (p.x[q] <= b[3] || p.x[q] >= b[1] || p.y[q] <= b[0] || p.y[q] >= b[2]) {
      ++out.escaped;
      continue;
    }
    out.x.push_back(p.x[q]), out.y.push_back(p.y[q]), out.r.push_back(p.radius[q]);
    if (counts[q] < 3) ++out.floaters;
  }
  if (out.escaped > 3 && static_cast<double>(out.escaped) > 0.01 * static_cast<double>(p.size()))
    throw NumericalFailure(fmt::format("genesis (seed {}): {} of {} disks left the box through its walls", def.seed,
                                       out.escaped, p.size()));
  if (progress)
    progress(fmt::format("mean stress {:.3g} Pa after floater elimination, {} floaters left{}", mean_stress(), out.floaters,
                         out.escaped ? fmt::format(", {} disk(s) that left the box dropped", out.escaped) : std::string()));
  out.x0 = b[3], out.x1 = b[1], out.y0 = b[0], out.y1 = b[2];
  out.sigma_yy = w.walls.fy[2] / (b[1] - b[3]);  // the top wall is pushed up
  out.sigma_xx = w.walls.fx[1] / (b[2] - b[0]);  // the right wall is pushed right
  out.sigma_mean = mean_stress();
  out.steps = w.step;
  return out;
}

}  // namespace gbmlab::dem
