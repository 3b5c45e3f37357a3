// gbmlab dem specimen | dem test | dem suite
#include <atomic>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <numeric>
#include <optional>

#include <fmt/format.h>
#include <omp.h>

#include "app/command.hpp"
#include "app/options.hpp"
#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/output_files.hpp"
#include "common/units.hpp"
#include "dem/lab/lab_output.hpp"
#include "dem/engine/step.hpp"
#include "reports/dem_table3.hpp"
#include "reports/gnuplot.hpp"
#include "reports/json.hpp"

namespace gbmlab::app {
namespace {

namespace fs = std::filesystem;
using namespace gbmlab::dem;

struct SpecimenOptions {
  std::string material, size_mm, specimen_dir, out;
  std::vector<std::string> set;  // material overrides TABLE.KEY=VALUE
  std::uint64_t seed = 1;
  std::optional<int> threads;
  bool force = false, no_plot = false, as_json = false;
};

std::pair<double, double> parse_size(const std::string& text, const MaterialDef& m) {
  if (text.empty()) return {m.width, m.height};
  const auto x = text.find('x');
  const auto w = x == std::string::npos ? std::nullopt : parse_finite(text.substr(0, x));
  const auto h = x == std::string::npos ? std::nullopt : parse_finite(text.substr(x + 1));
  if (!w || !h || !(*w > 0) || !(*h > 0))
    throw_input_error("", 0, "--size-mm", "expected WIDTHxHEIGHT in mm, e.g. 20x50; got '{}'", text);
  return {*w * 1e-3, *h * 1e-3};
}

void say(const std::string& s) { fmt::print(stderr, "gbmlab dem: {}\n", s); }

// The specimen of a run: loaded from a folder, or made from the material.
Specimen specimen_for(const SpecimenOptions& o, const MaterialDef& m) {
  if (!o.specimen_dir.empty()) return load_specimen(o.specimen_dir);
  SpecimenDef def;
  std::tie(def.width, def.height) = parse_size(o.size_mm, m);
  def.seed = o.seed;
  say(fmt::format("making a {:g} x {:g} mm specimen, seed {}", def.width * 1e3, def.height * 1e3, def.seed));
  return make_specimen(m, def, say);
}

void add_specimen_files(OutputSet& out, const Specimen& s, const MaterialDef& m, bool with_plot) {
  for (auto& [name, body] : specimen_files(s)) out.add(name, body);
  const auto w = build_world(s, m);
  out.add("grains.dat", grains_gnuplot_data(s));
  out.add("particles.dat", particles_gnuplot_data(w));
  out.add("specimen.gp", specimen_picture_script(s));
  out.add("specimen.vtk", particles_vtk(w, s.grain));
  out.add("summary.json", specimen_summary(s).dump(2) + "\n");
  if (with_plot) out.reserve("specimen.png");
}

void run_specimen(const SpecimenOptions& o) {
  apply_threads(o.threads);
  const auto m = load_material(o.material, o.set);
  const bool with_plot = !o.no_plot;
  if (with_plot && !reports::gnuplot_available()) throw_input_error("", 0, "gnuplot", "not found; install it or pass --no-plot");
  OutputSet pre(o.out, o.force);
  for (const char* f : {"specimen.json", "particles.csv", "bonds.csv", "summary.json"}) pre.reserve(f);
  pre.check_writable();
  const auto s = specimen_for(o, m);
  OutputSet out(o.out, o.force);
  add_specimen_files(out, s, m, with_plot);
  out.commit();
  if (with_plot) reports::run_gnuplot(out.dir(), "specimen.gp", {"specimen.png"});
  const auto summary = specimen_summary(s);
  print(o.as_json ? summary.dump(2)
                  : fmt::format("specimen {:g} x {:g} mm, seed {}: {} particles in {} grains, {} parallel bonds, {} smooth "
                                "joints, coordination {:.3g}, porosity {:.3g}, {} floaters",
                                s.def.width * 1e3, s.def.height * 1e3, s.def.seed, summary["particles"].get<std::size_t>(),
                                summary["grains"].get<std::size_t>(), summary["parallel_bonds"].get<std::size_t>(),
                                summary["smooth_joints"].get<std::size_t>(), summary["coordination"].get<double>(),
                                s.porosity, s.floaters));
  say(fmt::format("specimen written to {}/", o.out));
}

struct TestOptions {
  SpecimenOptions specimen;
  std::string test = "ucs";
  double sigma3_MPa = 0, platen_velocity = 0.025, strain_limit = 0.02;
  std::optional<double> stop_fraction;
};

LabDef lab_def(const TestOptions& o) {
  LabDef d;
  if (o.test == "tension") d.test = LabTest::tension;
  else if (o.test == "ucs") d.test = LabTest::ucs;
  else if (o.test == "biaxial") d.test = LabTest::biaxial;
  else throw_input_error("", 0, "--test", "unknown test '{}' (tension, ucs or biaxial)", o.test);
  if (d.test == LabTest::biaxial) require_positive(o.sigma3_MPa, "--sigma3-MPa");
  else if (o.sigma3_MPa != 0) throw_input_error("", 0, "--sigma3-MPa", "only a biaxial test takes a confinement");
  d.sigma3 = from_MPa(o.sigma3_MPa);
  require_positive(o.platen_velocity, "--platen-velocity-m-s");
  d.platen_velocity = o.platen_velocity;
  d.strain_limit = o.strain_limit;
  d.stop_fraction = o.stop_fraction;
  return d;
}

std::vector<std::string> test_files(bool with_plot) {
  std::vector<std::string> f{"stress_strain.csv", "summary.json", "cracks.csv", "cracks.vtk", "particles_final.vtk",
                             "grains.dat", "cracks.dat", "cracks.gp"};
  if (with_plot) f.push_back("cracks.png");
  return f;
}

// One test into dir; returns its summary.
nlohmann::json run_one(const Specimen& s, const MaterialDef& m, const LabDef& def, const fs::path& dir, bool force,
                       bool with_plot) {
  auto w = build_world(s, m);
  const auto c = counts(s);
  InterruptScope interrupt;
  LabResult r;
  try {
    r = run_lab_test(
        w, def,
        [](const LabProgress& p) {
          say(fmt::format("{} step {}: axial strain {:.4g}, stress {:.4g} MPa, peak {:.4g} MPa, {:.0f} s, <= {:.0f} s left",
                          p.stage, p.step, p.axial_strain, to_MPa(p.axial_stress), to_MPa(p.peak_stress), p.wall_seconds,
                          p.eta_seconds));
        },
        interrupt.flag());
  } catch (const SimulationError& e) {
    throw NumericalFailure(fmt::format("{} test: {}", lab_test_name(def.test), e.what()));
  }
  const auto summary = lab_summary(r, c, m.file);
  OutputSet out(dir, force);
  out.add("stress_strain.csv", stress_strain_csv(r));
  out.add("cracks.csv", cracks_csv(r));
  out.add("cracks.vtk", cracks_vtk(r));
  out.add("particles_final.vtk", particles_vtk(w, s.grain));
  out.add("grains.dat", grains_gnuplot_data(s));
  out.add("cracks.dat", cracks_gnuplot_data(r, 2 * std::accumulate(s.r.begin(), s.r.end(), 0.0) / static_cast<double>(s.r.size())));
  out.add("cracks.gp", crack_picture_script(r, s));
  out.add("summary.json", summary.dump(2) + "\n");  // last: its presence marks a finished run
  if (with_plot) out.reserve("cracks.png");
  out.commit();
  if (with_plot) reports::run_gnuplot(dir, "cracks.gp", {"cracks.png"});
  if (r.interrupted) throw Interrupted(fmt::format("interrupted; {} holds the test up to the interruption", dir.string()));
  return summary;
}

// A test's summary for a reader: what was run and what it measured.
std::string test_text(const nlohmann::json& j) {
  const std::string test = j.at("test");
  const auto& cracks = j.at("cracks");
  return fmt::format("{} test{}: peak {:.4g} MPa ({}) at axial strain {:.4g}; E {:.4g} GPa, nu {:.3g}; crack "
                     "initiation {:.4g} MPa; {} cracks ({} inter-grain tensile, {} inter-grain shear, {} intra-grain "
                     "tensile, {} intra-grain shear); {} steps, {:.1f} s; stop: {}",
                     test, test == "biaxial" ? fmt::format(" at sigma3 = {:g} MPa", j.at("sigma3_MPa").get<double>()) : "",
                     j.at("peak_strength_MPa").get<double>(), j.at("peak_meaning").get<std::string>(),
                     j.at("peak_axial_strain").get<double>(), j.at("E_GPa").get<double>(), j.at("nu").get<double>(),
                     j.at("crack_initiation_MPa").get<double>(), cracks.at("total").get<std::size_t>(),
                     cracks.at("inter_tensile").get<std::size_t>(), cracks.at("inter_shear").get<std::size_t>(),
                     cracks.at("intra_tensile").get<std::size_t>(), cracks.at("intra_shear").get<std::size_t>(),
                     j.at("steps").get<std::int64_t>(), j.at("wall_time_s").get<double>(), j.at("stop_reason").get<std::string>());
}

void run_test(const TestOptions& o) {
  apply_threads(o.specimen.threads);
  const auto m = load_material(o.specimen.material, o.specimen.set);
  const auto def = lab_def(o);
  const bool with_plot = !o.specimen.no_plot;
  if (with_plot && !reports::gnuplot_available()) throw_input_error("", 0, "gnuplot", "not found; install it or pass --no-plot");
  OutputSet pre(o.specimen.out, o.specimen.force);
  for (const auto& f : test_files(with_plot)) pre.reserve(f);
  pre.check_writable();
  const auto s = specimen_for(o.specimen, m);
  const auto summary = run_one(s, m, def, o.specimen.out, o.specimen.force, with_plot);
  print(o.specimen.as_json ? summary.dump(2) : test_text(summary));
  say(fmt::format("test written to {}/", o.specimen.out));
}

struct SuiteOptions {
  SpecimenOptions specimen;
  std::vector<double> sigma3_MPa{0, 3.5, 10, 20, 35};
  bool tension = false;
  unsigned seeds = 1;
  double platen_velocity = 0.025;
};

void run_suite(const SuiteOptions& o) {
  apply_threads(o.specimen.threads);
  const auto m = load_material(o.specimen.material, o.specimen.set);
  if (o.seeds < 1) throw_input_error("", 0, "--seeds", "must be at least 1");
  for (double s3 : o.sigma3_MPa)
    if (!(s3 >= 0) || !std::isfinite(s3)) throw_input_error("", 0, "--sigma3-MPa", "confinements must be >= 0, got {}", s3);
  const bool with_plot = !o.specimen.no_plot && reports::gnuplot_available();
  const fs::path root = o.specimen.out;
  OutputSet table(root, o.specimen.force);
  table.reserve("triaxial.csv");
  table.check_writable();

  struct Key {
    std::string test;
    double sigma3;
    bool operator<(const Key& k) const { return std::tie(test, sigma3) < std::tie(k.test, k.sigma3); }
  };
  std::map<Key, std::vector<std::pair<double, double>>> results;  // (sigma1 or -sigma_t, E_GPa)
  for (unsigned seed = 1; seed <= o.seeds; ++seed) {
    const fs::path seed_dir = root / fmt::format("seed{}", seed);
    // Finished runs are kept: a rerun continues where an interrupted suite stopped.
    std::optional<Specimen> specimen;
    if (fs::exists(seed_dir / "specimen" / "specimen.json")) specimen = load_specimen(seed_dir / "specimen");
    std::vector<LabDef> defs;
    if (o.tension) defs.push_back(lab_def({o.specimen, "tension", 0, o.platen_velocity}));
    for (double s3 : o.sigma3_MPa) defs.push_back(lab_def({o.specimen, s3 > 0 ? "biaxial" : "ucs", s3, o.platen_velocity}));
    for (const auto& def : defs) {
      const auto name = def.test == LabTest::biaxial ? fmt::format("biaxial_{:g}MPa", to_MPa(def.sigma3)) : lab_test_name(def.test);
      const fs::path dir = seed_dir / name;
      nlohmann::json summary;
      if (fs::exists(dir / "summary.json")) {
        summary = load_lab_summary(dir / "summary.json");
        // A kept run must be the run this suite would make, or the table would mix materials or rates.
        const auto kept = (dir / "summary.json").string();
        if (summary.value("material", std::string()) != m.file)
          throw_input_error(kept, 0, "material", "kept run used '{}', this suite '{}'; use another --out",
                            summary.value("material", std::string()), m.file);
        if (summary.value("platen_velocity_m_s", 0.0) != o.platen_velocity)
          throw_input_error(kept, 0, "platen_velocity_m_s", "kept run used {} m/s, this suite {} m/s; use another --out",
                            summary.value("platen_velocity_m_s", 0.0), o.platen_velocity);
        say(fmt::format("seed {} {}: kept from an earlier run", seed, name));
      } else {
        if (!specimen) {
          SpecimenOptions so = o.specimen;
          so.seed = seed;
          specimen = specimen_for(so, m);
          OutputSet files(seed_dir / "specimen", true);
          add_specimen_files(files, *specimen, m, false);
          files.commit();
        }
        say(fmt::format("seed {} {}", seed, name));
        summary = run_one(*specimen, m, def, dir, true, with_plot);
      }
      const std::string test = summary.at("test");
      const double s3 = test == "tension" ? 0.0 : summary.at("sigma3_MPa").get<double>();
      const double value = test == "tension" ? summary.at("sigma3_MPa").get<double>() : summary.at("sigma1_MPa").get<double>();
      results[{test == "biaxial" ? "triaxial" : test, s3}].emplace_back(value, summary.at("E_GPa").get<double>());
    }
  }
  std::string csv = fmt::format(
      "# Simulated by gbmlab dem suite: material {}, {} seed(s), specimen {}, platen velocity {} m/s.\n"
      "# 2D biaxial tests stand for triaxial ones (sigma2 absent). Mean over seeds; sigma1_sd_MPa is the spread\n"
      "# (sample standard deviation; of sigma3 = -sigma_t for tension), empty with one seed.\n",
      m.file, o.seeds, o.specimen.size_mm.empty() ? fmt::format("{:g}x{:g} mm", m.width * 1e3, m.height * 1e3) : o.specimen.size_mm + " mm",
      o.platen_velocity);
  csv += csv_line({"test", "sigma3_MPa", "sigma1_MPa", "E_GPa", "basis", "sigma1_sd_MPa", "n_seeds"});
  for (const auto& [key, values] : results) {
    std::vector<double> strength, E;
    for (const auto& [v, e] : values) strength.push_back(v), E.push_back(e);
    const auto s = reports::seed_stats(strength);
    const auto sd = s.n > 1 ? csv_number(s.sd) : std::string();
    const bool tension = key.test == "tension";
    csv += csv_line({key.test, csv_number(tension ? s.mean : key.sigma3), csv_number(tension ? 0.0 : s.mean),
                     tension ? std::string() : csv_number(reports::seed_stats(E).mean), "simulated", sd,
                     std::to_string(s.n)});
  }
  table.add("triaxial.csv", csv);
  table.commit();
  if (o.specimen.as_json) {
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& [key, values] : results) {
      std::vector<double> strength;
      for (const auto& v : values) strength.push_back(v.first);
      const auto st = reports::seed_stats(strength);
      rows.push_back({{"test", key.test}, {"sigma3_MPa", key.test == "tension" ? st.mean : key.sigma3},
                      {"sigma1_MPa", key.test == "tension" ? 0.0 : st.mean}, {"sigma1_sd_MPa", reports::number_or_null(st.n > 1 ? st.sd : fitting::kNaN)},
                      {"n_seeds", st.n}});
    }
    print(nlohmann::json{{"triaxial_csv", (root / "triaxial.csv").string()}, {"material", m.file}, {"rows", rows}}.dump(2));
  } else {
    print(csv);
  }
  say(fmt::format("suite written to {}/triaxial.csv", root.string()));
}

void add_specimen_options(CLI::App* c, SpecimenOptions& o, bool with_out_required) {
  c->add_option("--material", o.material, "material TOML (data/dem/marble_intact.toml, ...)")->required()->check(CLI::ExistingFile);
  c->add_option("--set", o.set, "override a material key, TABLE.KEY=VALUE in TOML (repeatable), e.g. --set 'grains.split=\"area\"'");
  c->add_option("--size-mm", o.size_mm, "specimen WIDTHxHEIGHT in mm (default: the material's, 20x50)");
  c->add_option("--seed", o.seed, "genesis seed")->capture_default_str();
  add_threads_option(c, o.threads);
  auto* out = c->add_option("--out", o.out, "output folder");
  if (with_out_required) out->required();
  c->add_flag("--force", o.force, "overwrite existing outputs");
  c->add_flag("--no-plot", o.no_plot, "no gnuplot pictures");
  c->add_flag("--json", o.as_json, "print the result as JSON");
}

}  // namespace

void add_dem_lab_commands(CLI::App& dem) {
  auto sp = std::make_shared<SpecimenOptions>();
  auto* s = dem.add_subcommand("specimen", "Make a grain-based specimen (genesis, grains, bonds) and its picture");
  add_specimen_options(s, *sp, true);
  s->footer("Example: gbmlab dem specimen --material data/dem/marble_intact.toml --size-mm 10x25 --seed 1 --out /tmp/spec");
  s->callback([sp] { run_specimen(*sp); });

  auto to = std::make_shared<TestOptions>();
  auto* t = dem.add_subcommand("test", "Run a virtual tension, UCS or biaxial test");
  add_specimen_options(t, to->specimen, true);
  t->add_option("--test", to->test, "tension | ucs | biaxial")->check(CLI::IsMember({"tension", "ucs", "biaxial"}))->capture_default_str();
  t->add_option("--sigma3-MPa", to->sigma3_MPa, "confinement of a biaxial test [MPa]");
  t->add_option("--specimen", to->specimen.specimen_dir, "a folder written by 'dem specimen' (default: make one)");
  add_renamed_option(t, "--platen-velocity-m-s", "--platen-velocity", to->platen_velocity, "each platen or grip [m/s]")->capture_default_str();
  t->add_option("--strain-limit", to->strain_limit, "end the test at this axial strain")->capture_default_str();
  t->add_option("--stop-fraction", to->stop_fraction, "post-peak stop (default 0.5 tension, 0.8 UCS, 0.9 biaxial)");
  t->footer("Example: gbmlab dem test --material data/dem/marble_intact.toml --test biaxial --sigma3-MPa 10 "
            "--size-mm 10x25 --out /tmp/biax10");
  t->callback([to] { run_test(*to); });

  auto su = std::make_shared<SuiteOptions>();
  auto* u = dem.add_subcommand("suite", "A set of tests over confinements and seeds -> triaxial.csv (lab format)");
  add_specimen_options(u, su->specimen, true);
  u->add_option("--sigma3-MPa", su->sigma3_MPa, "confinements; 0 is a UCS test")->delimiter(',')->capture_default_str();
  u->add_flag("--tension", su->tension, "add a direct tension test");
  u->add_option("--seeds", su->seeds, "specimens (seeds 1..N)")->capture_default_str();
  add_renamed_option(u, "--platen-velocity-m-s", "--platen-velocity", su->platen_velocity, "each platen or grip [m/s]")->capture_default_str();
  u->footer("Finished tests are kept: rerunning an interrupted suite continues where it stopped.\n"
            "Example: gbmlab dem suite --material data/dem/marble_granulated.toml --sigma3-MPa 0,5,10 --tension "
            "--size-mm 10x25 --out /tmp/suite && gbmlab hb fit /tmp/suite/triaxial.csv");
  u->callback([su] { run_suite(*su); });
}

}  // namespace gbmlab::app
