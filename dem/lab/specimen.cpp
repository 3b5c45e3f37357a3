#include "dem/lab/specimen.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/files.hpp"
#include "common/json_text.hpp"
#include "dem/engine/broad_phase.hpp"
#include "dem/engine/step.hpp"

namespace gbmlab::dem {

SpecimenEstimate estimate_specimen(const MaterialDef& m, const SpecimenDef& def) {
  const double r0 = m.R_min, r1 = m.R_max();
  const double mean_r2 = (r0 * r0 + r0 * r1 + r1 * r1) / 3;  // radii uniform in [R_min, R_max]
  SpecimenEstimate e;
  e.particles = (1 - def.porosity) * def.width * def.height / (std::numbers::pi * mean_r2);
  e.bytes = 2048 * e.particles;
  return e;
}

Specimen make_specimen(const MaterialDef& m, const SpecimenDef& def,
                       const std::function<void(const std::string&)>& progress) {
  require_positive(def.width, "width_m");
  require_positive(def.height, "height_m");
  const auto cost = estimate_specimen(m, def);
  if (const auto free = available_memory_bytes(); free && cost.bytes > 0.5 * static_cast<double>(*free))
    throw_input_error("", 0, "--size-mm",
                      "a {:g} x {:g} mm specimen of {} needs about {:.3g} particles and {:.3g} GB; this machine has {:.3g} GB free",
                      def.width * 1e3, def.height * 1e3, m.file, cost.particles, cost.bytes / 1e9,
                      static_cast<double>(*free) / 1e9);
  if (cost.particles > 2e5 && progress)
    progress(fmt::format("warning: about {:.3g} particles ({:.2g} GB): genesis and every test will take long "
                         "(the paper's 20 x 50 mm specimen has 1e4)",
                         cost.particles, cost.bytes / 1e9));
  Specimen s;
  s.def = def;
  s.material_file = m.file;
  PackingDef pack;
  pack.width = def.width, pack.height = def.height, pack.porosity = def.porosity, pack.sigma0 = def.sigma0;
  pack.E_c = m.genesis_E_c, pack.kratio = m.contact.kratio, pack.convention = m.convention, pack.density = m.density;
  pack.stop = def.stop;

  // Grain disks, then their Laguerre cells.
  std::vector<double> grain_radii, fractions = m.grain_fractions;
  for (double d : m.grain_diameters) grain_radii.push_back(0.5 * d);
  if (!m.split_by_number) {  // area fractions -> number fractions: n_k ~ f_k / R_k^2
    double sum = 0;
    for (std::size_t k = 0; k < fractions.size(); ++k) sum += fractions[k] /= grain_radii[k] * grain_radii[k];
    for (double& f : fractions) f /= sum;
  }
  pack.seed = def.seed * 2 + 1;
  const auto grain_pack = pack_disks(pack, discrete_radius(grain_radii, fractions), progress);
  s.grains = laguerre_grains(grain_pack.x, grain_pack.y, grain_pack.r, 0, 0, def.width, def.height);
  if (progress) progress(fmt::format("{} grains", s.grains.size()));

  // Base particles, Z-ordered.
  pack.seed = def.seed * 2;
  const auto base = pack_disks(pack, uniform_radius(m.R_min, m.R_max()), progress);
  const auto order = spatial_order(base.x, base.y, 2 * m.R_max());
  double area = 0;
  for (auto k : order) {
    s.x.push_back(base.x[k]), s.y.push_back(base.y[k]), s.r.push_back(base.r[k]);
    area += std::numbers::pi * base.r[k] * base.r[k];
  }
  s.porosity = 1 - area / ((base.x1 - base.x0) * (base.y1 - base.y0));
  s.floaters = base.floaters;
  s.escaped = grain_pack.escaped + base.escaped;
  s.genesis_steps = grain_pack.steps + base.steps;
  s.grain = assign_to_grains(s.grains, s.x, s.y);

  // Bonds at touching (or nearly touching) pairs; across a boundary, a smooth joint.
  const double tol = def.bond_gap * m.R_min;
  for (const auto key : candidate_pairs(s.x, s.y, s.r, tol)) {
    const auto i = key_i(key), j = key_j(key);
    const double gap = std::hypot(s.x[j] - s.x[i], s.y[j] - s.y[i]) - s.r[i] - s.r[j];
    if (gap > tol) continue;
    BondedPair b{i, j, s.grain[i] != s.grain[j]};
    if (b.boundary) std::tie(b.nx, b.ny) = boundary_normal(s.grains, s.grain[i], s.grain[j]);
    s.bonds.push_back(b);
  }
  if (progress) progress(fmt::format("{} particles, {} bonds", s.x.size(), s.bonds.size()));
  return s;
}

namespace {
// A number in [0, 1) fixed by the specimen's seed and the pair: the same bonds are damaged or
// weakened at every parameter value (common random numbers), different ones on another seed.
double pair_draw(std::uint64_t seed, std::uint32_t i, std::uint32_t j, std::uint64_t stream) {
  std::uint64_t state = seed * 0x9e3779b97f4a7c15ull ^ ((std::uint64_t{i} << 32) | j) ^ (stream << 60);
  return uniform01(state);
}
}  // namespace

World build_world(const Specimen& s, const MaterialDef& m) {
  World w;
  w.def.stiffness_convention = m.convention;
  w.def.new_contacts = m.contact;
  w.def.new_contacts.incremental = false;
  for (std::size_t k = 0; k < s.x.size(); ++k) add_particle(w, s.x[k], s.y[k], s.r[k], m.density);
  LinearDef lin = m.contact;
  lin.incremental = true;  // bonded pairs: the linear force starts from zero with the bond (spec 1.1)
  // Weibull factors of mean 1: F = (-ln u)^(1/k) / Gamma(1 + 1/k).
  const double weibull_mean = m.weibull_modulus > 0 ? std::tgamma(1 + 1 / m.weibull_modulus) : 1.0;
  for (const auto& b : s.bonds) {
    if (b.boundary) {
      auto joint = grain_boundary_joint(m, s.r[b.i], s.r[b.j], w.def.thickness, b.nx, b.ny);
      if (m.joint.damage_fraction > 0 && pair_draw(s.def.seed, b.i, b.j, 1) < m.joint.damage_fraction) {
        joint.bonded = false;
        joint.aperture = m.joint.aperture;
      }
      if (m.joint.roughness) {
        joint.mu.reset();  // the roughness sets the sliding
        add_contact<RoughJoint>(w, b.i, b.j, {joint, *m.joint.roughness});
      } else {
        add_contact<SmoothJoint>(w, b.i, b.j, joint);
      }
    } else {
      double g = 1;
      if (m.weibull_modulus > 0)
        g = std::pow(-std::log(1 - pair_draw(s.def.seed, b.i, b.j, 2)), 1 / m.weibull_modulus) / weibull_mean;
      add_contact<ParallelBond>(w, b.i, b.j, {lin, m.bond, std::max(g, 1e-6)});
    }
  }
  return w;
}

SpecimenCounts counts(const Specimen& s) {
  SpecimenCounts c;
  c.particles = s.x.size();
  c.grains = s.grains.size();
  for (const auto& b : s.bonds) (b.boundary ? c.smooth_joints : c.parallel_bonds)++;
  c.coordination = c.particles ? 2.0 * static_cast<double>(s.bonds.size()) / static_cast<double>(c.particles) : 0;
  return c;
}

std::vector<std::pair<std::string, std::string>> specimen_files(const Specimen& s) {
  const auto c = counts(s);
  nlohmann::json meta{{"material", s.material_file},
                      {"width_m", s.def.width},
                      {"height_m", s.def.height},
                      {"seed", s.def.seed},
                      {"bond_gap", s.def.bond_gap},
                      {"porosity_target", s.def.porosity},
                      {"sigma0_Pa", s.def.sigma0},
                      {"particles", c.particles},
                      {"grains", c.grains},
                      {"parallel_bonds", c.parallel_bonds},
                      {"smooth_joints", c.smooth_joints},
                      {"coordination", c.coordination},
                      {"porosity", s.porosity},
                      {"floaters", s.floaters},
                      {"escaped", s.escaped},
                      {"genesis_steps", s.genesis_steps}};
  std::string particles = csv_line({"id", "x_m", "y_m", "r_m", "grain"});
  for (std::size_t k = 0; k < s.x.size(); ++k)
    particles += csv_line({std::to_string(k), csv_number(s.x[k]), csv_number(s.y[k]), csv_number(s.r[k]), std::to_string(s.grain[k])});
  std::string bonds = csv_line({"i", "j", "type", "nx", "ny"});
  for (const auto& b : s.bonds)
    bonds += csv_line({std::to_string(b.i), std::to_string(b.j), b.boundary ? "boundary" : "intra", csv_number(b.nx), csv_number(b.ny)});
  std::string grains = csv_line({"grain", "x_m", "y_m", "r_m", "area_m2"});
  std::string polygons = csv_line({"grain", "vertex", "x_m", "y_m"});
  for (std::size_t g = 0; g < s.grains.size(); ++g) {
    grains += csv_line({std::to_string(g), csv_number(s.grains.cx[g]), csv_number(s.grains.cy[g]),
                        csv_number(s.grains.radius[g]), csv_number(s.grains.area(g))});
    for (std::size_t v = 0; v < s.grains.polygons[g].size(); ++v)
      polygons += csv_line({std::to_string(g), std::to_string(v), csv_number(s.grains.polygons[g][v].first),
                            csv_number(s.grains.polygons[g][v].second)});
  }
  return {{"specimen.json", gbmlab::json_text(meta) + "\n"}, {"particles.csv", particles}, {"bonds.csv", bonds},
          {"grains.csv", grains}, {"grain_polygons.csv", polygons}};
}

Specimen load_specimen(const std::filesystem::path& dir) {
  Specimen s;
  const auto meta_path = dir / "specimen.json";
  std::ifstream in(meta_path);
  if (!in) throw_input_error(meta_path.string(), 0, "", "cannot open (is this a specimen folder?)");
  nlohmann::json meta;
  try {
    in >> meta;
    s.material_file = meta.at("material").get<std::string>();
    s.def.width = meta.at("width_m").get<double>();
    s.def.height = meta.at("height_m").get<double>();
    s.def.seed = meta.at("seed").get<std::uint64_t>();
    s.def.bond_gap = meta.at("bond_gap").get<double>();
    s.porosity = meta.at("porosity").get<double>();
    s.floaters = meta.at("floaters").get<std::size_t>();
    s.escaped = meta.value("escaped", std::size_t{0});  // absent in specimens from before the count
    s.genesis_steps = meta.at("genesis_steps").get<std::int64_t>();
  } catch (const nlohmann::json::exception& e) {
    throw_input_error(meta_path.string(), 0, "", "malformed specimen metadata: {}", e.what());
  }
  if (!(s.def.width > 0) || !(s.def.height > 0) || !std::isfinite(s.def.width) || !std::isfinite(s.def.height))
    throw_input_error(meta_path.string(), 0, "width_m", "the specimen's size must be positive, got {} x {} m", s.def.width, s.def.height);
  // An index column: a whole number in [0, n).
  auto index = [](const CsvTable& t, const CsvRow& row, std::size_t col, double n, const char* of) {
    const double v = t.number(row, col);
    if (!(v >= 0 && v < n) || v != std::floor(v)) t.fail(row, col, fmt::format("must be a {} index in [0, {}), got {}", of, n, v));
    return static_cast<std::uint32_t>(v);
  };
  const auto grains = CsvTable::read(dir / "grains.csv");
  if (grains.rows().empty()) throw_input_error((dir / "grains.csv").string(), 0, "", "no grains");
  const auto n_grains = static_cast<double>(grains.rows().size());
  const auto particles = CsvTable::read(dir / "particles.csv");
  const auto cx = particles.column("x_m"), cy = particles.column("y_m"), cr = particles.column("r_m"),
             cg = particles.column("grain");
  for (const auto& row : particles.rows()) {
    s.x.push_back(particles.number(row, cx)), s.y.push_back(particles.number(row, cy));
    s.r.push_back(particles.number(row, cr));
    if (!(s.r.back() > 0)) particles.fail(row, cr, "a radius must be positive");
    s.grain.push_back(index(particles, row, cg, n_grains, "grain"));
  }
  if (s.x.empty()) throw_input_error((dir / "particles.csv").string(), 0, "", "no particles");
  std::vector<double> gx, gy, gr;
  for (const auto& row : grains.rows()) {
    gx.push_back(grains.number(row, grains.column("x_m"))), gy.push_back(grains.number(row, grains.column("y_m")));
    gr.push_back(grains.number(row, grains.column("r_m")));
  }
  s.grains = laguerre_grains(gx, gy, gr, 0, 0, s.def.width, s.def.height);
  const auto bonds = CsvTable::read(dir / "bonds.csv");
  const auto n = static_cast<double>(s.x.size());
  for (const auto& row : bonds.rows()) {
    BondedPair b;
    b.i = index(bonds, row, bonds.column("i"), n, "particle");
    b.j = index(bonds, row, bonds.column("j"), n, "particle");
    const auto& type = bonds.text(row, bonds.column("type"));
    if (type != "intra" && type != "boundary") bonds.fail(row, bonds.column("type"), "must be intra or boundary");
    b.boundary = type == "boundary";
    b.nx = bonds.number(row, bonds.column("nx")), b.ny = bonds.number(row, bonds.column("ny"));
    s.bonds.push_back(b);
  }
  return s;
}

}  // namespace gbmlab::dem
