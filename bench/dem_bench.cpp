// DEM throughput: particle-steps per second of a bonded 2D disk packing under platen loading,
// for several thread counts, on the same specimens the peers (ESyS-Particle, YADE) run
// (shared/peers: LSMGeometry files from pack2d.py, in mm).
//
//   gbmlab_dem_bench s10k.geo [--steps 2000] [--threads 1,2] [--model gbm|pb]
//   gbmlab_dem_bench s10k.geo --to-peak [--strain-per-step 2e-8] [--strength-factor F] [--threads 2]
//
// Bond tag 0 (inside a grain) becomes a parallel bond, tag 1 (grain boundary) a smooth joint with
// the inherited stiffness (Bahrani et al. Tables 1-2, intact marble) - the grain-based model's own
// mix; --model pb bonds everything with parallel bonds. One CSV line per thread count on stdout:
// geo,model,order,E_GPa,particles,contacts,threads,steps,wall_s,particle_steps_per_s,ms_per_step,dt_s,
// simulated_s_per_wall_s
//
// --to-peak: a UCS test to past its peak at the loading of ESyS-Particle's fulltest.sh (platens
// closing by strain_per_step of the height per step, reached over a 500-step ramp; the axial
// force read every 1000 steps; the run ends below 0.7 of the peak): one CSV line with the steps
// and wall seconds to the peak and to the end, the peak stress (mean platen force / width) and
// strain. The bond strengths are the Table 1-2 ones times --strength-factor.
#include <array>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <omp.h>

#include "common/error.hpp"
#include "dem/engine/broad_phase.hpp"
#include "dem/engine/step.hpp"
#include "dem/engine/world.hpp"

using namespace gbmlab;
using namespace gbmlab::dem;

namespace {

struct Geo {
  double W = 0, H = 0;  // [m]
  std::vector<double> x, y, r;
  std::vector<std::array<int, 3>> bonds;  // a, b, tag
};

Geo read_geo(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw_input_error(path, 0, "", "cannot open");
  Geo g;
  std::string line;
  std::size_t line_no = 0;
  auto next = [&] {
    if (!std::getline(in, line)) throw_input_error(path, line_no, "", "unexpected end of file");
    ++line_no;
    return std::istringstream(line);
  };
  while (std::getline(in, line)) {
    ++line_no;
    std::istringstream s(line);
    std::string key;
    s >> key;
    if (key == "BoundingBox") {
      double x0, y0, z0, x1, y1, z1;
      s >> x0 >> y0 >> z0 >> x1 >> y1 >> z1;
      g.W = (x1 - x0) * 1e-3, g.H = (y1 - y0) * 1e-3;
    } else if (key == "BeginParticles") {
      next();  // "Simple"
      std::size_t n = 0;
      next() >> n;
      for (std::size_t k = 0; k < n; ++k) {
        double x, y, z, r;
        if (!(next() >> x >> y >> z >> r)) throw_input_error(path, line_no, "particle", "malformed");
        g.x.push_back(x * 1e-3), g.y.push_back(y * 1e-3), g.r.push_back(r * 1e-3);
      }
    } else if (key == "BeginConnect") {
      std::size_t n = 0;
      next() >> n;
      for (std::size_t k = 0; k < n; ++k) {
        std::array<int, 3> b{};
        if (!(next() >> b[0] >> b[1] >> b[2])) throw_input_error(path, line_no, "bond", "malformed");
        g.bonds.push_back(b);
      }
    }
  }
  if (g.x.empty()) throw_input_error(path, 0, "", "no particles");
  return g;
}

// Particles in Z order (the engine's recommended build order), bond indices remapped.
Geo spatially_sorted(const Geo& in) {
  double rmax = 0;
  for (double r : in.r) rmax = std::max(rmax, r);
  const auto order = spatial_order(in.x, in.y, 2 * rmax);
  std::vector<int> new_id(order.size());
  Geo g = in;
  for (std::size_t k = 0; k < order.size(); ++k) {
    new_id[order[k]] = static_cast<int>(k);
    g.x[k] = in.x[order[k]], g.y[k] = in.y[order[k]], g.r[k] = in.r[order[k]];
  }
  for (auto& b : g.bonds) b[0] = new_id[b[0]], b[1] = new_id[b[1]];
  return g;
}

World build(const Geo& g, bool gbm, double E, double strength_factor) {
  World w;
  LinearDef lin;  // Bahrani et al. Table 1
  lin.E_c = E, lin.kratio = 2.5, lin.mu = 0.5, lin.incremental = true;
  BondDef pb;
  pb.E_bar = E, pb.kratio = 2.5, pb.sigma_c = 150e6 * strength_factor, pb.cohesion = 300e6 * strength_factor, pb.phi_deg = 40;
  w.def.new_contacts = lin;
  w.def.new_contacts.incremental = false;
  for (std::size_t k = 0; k < g.x.size(); ++k) add_particle(w, g.x[k], g.y[k], g.r[k], 2700);
  for (const auto& [a, b, tag] : g.bonds) {
    const auto i = static_cast<std::uint32_t>(a), j = static_cast<std::uint32_t>(b);
    if (!gbm || tag == 0) {
      add_contact<ParallelBond>(w, i, j, {lin, pb});
      continue;
    }
    // Grain boundary (Table 2, intact): 0.6 x inherited stiffness; plane normal along the
    // centre line (the .geo file carries no grain polygons).
    JointDef jd;
    jd.nx = g.x[b] - g.x[a], jd.ny = g.y[b] - g.y[a];
    std::tie(jd.kn, jd.ks) = inherited_joint_stiffness({0.6, lin.E_c, lin.kratio, pb.E_bar, pb.kratio}, 1.0, g.r[a], g.r[b], 1.0);
    jd.sigma_b = 5e6 * strength_factor, jd.cohesion = 50e6 * strength_factor, jd.phi_b_deg = 35;
    add_contact<SmoothJoint>(w, i, j, jd);
  }
  // Frictionless platens closing at 0.05 m/s each, as the peers' drivers.
  const double kn_wall = linear_kn_wall(lin.E_c, 1.0);
  add_wall(w, -g.W, 0, 2 * g.W, 0, 0, 0.05, kn_wall, 0, 0);
  add_wall(w, 2 * g.W, g.H, -g.W, g.H, 0, -0.05, kn_wall, 0, 0);
  return w;
}

struct PeakRun {
  std::int64_t steps = 0, peak_step = 0;
  double wall_s = 0, wall_to_peak_s = 0;  // [s]
  double peak_stress = 0, peak_strain = 0;  // [Pa] mean platen force / width (unit thickness), [-]
};

PeakRun run_to_peak(World& w, const Geo& g, double strain_per_step, std::int64_t max_steps) {
  constexpr std::int64_t ramp = 500, read_every = 1000;
  constexpr double stop_fraction = 0.7;
  const double v = strain_per_step * g.H / (2 * w.dt);  // each platen [m/s]
  PeakRun out;
  const auto start = std::chrono::steady_clock::now();
  auto wall_now = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  for (std::int64_t n = 1; n <= max_steps; ++n) {
    const double f = std::min(1.0, static_cast<double>(n) / ramp);
    set_wall_velocity(w, 0, 0, f * v);
    set_wall_velocity(w, 1, 0, -f * v);
    step(w);
    out.steps = n;
    if (n % read_every) continue;
    const double stress = 0.5 * (std::abs(w.walls.fy[0]) + std::abs(w.walls.fy[1])) / g.W;
    if (stress > out.peak_stress) {
      out.peak_stress = stress, out.peak_step = n, out.wall_to_peak_s = wall_now();
      out.peak_strain = (w.walls.y0[0] + g.H - w.walls.y0[1]) / g.H;  // the platens start at 0 and H
    } else if (stress < stop_fraction * out.peak_stress) {
      break;
    }
  }
  out.wall_s = wall_now();
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gbmlab DEM throughput benchmark"};
  std::string geo_path, model = "gbm";
  bool file_order = false;
  double E_GPa = 60;
  std::int64_t steps = 2000, warmup = 100;
  std::vector<int> threads{1, 2};
  app.add_option("GEO", geo_path, "LSMGeometry file (mm) from shared/peers/esys/pack2d.py")->required();
  app.add_option("--steps", steps, "timed steps")->capture_default_str();
  app.add_option("--warmup", warmup, "untimed steps first")->capture_default_str();
  app.add_option("--threads", threads, "thread counts (--to-peak: the first)")->delimiter(',');
  app.add_option("--E-GPa", E_GPa, "contact and bond modulus E_c = E_bar (the peers' runs use 20)")->capture_default_str();
  app.add_flag("--file-order", file_order, "keep the file's particle order (default: Z order)");
  app.add_option("--model", model, "gbm (parallel bonds + smooth joints) or pb (parallel bonds only)")->capture_default_str();
  bool to_peak = false;
  double strain_per_step = 2e-8, strength_factor = 1;
  std::int64_t max_steps = 2000000;
  app.add_flag("--to-peak", to_peak, "a UCS test to past its peak at the peers' fulltest.sh loading");
  app.add_option("--strain-per-step", strain_per_step, "--to-peak: platen closing per step / height")->capture_default_str();
  app.add_option("--strength-factor", strength_factor, "bond and joint strengths x this")->capture_default_str();
  app.add_option("--max-steps", max_steps, "--to-peak: at most this many steps")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const auto geo = file_order ? read_geo(geo_path) : spatially_sorted(read_geo(geo_path));
    if (to_peak) {
      if (!(strain_per_step > 0 && strain_per_step < 1e-3))
        throw_input_error("", 0, "--strain-per-step", "must lie in (0, 1e-3), got {}", strain_per_step);
      omp_set_num_threads(threads.front());
      auto w = build(geo, model == "gbm", E_GPa * 1e9, strength_factor);
      prepare(w);
      const auto r = run_to_peak(w, geo, strain_per_step, max_steps);
      fmt::print("geo,model,E_GPa,strength_factor,particles,threads,strain_per_step,dt_s,steps_to_peak,wall_to_peak_s,"
                 "steps,wall_s,peak_stress_MPa,peak_strain\n");
      fmt::print("{},{},{},{},{},{},{:g},{:.4g},{},{:.1f},{},{:.1f},{:.4g},{:.4g}\n", geo_path, model, E_GPa,
                 strength_factor, w.particles.size(), threads.front(), strain_per_step, w.dt, r.peak_step,
                 r.wall_to_peak_s, r.steps, r.wall_s, r.peak_stress * 1e-6, r.peak_strain);
      return 0;
    }
    fmt::print("geo,model,order,E_GPa,particles,contacts,threads,steps,wall_s,particle_steps_per_s,ms_per_step,dt_s,"
               "simulated_s_per_wall_s\n");
    for (int t : threads) {
      omp_set_num_threads(t);
      auto w = build(geo, model == "gbm", E_GPa * 1e9, strength_factor);
      prepare(w);
      run(w, warmup);
      const auto start = std::chrono::steady_clock::now();
      run(w, steps);
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double n = static_cast<double>(w.particles.size());
      fmt::print("{},{},{},{},{},{},{},{},{:.3f},{:.4g},{:.4g},{:.4g},{:.4g}\n", geo_path, model,
                 file_order ? "file" : "z", E_GPa, w.particles.size(), w.contacts.size(), t, steps, secs,
                 n * static_cast<double>(steps) / secs, 1e3 * secs / static_cast<double>(steps), w.dt,
                 w.dt * static_cast<double>(steps) / secs);
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "gbmlab_dem_bench: error: {}\n", e.what());
    return 1;
  }
  return 0;
}
