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
#include "common/json_text.hpp"
#include "ensemble/runner.hpp"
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
  return text.empty() ? std::pair{m.width, m.height} : parse_size_mm(text, "--size-mm");
}

void say(const std::string& s) { fmt::print(stderr, "gbmlab dem: {}\n", s); }

// The specimen of a run: loaded from a folder, or made from the material.
Specimen specimen_for(const SpecimenOptions& o, const MaterialDef& m, const std::atomic<bool>* stop) {
  if (!o.specimen_dir.empty()) return load_specimen(o.specimen_dir);
  SpecimenDef def;
  std::tie(def.width, def.height) = parse_size(o.size_mm, m);
  def.seed = o.seed;
  def.stop = stop;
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
  out.add("summary.json", gbmlab::json_text(specimen_summary(s)) + "\n");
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
  InterruptScope interrupt;
  const auto s = specimen_for(o, m, interrupt.flag());
  OutputSet out(o.out, o.force);
  add_specimen_files(out, s, m, with_plot);
  out.commit();
  if (with_plot) reports::run_gnuplot(out.dir(), "specimen.gp", {"specimen.png"});
  const auto summary = specimen_summary(s);
  print(o.as_json ? gbmlab::json_text(summary)
                  : fmt::format("specimen {:g} x {:g} mm, seed {}: {} particles in {} grains, {} parallel bonds, {} smooth "
                                "joints, coordination {:.3g}, porosity {:.3g}, {} floaters",
                                s.def.width * 1e3, s.def.height * 1e3, s.def.seed, summary["particles"].get<std::size_t>(),
                                summary["grains"].get<std::size_t>(), summary["parallel_bonds"].get<std::size_t>(),
                                summary["smooth_joints"].get<std::size_t>(), summary["coordination"].get<double>(),
                                s.porosity, s.floaters));
  say(fmt::format("specimen written to {}/", o.out));
}

// How a test loads and when it stops: the same for one test and for every test of a suite.
struct LoadingOptions {
  std::string loading = "adaptive";
  double platen_velocity = 0.0125, fast_factor = 8, unbalanced_target = 5e-4, strain_limit = 0.02;
  std::optional<double> cracking_factor;  // none: no cap after the first crack
  std::optional<double> quasi_static_transits;  // none: LabDef's per-test default
  std::optional<double> stop_fraction;
  double stop_strain_share = 0.2;
  double dt_safety = LabDef{}.dt_safety;
  std::string confinement = "walls";  // biaxial: walls | membrane
  std::int64_t checkpoint_steps = 0;  // also a checkpoint every this many steps (0: once a minute only)
};

struct TestOptions {
  SpecimenOptions specimen;
  std::string test = "ucs";
  double sigma3_MPa = 0;
  LoadingOptions loading;
  bool resume = false;
};

LabDef lab_def(const std::string& test, double sigma3_MPa, const LoadingOptions& o) {
  LabDef d;
  if (test == "tension") d.test = LabTest::tension;
  else if (test == "ucs") d.test = LabTest::ucs;
  else d.test = LabTest::biaxial;
  if (d.test == LabTest::biaxial) require_positive(sigma3_MPa, "--sigma3-MPa");
  else if (sigma3_MPa != 0) throw_input_error("", 0, "--sigma3-MPa", "only a biaxial test takes a confinement");
  d.sigma3 = from_MPa(sigma3_MPa);
  require_positive(o.platen_velocity, "--platen-velocity-m-s");
  d.platen_velocity = o.platen_velocity;
  d.loading = o.loading == "adaptive" ? Loading::adaptive : Loading::fixed;
  require_range(o.fast_factor, 1, 100, "--fast-factor");
  d.fast_factor = o.fast_factor;
  if (o.cracking_factor) require_range(*o.cracking_factor, 1, o.fast_factor, "--cracking-factor");
  d.cracking_factor = o.cracking_factor;
  if (o.quasi_static_transits) require_range(*o.quasi_static_transits, 0, 1e4, "--quasi-static-transits");
  d.quasi_static_transits = o.quasi_static_transits;
  require_range(o.unbalanced_target, 1e-7, 0.1, "--unbalanced-target");
  d.unbalanced_target = o.unbalanced_target;
  require_range(o.strain_limit, 1e-6, 0.5, "--strain-limit");
  d.strain_limit = o.strain_limit;
  if (o.stop_fraction) require_range(*o.stop_fraction, 0, 0.99, "--stop-fraction");
  d.stop_fraction = o.stop_fraction;
  require_range(o.stop_strain_share, 0, 10, "--stop-strain-share");
  d.stop_strain_share = o.stop_strain_share;
  require_safety_factor(o.dt_safety, "--dt-safety");
  d.dt_safety = o.dt_safety;
  d.confinement = confinement_of(o.confinement);
  return d;
}

std::vector<std::string> test_files(bool with_plot) {
  std::vector<std::string> f{"stress_strain.csv", "summary.json", "cracks.csv", "cracks.vtk", "particles_final.vtk",
                             "grains.dat", "cracks.dat", "cracks.gp"};
  if (with_plot) f.push_back("cracks.png");
  return f;
}

// What makes a test this test: a checkpoint of another one is never continued.
std::string fingerprint(const Specimen& s, const MaterialDef& m, const LabDef& d) {
  return fmt::format("material {}; specimen {:g} x {:g} mm seed {} ({} particles); test {} sigma3 {} Pa; loading {} "
                     "{} m/s x{} (cracked x{}, unbalanced {}); strain limit {}; stop {} past {} of the peak strain; record every {}",
                     m.file, s.def.width * 1e3, s.def.height * 1e3, s.def.seed, s.x.size(), lab_test_name(d.test), d.sigma3,
                     d.loading == Loading::adaptive ? "adaptive" : "fixed", d.platen_velocity, d.fast_factor, d.cracking_factor.value_or(d.fast_factor),
                     d.unbalanced_target,
                     d.strain_limit, d.stop_fraction ? *d.stop_fraction : -1.0, d.stop_strain_share, d.record_every) +
         // only when set: checkpoints written before it was settable still continue
         (d.dt_safety != LabDef{}.dt_safety ? fmt::format("; timestep x{}", d.dt_safety) : "") +
         (d.test == LabTest::biaxial && d.confinement == Confinement::membrane ? fmt::format("; membrane strips x{}", d.membrane_strip) : "");
}

// One test into dir; returns its summary. It writes dir/checkpoint.bin every minute and when
// interrupted, and continues from one it finds (resume); summary.json is written last and
// atomically: its presence is what "finished" means.
nlohmann::json run_one(const Specimen& s, const MaterialDef& m, const LabDef& def, const fs::path& dir, bool force,
                       bool with_plot, const std::atomic<bool>* stop, const std::string& who = "", bool resume = true,
                       std::int64_t checkpoint_steps = 0) {
  auto w = build_world(s, m);
  const LabCheckpoint checkpoint{dir / "checkpoint.bin", fingerprint(s, m, def), checkpoint_steps, 60};
  if (fs::exists(checkpoint.path)) {
    if (!resume)
      throw_input_error(checkpoint.path.string(), 0, "", "an unfinished run of this folder: --resume continues it, --force starts over");
    say(fmt::format("{}continuing from {}", who, checkpoint.path.string()));
  }
  check_folder_writable(dir);
  make_output_folder(dir);
  LabResult r;
  try {
    r = run_lab_test(
        w, def,
        [&who](const LabProgress& p) {
          if (p.stage == std::string_view("isotropic"))  // no strain, stress or end to tell yet
            return say(fmt::format("{}isotropic step {}: walls servoed to sigma3, {:.0f} s", who, p.step, p.wall_seconds));
          say(fmt::format("{}{} step {}: axial strain {:.4g}, stress {:.4g} MPa, peak {:.4g} MPa, {:.0f} s, <= {:.0f} s left",
                          who, p.stage, p.step, p.axial_strain, to_MPa(p.axial_stress), to_MPa(p.peak_stress),
                          p.wall_seconds, p.eta_seconds));
        },
        stop, checkpoint);
  } catch (const SimulationError& e) {
    throw NumericalFailure(fmt::format("{} test: {}", lab_test_name(def.test), e.what()));
  }
  const auto summary = lab_summary(r, s, m.file);
  OutputSet out(dir, force);
  out.add("stress_strain.csv", stress_strain_csv(r));
  out.add("cracks.csv", cracks_csv(r));
  out.add("cracks.vtk", cracks_vtk(r));
  out.add("particles_final.vtk", particles_vtk(w, s.grain));
  out.add("grains.dat", grains_gnuplot_data(s));
  out.add("cracks.dat", cracks_gnuplot_data(r, s));
  out.add("cracks.gp", crack_picture_script(r, s));
  out.add(r.interrupted ? "interrupted.json" : "summary.json", gbmlab::json_text(summary) + "\n");  // last
  if (with_plot) out.reserve("cracks.png");
  out.commit();
  if (!r.interrupted) fs::remove(dir / "interrupted.json");
  if (with_plot) reports::run_gnuplot(dir, "cracks.gp", {"cracks.png"});
  if (r.interrupted) throw Interrupted(fmt::format("interrupted; {} holds the test up to the interruption", dir.string()));
  return summary;
}

// A test that reached the strain limit with no confirmed peak: its "peak" is the stress there.
bool ended_without_peak(const nlohmann::json& summary) {
  return summary.value("stop_reason", std::string()) == "strain limit" && !summary.value("peak_confirmed", true);
}

// A test's summary for a reader: what was run and what it measured.
std::string test_text(const nlohmann::json& j) {
  const std::string test = j.at("test");
  const auto& cracks = j.at("cracks");
  return fmt::format("{} test{}: peak {:.4g} MPa ({}) at axial strain {:.4g}; E {:.4g} GPa, nu {:.3g} (central gauges: "
                     "E {:.4g} GPa, nu {:.3g}); crack "
                     "initiation {:.4g} MPa; {} cracks ({} inter-grain tensile, {} inter-grain shear, {} intra-grain "
                     "tensile, {} intra-grain shear); {} steps, {:.1f} s; stop: {}",
                     test, test == "biaxial" ? fmt::format(" at sigma3 = {:g} MPa", j.at("sigma3_MPa").get<double>()) : "",
                     j.at("peak_strength_MPa").get<double>(), j.at("peak_meaning").get<std::string>(),
                     j.at("peak_axial_strain").get<double>(), j.at("E_GPa").get<double>(), j.at("nu").get<double>(),
                     j.value("E_gauge_GPa", 0.0), j.value("nu_gauge", 0.0),
                     j.at("crack_initiation_MPa").get<double>(), cracks.at("total").get<std::size_t>(),
                     cracks.at("inter_tensile").get<std::size_t>(), cracks.at("inter_shear").get<std::size_t>(),
                     cracks.at("intra_tensile").get<std::size_t>(), cracks.at("intra_shear").get<std::size_t>(),
                     j.at("steps").get<std::int64_t>(), j.at("wall_time_s").get<double>(), j.at("stop_reason").get<std::string>()) +
         (ended_without_peak(j) ? " (no peak before it: the 'peak' is the stress there, a lower bound of the strength)" : "");
}

void run_test(const TestOptions& o) {
  apply_threads(o.specimen.threads);
  const auto m = load_material(o.specimen.material, o.specimen.set);
  const auto def = lab_def(o.test, o.sigma3_MPa, o.loading);
  const bool with_plot = !o.specimen.no_plot;
  if (with_plot && !reports::gnuplot_available()) throw_input_error("", 0, "gnuplot", "not found; install it or pass --no-plot");
  // --resume rewrites the outputs of the run it continues; --force alone starts over.
  const bool overwrite = o.specimen.force || o.resume;
  OutputSet pre(o.specimen.out, overwrite);
  for (const auto& f : test_files(with_plot)) pre.reserve(f);
  pre.check_writable();
  if (o.specimen.force && !o.resume) fs::remove(fs::path(o.specimen.out) / "checkpoint.bin");
  InterruptScope interrupt;
  const auto s = specimen_for(o.specimen, m, interrupt.flag());
  const auto summary = run_one(s, m, def, o.specimen.out, overwrite, with_plot, interrupt.flag(), "", o.resume,
                               o.loading.checkpoint_steps);
  print(o.specimen.as_json ? gbmlab::json_text(summary) : test_text(summary));
  say(fmt::format("test written to {}/", o.specimen.out));
}

struct SuiteOptions {
  SpecimenOptions specimen;
  std::vector<double> sigma3_MPa{0, 3.5, 10, 20, 35};
  bool tension = false;
  unsigned seeds = 1;
  int jobs = 0;  // tests at a time on this machine; 0: the cores
  LoadingOptions loading;
};

// One test of a suite: seed, settings, folder.
struct Member {
  unsigned seed = 1;
  LabDef def;
  std::string name;  // "seed2/biaxial_10MPa"
  fs::path dir;
};

const char* kSpecimenFiles[] = {"specimen.json", "particles.csv", "bonds.csv", "grains.csv", "grain_polygons.csv"};

bool specimen_complete(const fs::path& dir) {
  for (const char* f : kSpecimenFiles)
    if (!fs::exists(dir / f)) return false;
  return true;
}

// A kept test must be the test this suite would run, or the table would mix materials, sizes or
// loadings unseen.
void check_kept(const nlohmann::json& kept, const fs::path& file, const MaterialDef& m, const SpecimenDef& size,
                const LoadingOptions& o) {
  auto refuse = [&](const char* field, const std::string& was, const std::string& now) {
    throw_input_error(file.string(), 0, field, "kept run used {}, this suite {}; use another --out", was, now);
  };
  if (kept.value("material", std::string()) != m.file) refuse("material", kept.value("material", std::string("?")), m.file);
  if (kept.value("platen_velocity_m_s", 0.0) != o.platen_velocity)
    refuse("platen_velocity_m_s", fmt::format("{} m/s", kept.value("platen_velocity_m_s", 0.0)), fmt::format("{} m/s", o.platen_velocity));
  if (kept.value("loading", std::string("fixed")) != o.loading) refuse("loading", kept.value("loading", std::string("fixed")), o.loading);
  if (const auto c = summary_confinement(kept); kept.value("test", std::string()) == "biaxial" && c != o.confinement)
    refuse("confinement", c, o.confinement);
  if (const double share = summary_stop_strain_share(kept); share != o.stop_strain_share)
    refuse("stop_strain_share", fmt::format("{}", share), fmt::format("{}", o.stop_strain_share));
  if (const double f = summary_dt_safety(kept); f != o.dt_safety)
    refuse("dt_safety", fmt::format("{}", f), fmt::format("{}", o.dt_safety));
  if (o.loading == "adaptive") {
    if (kept.value("fast_factor", 0.0) != o.fast_factor)
      refuse("fast_factor", fmt::format("{}", kept.value("fast_factor", 0.0)), fmt::format("{}", o.fast_factor));
    if (const double f = summary_cracking_factor(kept), now = o.cracking_factor.value_or(o.fast_factor); f != now)
      refuse("cracking_factor", fmt::format("{}", f), fmt::format("{}", now));
    // before it was written every adaptive test held the default
    if (const double u = kept.value("unbalanced_target", LabDef{}.unbalanced_target); u != o.unbalanced_target)
      refuse("unbalanced_target", fmt::format("{}", u), fmt::format("{}", o.unbalanced_target));
    // before it was written no test was run again slower
    LabDef now;
    now.test = kept.value("test", std::string()) == "tension" ? LabTest::tension : LabTest::ucs;
    now.quasi_static_transits = o.quasi_static_transits;
    if (const double t = kept.value("quasi_static_transits", 0.0); t != now.transits_required())
      refuse("quasi_static_transits", fmt::format("{}", t), fmt::format("{}", now.transits_required()));
  }
  if (kept.value("specimen_width_m", 0.0) != size.width || kept.value("specimen_height_m", 0.0) != size.height)
    refuse("specimen_width_m", fmt::format("{:g} x {:g} mm", 1e3 * kept.value("specimen_width_m", 0.0), 1e3 * kept.value("specimen_height_m", 0.0)),
           fmt::format("{:g} x {:g} mm", 1e3 * size.width, 1e3 * size.height));
}

void run_suite(const SuiteOptions& o) {
  apply_threads(o.specimen.threads);
  const auto m = load_material(o.specimen.material, o.specimen.set);
  if (o.seeds < 1) throw_input_error("", 0, "--seeds", "must be at least 1");
  if (o.jobs < 0) throw_input_error("", 0, "--jobs", "must not be negative");
  for (std::size_t k = 0; k < o.sigma3_MPa.size(); ++k) {
    const double s3 = o.sigma3_MPa[k];
    if (!(s3 >= 0) || !std::isfinite(s3)) throw_input_error("", 0, "--sigma3-MPa", "confinements must be >= 0, got {}", s3);
    for (std::size_t j = 0; j < k; ++j)
      if (o.sigma3_MPa[j] == s3) throw_input_error("", 0, "--sigma3-MPa", "{} MPa is given twice; seeds are the replicates", s3);
  }
  SpecimenDef size;
  std::tie(size.width, size.height) = parse_size(o.specimen.size_mm, m);
  const bool with_plot = !o.specimen.no_plot && reports::gnuplot_available();
  const fs::path root = o.specimen.out;
  OutputSet table(root, o.specimen.force);
  table.reserve("triaxial.csv");
  table.check_writable();

  // The members; finished ones (summary.json of this very suite) are kept.
  std::vector<Member> members;
  std::vector<LabDef> defs;
  if (o.tension) defs.push_back(lab_def("tension", 0, o.loading));
  for (double s3 : o.sigma3_MPa) defs.push_back(lab_def(s3 > 0 ? "biaxial" : "ucs", s3, o.loading));
  for (unsigned seed = 1; seed <= o.seeds; ++seed)
    for (const auto& def : defs) {
      const auto test = def.test == LabTest::biaxial ? fmt::format("biaxial_{:g}MPa", to_MPa(def.sigma3)) : std::string(lab_test_name(def.test));
      members.push_back({seed, def, fmt::format("seed{}/{}", seed, test), root / fmt::format("seed{}", seed) / test});
    }
  std::vector<std::optional<nlohmann::json>> summaries(members.size());
  std::vector<unsigned> seeds_to_make;
  for (std::size_t k = 0; k < members.size(); ++k) {
    const auto file = members[k].dir / "summary.json";
    if (fs::exists(file)) {
      summaries[k] = load_lab_summary(file);
      check_kept(*summaries[k], file, m, size, o.loading);
      say(fmt::format("{}: kept from an earlier run", members[k].name));
      continue;
    }
    const auto spec = root / fmt::format("seed{}", members[k].seed) / "specimen";
    if (!specimen_complete(spec) && std::find(seeds_to_make.begin(), seeds_to_make.end(), members[k].seed) == seeds_to_make.end())
      seeds_to_make.push_back(members[k].seed);
  }

  // Specimens, then tests, each phase an ensemble (cores here, ranks under mpirun).
  InterruptScope interrupt;
  const ensemble::EnsembleDef run_def{o.jobs, interrupt.flag(), [](const std::string& line) { say(line); }};
  std::vector<ensemble::Job> specimen_jobs;
  for (unsigned seed : seeds_to_make)
    specimen_jobs.push_back({fmt::format("seed{}/specimen", seed), [&, seed] {
                               SpecimenOptions so = o.specimen;
                               so.seed = seed;
                               const auto s = specimen_for(so, m, interrupt.flag());
                               OutputSet files(root / fmt::format("seed{}", seed) / "specimen", true);
                               add_specimen_files(files, s, m, false);
                               files.commit();
                               return std::string("{}");
                             }});
  std::vector<std::string> failures;
  for (const auto& r : ensemble::run_ensemble(specimen_jobs, run_def))
    if (!r.ok) failures.push_back(fmt::format("{}: {}", r.name, r.error));
  std::vector<ensemble::Job> test_jobs;
  std::vector<std::size_t> test_member;
  for (std::size_t k = 0; k < members.size(); ++k) {
    if (summaries[k]) continue;
    const auto& mem = members[k];
    test_member.push_back(k);
    test_jobs.push_back({mem.name, [&, k] {
                           const auto& me = members[k];
                           const auto s = load_specimen(root / fmt::format("seed{}", me.seed) / "specimen");
                           return run_one(s, m, me.def, me.dir, true, with_plot, interrupt.flag(), me.name + ": ", true,
                                          o.loading.checkpoint_steps)
                               .dump();
                         }});
  }
  if (failures.empty()) {
    const auto outcomes = ensemble::run_ensemble(test_jobs, run_def);
    for (std::size_t t = 0; t < outcomes.size(); ++t) {
      if (outcomes[t].ok) summaries[test_member[t]] = nlohmann::json::parse(outcomes[t].result);
      else failures.push_back(fmt::format("{}: {}", outcomes[t].name, outcomes[t].error));
    }
  }
  if (!ensemble::is_root()) return;
  if (interrupt.requested()) throw Interrupted(fmt::format("interrupted; finished tests in {} are kept for a rerun", root.string()));
  if (!failures.empty())
    throw NumericalFailure(fmt::format("{} of the suite's runs failed (the others are kept; triaxial.csv not written):\n  {}",
                                       failures.size(), fmt::join(failures, "\n  ")));

  struct Key {
    std::string test;
    double sigma3;
    bool operator<(const Key& k) const { return std::tie(test, sigma3) < std::tie(k.test, k.sigma3); }
  };
  std::map<Key, std::vector<std::pair<double, double>>> results;  // (sigma1 or -sigma_t, E_GPa)
  std::map<Key, int> unpeaked;  // tests that reached the strain limit with no peak: sigma1 is the stress there
  for (const auto& summary : summaries) {
    const std::string test = summary->at("test");
    const double s3 = test == "tension" ? 0.0 : summary->at("sigma3_MPa").get<double>();
    const double value = test == "tension" ? summary->at("sigma3_MPa").get<double>() : summary->at("sigma1_MPa").get<double>();
    const Key key{test == "biaxial" ? "triaxial" : test, s3};
    results[key].emplace_back(value, summary->at("E_GPa").get<double>());
    if (ended_without_peak(*summary)) ++unpeaked[key];
  }
  std::string csv = fmt::format(
      "# Simulated by gbmlab dem suite: material {}, {} seed(s), specimen {:g}x{:g} mm, {} loading, platen velocity {} m/s.\n"
      "# 2D biaxial tests stand for triaxial ones (sigma2 absent). Mean over seeds; sigma1_sd_MPa is the spread\n"
      "# (sample standard deviation; of sigma3 = -sigma_t for tension), empty with one seed.\n",
      m.file, o.seeds, size.width * 1e3, size.height * 1e3, o.loading.loading, o.loading.platen_velocity);
  for (const auto& [key, n] : unpeaked) {
    const auto line = fmt::format("{} at sigma3 = {:g} MPa: {} of {} seed(s) reached the {:g} % strain limit with no peak; "
                                  "their sigma1 is the stress there, a lower bound of the strength",
                                  key.test, key.sigma3, n, results[key].size(), 100 * o.loading.strain_limit);
    csv += "# " + line + "\n";
    say("warning: " + line);
  }
  csv += csv_line({"test", "sigma3_MPa", "sigma1_MPa", "E_GPa", "basis", "sigma1_sd_MPa", "n_seeds"});
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& [key, values] : results) {
    std::vector<double> strength, E;
    for (const auto& [v, e] : values) strength.push_back(v), E.push_back(e);
    const auto s = reports::seed_stats(strength);
    const bool tension = key.test == "tension";
    csv += csv_line({key.test, csv_number(tension ? s.mean : key.sigma3), csv_number(tension ? 0.0 : s.mean),
                     tension ? std::string() : csv_number(reports::seed_stats(E).mean), "simulated",
                     s.n > 1 ? csv_number(s.sd) : std::string(), std::to_string(s.n)});
    rows.push_back({{"test", key.test}, {"sigma3_MPa", tension ? s.mean : key.sigma3}, {"sigma1_MPa", tension ? 0.0 : s.mean},
                    {"sigma1_sd_MPa", reports::number_or_null(s.n > 1 ? s.sd : fitting::kNaN)}, {"n_seeds", s.n},
                    {"seeds_without_peak", unpeaked.count(key) ? unpeaked.at(key) : 0}});
  }
  table.add("triaxial.csv", csv);
  table.commit();
  print(o.specimen.as_json ? gbmlab::json_text(nlohmann::json{{"triaxial_csv", (root / "triaxial.csv").string()}, {"material", m.file}, {"rows", rows}})
                           : csv);
  say(fmt::format("suite written to {}/triaxial.csv", root.string()));
}

void add_loading_options(CLI::App* c, LoadingOptions& o) {
  c->add_option("--loading", o.loading,
                "adaptive: as fast as the specimen stays quasi-static (unbalanced-force ratio held to --unbalanced-target), "
                "between --platen-velocity-m-s and --fast-factor times it; fixed: --platen-velocity-m-s throughout")
      ->check(CLI::IsMember({"fixed", "adaptive"}))
      ->capture_default_str();
  add_renamed_option(c, "--platen-velocity-m-s", "--platen-velocity", o.platen_velocity,
                     "each platen or grip [m/s] (adaptive: the speed near the peak)")
      ->capture_default_str();
  c->add_option("--fast-factor", o.fast_factor, "adaptive: the fastest speed, x --platen-velocity-m-s")->capture_default_str();
  c->add_option("--cracking-factor", o.cracking_factor,
                "adaptive: cap the speed at this x --platen-velocity-m-s once the specimen has cracked (default: no cap)");
  c->add_option("--quasi-static-transits", o.quasi_static_transits,
                "adaptive: run a test again, slower, when its peak came in fewer than 0.8 x this many wave transits "
                "(default 60 for tension, 0 (off) for compression; the summary's peak_transits)");
  c->add_option("--unbalanced-target", o.unbalanced_target,
                "adaptive: the unbalanced-force ratio the speed is held to (lower: slower, closer to quasi-static)")
      ->capture_default_str();
  c->add_option("--strain-limit", o.strain_limit, "end the test at this axial strain (reported as the stop reason)")->capture_default_str();
  c->add_option("--stop-fraction", o.stop_fraction, "post-peak stop (default 0.5 tension, 0.8 UCS, 0.9 biaxial)");
  c->add_option("--stop-strain-share", o.stop_strain_share,
                "post-peak stop only once the axial strain is past the peak's by this share of it (a slip drop that recovers is not failure)")
      ->capture_default_str();
  c->add_option("--dt-safety", o.dt_safety,
                "the timestep as this x the critical estimate, at most sqrt 2 (1.2: a full-size UCS test in 1.5-1.8x "
                "fewer steps, a confined one 1.1-1.2x, the peaks 1.5 % high: bench/RESULTS.md)")
      ->capture_default_str();
  add_confinement_option(c, o.confinement);
  c->add_option("--checkpoint-every-steps", o.checkpoint_steps,
                "a checkpoint (OUT/checkpoint.bin) every this many steps too, besides once a minute");
}

void add_specimen_options(CLI::App* c, SpecimenOptions& o, bool with_out_required, bool with_seed = true) {
  c->add_option("--material", o.material, "material TOML (data/dem/marble_intact.toml, ...)")->required()->check(CLI::ExistingFile);
  c->add_option("--set", o.set, "override a material key, TABLE.KEY=VALUE in TOML (repeatable), e.g. --set 'grains.split=\"area\"'");
  c->add_option("--size-mm", o.size_mm, "specimen WIDTHxHEIGHT in mm (default: the material's, 20x50)");
  if (with_seed) c->add_option("--seed", o.seed, "genesis seed")->capture_default_str();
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
  add_loading_options(t, to->loading);
  t->add_flag("--resume", to->resume, "continue an interrupted or killed test from OUT/checkpoint.bin (the same bits as the uninterrupted run)");
  t->footer("Example: gbmlab dem test --material data/dem/marble_intact.toml --test biaxial --sigma3-MPa 10 "
            "--size-mm 10x25 --out /tmp/biax10");
  t->callback([to] { run_test(*to); });

  auto su = std::make_shared<SuiteOptions>();
  auto* u = dem.add_subcommand("suite", "A set of tests over confinements and seeds -> triaxial.csv (lab format)");
  add_specimen_options(u, su->specimen, true, false);  // a suite's specimens are seeds 1..--seeds
  u->add_option("--sigma3-MPa", su->sigma3_MPa, "confinements; 0 is a UCS test")->delimiter(',')->capture_default_str();
  u->add_flag("--tension", su->tension, "add a direct tension test");
  u->add_option("--seeds", su->seeds, "specimens (seeds 1..N)")->capture_default_str();
  u->add_option("--jobs", su->jobs, "tests at a time on this machine, one thread each (default: the cores); under mpirun one per rank");
  add_loading_options(u, su->loading);
  u->footer("Tests run side by side, one thread each (--jobs); under Open MPI, over the ranks of\n"
            "  mpirun -np 8 --hostfile hosts gbmlab dem suite ... (the --out folder on a filesystem every rank sees).\n"
            "Finished tests are kept: rerunning an interrupted suite continues where it stopped.\n"
            "Example: gbmlab dem suite --material data/dem/marble_granulated.toml --sigma3-MPa 0,5,10 --tension "
            "--size-mm 10x25 --out /tmp/suite && gbmlab hb fit /tmp/suite/triaxial.csv");
  u->callback([su] { run_suite(*su); });
}

}  // namespace gbmlab::app
