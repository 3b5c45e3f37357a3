#include "calibration/calibration.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "common/error.hpp"
#include "common/files.hpp"
#include "common/gnuplot_preamble.hpp"
#include "common/json_text.hpp"
#include "common/output_files.hpp"
#include "dem/lab/lab.hpp"
#include "dem/lab/lab_output.hpp"
#include "dem/lab/specimen.hpp"
#include "ensemble/runner.hpp"
#include "fitting/design.hpp"
#include "fitting/minimize.hpp"
#include "fitting/surrogate.hpp"

namespace gbmlab::calibration {
namespace fs = std::filesystem;
using nlohmann::json;

// ---------------------------------------------------------------- targets and keys

std::vector<Target> read_targets(const fs::path& file, const TargetDef& def) {
  const auto lab = rockmass::read_lab_csv(file);
  std::vector<Target> out;
  auto positive = [&](double v, std::size_t line, const char* what) {
    if (!(v > 0)) throw_input_error(file.string(), line, what, "a target the DEM can produce must be positive, got {}", v);
  };
  double ucs = 0, E = 0, st = 0;
  int n_ucs = 0, n_E = 0, n_st = 0;
  std::size_t line_ucs = 0, line_st = 0;
  std::vector<const rockmass::TriaxialPoint*> confined;
  for (const auto& p : lab.points) {
    if (p.test == rockmass::TestKind::tension) st += -p.sigma3_MPa, ++n_st, line_st = p.line;
    if (p.test == rockmass::TestKind::ucs) {
      ucs += p.sigma1_MPa, ++n_ucs, line_ucs = p.line;
      if (p.E_GPa) positive(*p.E_GPa, p.line, "E_GPa"), E += *p.E_GPa, ++n_E;
    }
    if (p.test == rockmass::TestKind::triaxial) confined.push_back(&p);
  }
  const auto at = [&](std::size_t line) { return fmt::format("{}:{}", file.string(), line); };
  if (n_ucs) out.push_back({"UCS_MPa", ucs / n_ucs, def.relative_tolerance * ucs / n_ucs, 0, at(line_ucs)});
  if (n_E) out.push_back({"E_GPa", E / n_E, def.relative_tolerance * E / n_E, 0, at(line_ucs), !def.modulus_is_target});
  if (n_st) {
    positive(st / n_st, line_st, "sigma3_MPa");
    out.push_back({"sigma_t_MPa", st / n_st, def.tension_tolerance * st / n_st, 0, at(line_st)});
  }
  if (def.confined && !confined.empty() && def.max_confinements > 0) {
    std::sort(confined.begin(), confined.end(), [](auto a, auto b) { return a->sigma3_MPa < b->sigma3_MPa; });
    // Spread over the file's range: first, last and evenly between.
    for (auto k : fitting::spread_indices(confined.size(), def.max_confinements)) {
      const auto& p = *confined[k];
      out.push_back({fmt::format("sigma1_MPa@{:g}", p.sigma3_MPa), p.sigma1_MPa, def.relative_tolerance * p.sigma1_MPa,
                     p.sigma3_MPa, at(p.line)});
    }
  }
  for (const auto& [name, value] : def.extra) {
    if (name != "nu" && name != "ci_ratio")
      throw_input_error("", 0, "--target", "unknown target '{}' (nu or ci_ratio besides the lab file's)", name);
    positive(value, 0, name.c_str());
    out.push_back({name, value, def.relative_tolerance * value, 0, "--target"});
  }
  if (out.empty()) throw_input_error(file.string(), 0, "", "no target: the file holds no tension, ucs or triaxial row");
  return out;
}

std::string FreeKey::label() const { return fmt::format("{}", fmt::join(keys, "+")); }

std::vector<std::string> FreeKey::assignments(double value) const {
  if (assign) return assign(value);
  std::vector<std::string> o;
  for (const auto& key : keys) o.push_back(fmt::format("{}={}", key, value));
  return o;
}

bool FreeKey::changes_specimen() const {
  return std::any_of(keys.begin(), keys.end(), [](const std::string& k) { return k.starts_with("grains.") || k.starts_with("particles."); });
}

FreeKey parse_free_key(const std::string& text, const fs::path& material, const std::vector<std::string>& base) {
  const auto eq = text.find('='), colon = text.find(':', eq == std::string::npos ? 0 : eq);
  if (eq == std::string::npos || colon == std::string::npos)
    throw_input_error("", 0, "--free", "expected KEY[+KEY]=LOWER:UPPER, e.g. smooth_joint.sigma_b_Pa=1e6:2e7; got '{}'", text);
  FreeKey k;
  for (std::size_t a = 0, b; a < eq; a = b + 1) {
    b = text.find('+', a);
    if (b == std::string::npos || b > eq) b = eq;
    k.keys.push_back(text.substr(a, b - a));
  }
  try {
    k.lower = std::stod(text.substr(eq + 1, colon - eq - 1));
    k.upper = std::stod(text.substr(colon + 1));
  } catch (const std::exception&) {
    throw_input_error("", 0, "--free", "'{}': the bounds must be numbers", text);
  }
  if (!(k.lower < k.upper) || !std::isfinite(k.lower) || !std::isfinite(k.upper))
    throw_input_error("", 0, "--free", "'{}': LOWER must be below UPPER", text);
  k.log_scale = k.lower > 0 && k.upper / k.lower >= 10;
  // Both bounds must be values the material accepts: the reader's own checks, now.
  for (double v : {k.lower, k.upper}) {
    auto o = base;
    for (const auto& key : k.keys) {
      if (key.find('.') == std::string::npos) throw_input_error("", 0, "--free", "'{}' is not TABLE.KEY", key);
      o.push_back(fmt::format("{}={}", key, v));
    }
    try {
      dem::load_material(material, o);
    } catch (const InputError& e) {
      throw_input_error("", 0, "--free", "'{}': the bound {} is not a valid value: {}", text, v, e.what());
    }
  }
  // An unknown key would be an error of the material reader only when its table refuses it: a
  // key the reader does not know is refused there, so reaching here means every key is real.
  return k;
}

Step preset(const std::string& name) {
  if (name == "intact")  // grain and boundary keys (the paper's steps 1-2)
    return {"intact",
            {"contacts.E_c_Pa+parallel_bond.E_bar_Pa=3e10:1.2e11", "parallel_bond.sigma_c_Pa=5e7:4e8",
             "parallel_bond.c_Pa=1e8:6e8", "smooth_joint.sigma_b_Pa=1e6:2e7"},
            true};
  if (name == "granulated")  // boundary keys only, the grains held at the intact result (steps 3-4)
    return {"granulated", {"smooth_joint.stiffness_factor=0.005:0.2", "smooth_joint.sigma_b_Pa=1e4:1e6", "smooth_joint.c_b_Pa=1e5:5e7"}, false,
            0.10, false};
  throw_input_error("", 0, "--step", "unknown step '{}' (intact or granulated)", name);
}

// ---------------------------------------------------------------- evaluations

std::string test_name(const Target& t) {
  if (t.name == "sigma_t_MPa") return "tension";
  if (t.name == "UCS_MPa" || t.name == "E_GPa" || t.name == "nu" || t.name == "ci_ratio") return "ucs";
  return fmt::format("biaxial_{:g}MPa", t.sigma3_MPa);
}

namespace {

struct TestNeed {
  std::string name;  // tension | ucs | biaxial_<s3>MPa
  dem::LabDef def;
};

std::vector<TestNeed> tests_for(const std::vector<Target>& targets, dem::Confinement confinement) {
  std::vector<TestNeed> need;
  auto add = [&](const std::string& name, dem::LabTest t, double s3) {
    if (std::any_of(need.begin(), need.end(), [&](const TestNeed& n) { return n.name == name; })) return;
    dem::LabDef d;
    d.test = t;
    d.sigma3 = s3 * 1e6;
    d.confinement = confinement;
    // Tension by the probe alone, as the shipped calibrations and the DEM diagnosis's trials were
    // made. The quasi-static rerun (dem/lab/lab.hpp) moves a full-size sigma_t by -3 % (intact) and
    // -23 % (granulated), and the tiny CI trials' power with it (the 75 deg friction twin's from
    // 0.61 to 0.39): switching it on here means recalibrating the materials and rerunning the trials.
    if (t == dem::LabTest::tension) d.quasi_static_transits = 0;
    need.push_back({name, d});
  };
  for (const auto& t : targets) {
    const auto name = test_name(t);
    if (name == "tension") add(name, dem::LabTest::tension, 0);
    else if (name == "ucs") add(name, dem::LabTest::ucs, 0);
    else add(name, dem::LabTest::biaxial, t.sigma3_MPa);
  }
  return need;
}

double response(const Target& t, const std::map<std::string, json>& by_test) {
  auto get = [&](const std::string& test, const char* key) { return by_test.at(test).at(key).get<double>(); };
  if (t.name == "UCS_MPa") return get("ucs", "sigma1_MPa");
  if (t.name == "E_GPa") return get("ucs", "E_GPa");
  if (t.name == "nu") return get("ucs", "nu_gauge");  // read as a lab reads it (dem/lab/gauge.hpp)
  if (t.name == "ci_ratio") return get("ucs", "crack_initiation_MPa") / get("ucs", "sigma1_MPa");
  if (t.name == "sigma_t_MPa") return -get("tension", "sigma3_MPa");
  return get(test_name(t), "sigma1_MPa");
}

std::vector<std::string> assignments(const CalibrationDef& def, const std::vector<double>& values) {
  auto o = def.overrides;
  for (std::size_t k = 0; k < def.free.size(); ++k)
    for (auto& a : def.free[k].assignments(values[k])) o.push_back(std::move(a));
  return o;
}

void say(const CalibrationDef& def, const std::string& line) {
  if (def.log) def.log(line);
}

// A kept specimen or test of another size or seed than this run asks for (the same --out reused
// with another --size-mm) is refused: reused, it would mix specimens into one response unseen.
void check_kept_size(const json& kept, const fs::path& file, const char* width_key, const char* height_key, double W, double H,
                     unsigned seed) {
  double w = 0, h = 0;
  unsigned s = 0;
  try {
    w = kept.at(width_key).get<double>(), h = kept.at(height_key).get<double>(), s = kept.at("seed").get<unsigned>();
  } catch (const json::exception& e) {
    throw_input_error(file.string(), 0, width_key, "a kept file this run cannot read: {}", e.what());
  }
  const auto same = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::abs(b); };
  if (!same(w, W) || !same(h, H) || s != seed)
    throw_input_error(file.string(), 0, width_key,
                      "kept from a {:g} x {:g} mm specimen of seed {}; this run asks for {:g} x {:g} mm, seed {}: use another --out", w * 1e3,
                      h * 1e3, s, W * 1e3, H * 1e3, seed);
}

// Grain or particle keys free: every point packs its own specimens (on the same seeds).
bool specimens_per_point(const CalibrationDef& def) {
  return std::any_of(def.free.begin(), def.free.end(), [](const FreeKey& k) { return k.changes_specimen(); });
}

// The specimens: one per seed, made with the starting material (the free keys are contact and
// bond properties: the same packing and grains serve every point, as common random numbers).
// Genesis reads contacts.genesis_E_c_Pa (default E_c_Pa): calibrated.toml keeps the starting one.
void make_specimens(const CalibrationDef& def, const fs::path& dir, unsigned first_seed, unsigned n, double W, double H,
                    const std::vector<std::string>& overrides) {
  std::vector<ensemble::Job> jobs;
  const auto m = dem::load_material(def.material, overrides);
  for (unsigned s = first_seed; s < first_seed + n; ++s) {
    const auto folder = dir / fmt::format("seed{}", s);
    if (fs::exists(folder / "specimen.json") && fs::exists(folder / "bonds.csv") && fs::exists(folder / "grain_polygons.csv")) {
      const auto file = folder / "specimen.json";
      check_kept_size(read_json_file(file, "kept specimen"), file, "width_m", "height_m", W, H, s);
      continue;
    }
    jobs.push_back({fmt::format("specimen seed {}", s), [=, &def] {
                      dem::SpecimenDef sd;
                      sd.width = W, sd.height = H, sd.seed = s, sd.stop = def.stop;
                      const auto spec = dem::make_specimen(m, sd);
                      OutputSet files(folder, true);
                      for (auto& [name, body] : dem::specimen_files(spec)) files.add(name, body);
                      files.commit();
                      return std::string("{}");
                    }});
  }
  const auto outcomes = ensemble::run_ensemble(jobs, {def.jobs, def.stop, def.log});
  if (def.stop && def.stop->load()) throw Interrupted("interrupted; finished specimens are kept: rerun the same command");
  // A packing genesis could not make: no tests on that seed (a trial leaves the replicate out).
  for (const auto& r : outcomes)
    if (!r.ok) throw NumericalFailure(fmt::format("{}: {}", r.name, r.error));
}

// A compression test whose stress still rose at the strain limit has no peak. In a calibration
// that is a point whose bonds are too strong to break under the confinement (the specimen only
// deforms elastically): a failed evaluation, not a number for the surrogates. Where weak grain
// boundaries harden under confinement (strength_at_strain_limit) it is read as a lab reads a
// ductile specimen: the largest stress within the limit. A plateau before the limit is a strength.
bool hardening_at_limit(const json& summary, const dem::LabDef& def) {
  return summary.at("test") != "tension" && summary.at("stop_reason") == "strain limit" &&
         !summary.at("peak_confirmed").get<bool>() && summary.at("peak_axial_strain").get<double>() >= 0.98 * def.strain_limit;
}

const json& measured_strength(const json& summary, const dem::LabDef& def, bool at_limit) {
  if (!at_limit && hardening_at_limit(summary, def))
    throw NumericalFailure(fmt::format("no peak before the strain limit ({:.4g} MPa at axial strain {:.3g}): no strength to compare",
                                       summary.at("sigma1_MPa").get<double>(), summary.at("peak_axial_strain").get<double>()));
  return summary;
}

// Evaluates points (every seed, every test), through the ensemble; finished tests are kept.
std::vector<Evaluation> evaluate(const CalibrationDef& def, const std::vector<std::vector<double>>& points,
                                 std::size_t first_index, const std::string& kind, const fs::path& specimens,
                                 unsigned first_seed, unsigned n_seeds, double W, double H) {
  const auto need = tests_for(def.targets, def.confinement);
  const bool per_point = specimens_per_point(def);
  auto point_dir = [&](std::size_t p) {
    // A confirmation may be rerun at another size into the same --out: its folder names the size.
    return def.out / "evaluations" /
           (kind == "confirm" ? fmt::format("confirm{:03}_{:g}x{:g}mm", first_index + p, W * 1e3, H * 1e3)
                              : fmt::format("e{:03}", first_index + p));
  };
  auto specimens_of = [&](std::size_t p) { return per_point ? point_dir(p) / "specimens" : specimens; };
  if (per_point)  // the grains differ from point to point; the seeds (packings) stay common
    for (std::size_t p = 0; p < points.size(); ++p)
      make_specimens(def, specimens_of(p), first_seed, n_seeds, W, H, assignments(def, points[p]));
  struct Member {
    std::size_t point;
    unsigned seed;
    std::size_t test;
    fs::path dir;
  };
  std::vector<Member> members;
  std::vector<ensemble::Job> jobs;
  std::atomic<std::size_t> n_kept{0};  // tests found finished on disk (they say nothing about the time left)
  for (std::size_t p = 0; p < points.size(); ++p)
    for (unsigned s = first_seed; s < first_seed + n_seeds; ++s)
      for (std::size_t t = 0; t < need.size(); ++t) {
        const auto dir = point_dir(p) / fmt::format("seed{}", s) / need[t].name;
        // A finished test is read once, here: one of another size stops the batch before any run.
        std::optional<json> kept;
        if (fs::exists(dir / "summary.json")) {
          kept = dem::load_lab_summary(dir / "summary.json");
          check_kept_size(*kept, dir / "summary.json", "specimen_width_m", "specimen_height_m", W, H, s);
        }
        members.push_back({p, s, t, dir});
        const auto o = assignments(def, points[p]);
        const auto specimen_dir = specimens_of(p) / fmt::format("seed{}", s);
        jobs.push_back({fmt::format("{} {} seed {} {}", kind, first_index + p, s, need[t].name), [=, &def, &need, &n_kept] {
                          const auto m = dem::load_material(def.material, o);
                          // Kept when it is this material's and ended by this stop rule (runs from before
                          // the strain condition may have stopped at a slip drop).
                          if (kept && kept->value("material", std::string()) == m.file &&
                              dem::summary_stop_strain_share(*kept) == need[t].def.stop_strain_share &&
                              (need[t].def.test != dem::LabTest::biaxial || dem::summary_confinement(*kept) == dem::confinement_name(def.confinement)) &&
                              (!def.crack_data || fs::exists(dir / "cracks.dat"))) {
                            ++n_kept;
                            return measured_strength(*kept, need[t].def, def.strength_at_strain_limit).dump();
                          }
                          const auto spec = dem::load_specimen(specimen_dir);
                          auto w = dem::build_world(spec, m);
                          make_output_folder(dir);
                          // A point's folder is named by its index: a checkpoint of another material there is stale.
                          const dem::LabCheckpoint cp{dir / "checkpoint.bin", m.file + " | " + need[t].name + (def.confinement == dem::Confinement::membrane ? " | membrane" : ""), 0, 60, true};
                          const auto r = dem::run_lab_test(w, need[t].def, {}, def.stop, cp);
                          if (r.interrupted) throw Interrupted("interrupted");
                          auto summary = dem::lab_summary(r, spec, m.file);
                          if (def.crack_data) {
                            write_file_atomic(dir / "grains.dat", dem::grains_gnuplot_data(spec));
                            write_file_atomic(dir / "cracks.dat", dem::cracks_gnuplot_data(r, spec));
                          }
                          write_file_atomic(dir / "summary.json", json_text(summary) + "\n");  // last: "finished"
                          return measured_strength(summary, need[t].def, def.strength_at_strain_limit).dump();
                        }});
      }
  // A line per finished test, with the batch's count and an estimate of what is left (a batch of
  // DEM tests lasts minutes to hours).
  std::size_t finished = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto progress = [&](const std::string& line) {
    if (!def.log || line.ends_with(": started")) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++finished;
    const auto ran = finished - std::min(finished, n_kept.load());
    const auto left = jobs.size() - finished;
    def.log(fmt::format("{} ({} of {} tests, {:.0f} s{})", line, finished, jobs.size(), elapsed,
                        ran && left ? fmt::format(", ~{:.0f} s left", elapsed / static_cast<double>(ran) * static_cast<double>(left)) : ""));
  };
  const auto outcomes = ensemble::run_ensemble(jobs, {def.jobs, def.stop, progress});
  if (def.stop && def.stop->load()) throw Interrupted("calibration interrupted; finished tests are kept: rerun the same command");
  std::vector<Evaluation> out(points.size());
  std::vector<std::map<unsigned, std::map<std::string, json>>> results(points.size());
  for (std::size_t p = 0; p < points.size(); ++p) out[p] = {first_index + p, kind, points[p]};
  for (std::size_t k = 0; k < members.size(); ++k) {
    auto& e = out[members[k].point];
    if (!outcomes[k].ok) {
      e.ok = false;
      if (e.error.empty()) e.error = fmt::format("{}: {}", outcomes[k].name, outcomes[k].error);
      continue;
    }
    auto summary = json::parse(outcomes[k].result);
    if (hardening_at_limit(summary, need[members[k].test].def)) ++e.at_strain_limit;
    results[members[k].point][members[k].seed][need[members[k].test].name] = std::move(summary);
  }
  for (std::size_t p = 0; p < points.size(); ++p) {
    auto& e = out[p];
    if (!e.ok) continue;
    for (const auto& t : def.targets) {
      std::vector<double> v;
      for (const auto& [seed, by_test] : results[p]) v.push_back(response(t, by_test));
      double mean = 0, ss = 0;
      for (double x : v) mean += x / static_cast<double>(v.size());
      for (double x : v) ss += (x - mean) * (x - mean);
      e.responses[t.name] = mean;
      e.by_seed[t.name] = v;
      e.spread[t.name] = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0;
      if (!std::isfinite(mean)) e.ok = false, e.error = "a response is not finite";
      if (t.reported) continue;
      const double z = (mean - t.value) / t.tolerance;
      e.worst = std::max(e.worst, std::abs(z));
      e.objective += z * z;
    }
  }
  return out;
}

std::vector<fitting::DesignBound> bounds_of(const CalibrationDef& def) {
  std::vector<fitting::DesignBound> b;
  for (const auto& k : def.free) b.push_back({k.lower, k.upper, k.log_scale});
  return b;
}

std::vector<double> values_of(const std::vector<fitting::DesignBound>& b, const std::vector<double>& u) {
  std::vector<double> v;
  for (std::size_t k = 0; k < u.size(); ++k) v.push_back(fitting::to_value(b[k], std::clamp(u[k], 0.0, 1.0)));
  return v;
}

std::vector<double> units_of(const std::vector<fitting::DesignBound>& b, const std::vector<double>& v) {
  std::vector<double> u;
  for (std::size_t k = 0; k < v.size(); ++k) u.push_back(fitting::to_unit(b[k], v[k]));
  return u;
}

struct Surrogates {
  std::vector<fitting::GaussianProcess> gp;  // per target
  double objective(const CalibrationDef& def, const std::vector<double>& u) const {
    double j = 0;
    for (std::size_t t = 0; t < gp.size(); ++t) {
      if (def.targets[t].reported) continue;
      const double z = (gp[t].predict(u).first - def.targets[t].value) / def.targets[t].tolerance;
      j += z * z;
    }
    return j;
  }
  double uncertainty(const CalibrationDef& def, const std::vector<double>& u) const {
    double s = 0;
    for (std::size_t t = 0; t < gp.size(); ++t)
      if (!def.targets[t].reported) s += std::pow(gp[t].predict(u).second / def.targets[t].tolerance, 2);
    return s;
  }
};

Surrogates fit_surrogates(const CalibrationDef& def, const std::vector<Evaluation>& evals) {
  const auto b = bounds_of(def);
  std::vector<std::vector<double>> xs;
  for (const auto& e : evals)
    if (e.ok) xs.push_back(units_of(b, e.values));
  Surrogates s;
  for (const auto& t : def.targets) {
    std::vector<double> ys;
    for (const auto& e : evals)
      if (e.ok) ys.push_back(e.responses.at(t.name));
    s.gp.push_back(fitting::fit_gaussian_process(xs, ys, 1e-4));
  }
  return s;
}

bool near_any(const std::vector<double>& u, const std::vector<Evaluation>& evals, const std::vector<fitting::DesignBound>& b) {
  for (const auto& e : evals) {
    const auto v = units_of(b, e.values);
    double d = 0;
    for (std::size_t k = 0; k < u.size(); ++k) d = std::max(d, std::abs(v[k] - u[k]));
    if (d < 1e-3) return true;
  }
  return false;
}

}  // namespace

std::vector<Evaluation> evaluate_points(const CalibrationDef& def, const std::vector<std::vector<double>>& points,
                                        std::size_t first_index, const std::string& kind, unsigned first_seed,
                                        unsigned n_seeds) {
  const bool per_point = specimens_per_point(def);
  if (!per_point) make_specimens(def, def.out / "specimens", first_seed, n_seeds, def.width, def.height, def.overrides);
  return evaluate(def, points, first_index, kind, def.out / "specimens", first_seed, n_seeds, def.width, def.height);
}

// ---------------------------------------------------------------- the loop

Calibration calibrate(const CalibrationDef& def) {
  if (def.free.empty()) throw_input_error("", 0, "--free", "no free key (give --free or --step)");
  if (std::none_of(def.targets.begin(), def.targets.end(), [](const Target& t) { return !t.reported; }))
    throw_input_error("", 0, "--targets", "no target to search for{}", def.targets.empty() ? "" : " (every one is reported only)");
  const std::size_t d = def.free.size();
  const std::size_t n0 = def.design ? def.design : std::max<std::size_t>(2 * d + 2, 6);
  if (def.budget < n0)
    throw_input_error("", 0, "--budget", "{} evaluations cannot hold the design of {} points for {} free keys (2 d + 2, at least 6)",
                      def.budget, n0, d);
  if (def.seeds < 1) throw_input_error("", 0, "--seeds", "must be at least 1");
  dem::load_material(def.material, def.overrides);  // the starting material itself, checked now
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };

  Calibration c;
  c.def = def;
  const auto b = bounds_of(def);
  make_specimens(def, def.out / "specimens", 1, def.seeds, def.width, def.height, def.overrides);
  std::vector<std::vector<double>> design;
  for (const auto& u : fitting::sobol_unit(n0, d)) design.push_back(values_of(b, u));
  say(def, fmt::format("design: {} points x {} seed(s) x {} test(s)", n0, def.seeds, tests_for(def.targets, def.confinement).size()));
  c.evaluations = evaluate(def, design, 0, "design", def.out / "specimens", 1, def.seeds, def.width, def.height);
  auto pick_best = [&] {
    c.best.reset();
    for (std::size_t k = 0; k < c.evaluations.size(); ++k) {
      const auto& e = c.evaluations[k];
      if (!e.ok) continue;
      if (!c.best || std::tie(e.worst, e.objective) < std::tie(c.evaluations[*c.best].worst, c.evaluations[*c.best].objective))
        c.best = k;
    }
    c.met = c.best && c.evaluations[*c.best].worst <= 1;
  };
  pick_best();
  const auto candidates = fitting::sobol_unit(4096, d, 1024);
  while (!c.met && c.evaluations.size() < def.budget) {
    const std::size_t ok = static_cast<std::size_t>(std::count_if(c.evaluations.begin(), c.evaluations.end(), [](auto& e) { return e.ok; }));
    if (ok < 2) throw NumericalFailure("fewer than two evaluations succeeded: no surrogate; see evaluations/ for the failures");
    const auto s = fit_surrogates(def, c.evaluations);
    // Exploit: the surrogate's best, polished by a simplex from the best candidate.
    std::vector<double> exploit = candidates.front();
    double best_j = s.objective(def, exploit);
    for (const auto& u : candidates)
      if (const double j = s.objective(def, u); j < best_j) best_j = j, exploit = u;
    auto clamp_u = [](std::vector<double> u) {
      for (double& x : u) x = std::clamp(x, 0.0, 1.0);
      return u;
    };
    const auto polished = fitting::minimize_simplex(
        [&](std::span<const double> x) { return s.objective(def, clamp_u({x.begin(), x.end()})); }, exploit,
        std::vector<double>(d, 0.05), 1e-6, 500);
    if (polished.f < best_j) exploit = clamp_u(polished.x);
    std::vector<std::vector<double>> batch;
    if (!near_any(exploit, c.evaluations, b)) batch.push_back(exploit);
    // Explore: where the surrogate knows least (when the budget allows a second point).
    if (c.evaluations.size() + batch.size() < def.budget) {
      std::vector<double> explore = candidates.front();
      double most = -1;
      for (const auto& u : candidates)
        if (const double v = s.uncertainty(def, u); v > most && !near_any(u, c.evaluations, b)) most = v, explore = u;
      batch.push_back(explore);
    }
    std::vector<std::vector<double>> values;
    for (const auto& u : batch) values.push_back(values_of(b, u));
    auto fresh = evaluate(def, values, c.evaluations.size(), "refine", def.out / "specimens", 1, def.seeds, def.width, def.height);
    for (std::size_t k = 0; k < fresh.size(); ++k) fresh[k].kind = k == 0 && batch.size() == 2 ? "exploit" : batch.size() == 2 ? "explore" : "exploit";
    c.evaluations.insert(c.evaluations.end(), fresh.begin(), fresh.end());
    pick_best();
    const double per = elapsed() / static_cast<double>(c.evaluations.size());
    say(def, fmt::format("{} of {} evaluations; best so far {} (worst target at {:.2f} tolerances); {:.0f} s, <= {:.0f} s left",
                         c.evaluations.size(), def.budget, c.best ? std::to_string(*c.best) : "none",
                         c.best ? c.evaluations[*c.best].worst : 0.0, elapsed(),
                         per * static_cast<double>(def.budget - c.evaluations.size())));
  }
  if (!c.best) throw NumericalFailure("no evaluation succeeded; see evaluations/ for the failures");
  const auto& best = c.evaluations[*c.best];
  for (std::size_t k = 0; k < c.evaluations.size(); ++k)
    if (c.evaluations[k].ok && c.evaluations[k].worst <= 1) c.within_tolerance.push_back(k);

  // What the surrogate finds consistent with the targets, and the sensitivities at the result.
  const auto s = fit_surrogates(def, c.evaluations);
  c.consistent.assign(d, {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(), 0});
  for (const auto& u : candidates) {
    bool ok = true;
    for (std::size_t t = 0; t < def.targets.size() && ok; ++t) {
      if (def.targets[t].reported) continue;
      const auto [m, sd] = s.gp[t].predict(u);
      ok = std::abs(m - def.targets[t].value) <= std::hypot(def.targets[t].tolerance, 2 * sd);
    }
    if (!ok) continue;
    const auto v = values_of(b, u);
    for (std::size_t k = 0; k < d; ++k)
      c.consistent[k].lower = std::min(c.consistent[k].lower, v[k]), c.consistent[k].upper = std::max(c.consistent[k].upper, v[k]),
      ++c.consistent[k].n;
  }
  // The candidates sample the box at a finite resolution: widen by one spacing (in unit space).
  const double spacing = std::pow(static_cast<double>(candidates.size()), -1.0 / static_cast<double>(d));
  for (std::size_t k = 0; k < d; ++k)
    if (c.consistent[k].n > 0) {
      c.consistent[k].lower = fitting::to_value(b[k], std::max(0.0, fitting::to_unit(b[k], c.consistent[k].lower) - spacing));
      c.consistent[k].upper = fitting::to_value(b[k], std::min(1.0, fitting::to_unit(b[k], c.consistent[k].upper) + spacing));
    }
  for (std::size_t k = 0; k < d; ++k)  // the evaluated points that met the targets belong to it too
    for (auto i : c.within_tolerance)
      c.consistent[k].lower = std::min(c.consistent[k].lower, c.evaluations[i].values[k]),
      c.consistent[k].upper = std::max(c.consistent[k].upper, c.evaluations[i].values[k]);
  const auto u0 = units_of(b, best.values);
  for (std::size_t t = 0; t < def.targets.size(); ++t) {
    std::vector<double> row;
    for (std::size_t k = 0; k < d; ++k) {
      auto up = u0, down = u0;
      up[k] = std::min(1.0, u0[k] + 0.05), down[k] = std::max(0.0, u0[k] - 0.05);
      const double r_up = s.gp[t].predict(up).first, r_down = s.gp[t].predict(down).first;
      const double k_up = fitting::to_value(b[k], up[k]), k_down = fitting::to_value(b[k], down[k]);
      row.push_back(r_up > 0 && r_down > 0 && k_up > 0 && k_down > 0 ? std::log(r_up / r_down) / std::log(k_up / k_down) : std::nan(""));
    }
    c.sensitivity[def.targets[t].name] = row;
  }
  c.overrides.clear();
  for (std::size_t k = 0; k < d; ++k)
    for (const auto& key : def.free[k].keys) c.overrides.push_back(fmt::format("{}={}", key, best.values[k]));

  // Confirmation on other seeds (and size).
  if (def.confirm_seeds > 0) {
    const double W = def.confirm_width > 0 ? def.confirm_width : def.width, H = def.confirm_height > 0 ? def.confirm_height : def.height;
    const auto dir = def.out / fmt::format("specimens_{:g}x{:g}mm", W * 1e3, H * 1e3);
    make_specimens(def, dir, def.seeds + 1, def.confirm_seeds, W, H, def.overrides);
    say(def, fmt::format("confirming the best point on seeds {}-{}, {:g} x {:g} mm", def.seeds + 1, def.seeds + def.confirm_seeds,
                         W * 1e3, H * 1e3));
    auto conf = evaluate(def, {best.values}, 0, "confirm", dir, def.seeds + 1, def.confirm_seeds, W, H);
    if (!conf.empty()) c.confirmation = conf.front(), c.confirmed = c.confirmation.ok && c.confirmation.worst <= 1;
  }
  c.wall_seconds = elapsed();
  return c;
}

// ---------------------------------------------------------------- outputs

namespace {

json evaluation_json(const Evaluation& e, const CalibrationDef& def) {
  json values = json::object();
  for (std::size_t k = 0; k < def.free.size(); ++k) values[def.free[k].label()] = e.values[k];
  return {{"index", e.index}, {"kind", e.kind}, {"values", values}, {"responses", e.responses}, {"seed_sd", e.spread},
          {"worst_in_tolerances", e.worst}, {"objective", e.objective}, {"ok", e.ok}, {"error", e.error}};
}

}  // namespace

void write_calibration(const Calibration& c) {
  const auto& def = c.def;
  json targets = json::array();
  for (const auto& t : def.targets)
    targets.push_back({{"name", t.name}, {"value", t.value}, {"tolerance", t.tolerance}, {"reported_only", t.reported}, {"source", t.source}});
  json free = json::array(), consistent = json::object();
  for (std::size_t k = 0; k < def.free.size(); ++k) {
    free.push_back({{"keys", def.free[k].keys}, {"lower", def.free[k].lower}, {"upper", def.free[k].upper},
                    {"log_scale", def.free[k].log_scale}});
    consistent[def.free[k].label()] = {{"lower", c.consistent[k].lower}, {"upper", c.consistent[k].upper},
                                       {"surrogate_points", c.consistent[k].n}};
  }
  json evals = json::array();
  for (const auto& e : c.evaluations) evals.push_back(evaluation_json(e, def));
  const auto& best = c.evaluations.at(*c.best);
  const json doc{{"material", def.material.string()},
                 {"overrides_before", def.overrides},
                 {"targets", targets},
                 {"free", free},
                 {"search", {{"budget", def.budget}, {"used", c.evaluations.size()}, {"seeds", def.seeds},
                             {"specimen_mm", {def.width * 1e3, def.height * 1e3}}, {"confinement", dem::confinement_name(def.confinement)}}},
                 {"result", evaluation_json(best, def)},
                 {"met", c.met},
                 {"calibrated_overrides", c.overrides},
                 {"confirmation", c.confirmation.values.empty() ? json() : evaluation_json(c.confirmation, def)},
                 {"confirmed", c.confirmed},
                 {"consistent_with_targets", consistent},
                 {"within_tolerance", c.within_tolerance},
                 {"sensitivity_dln_response_dln_key", c.sensitivity},
                 {"evaluations", evals},
                 {"wall_time_s", c.wall_seconds}};
  OutputSet out(def.out, true);
  out.add("calibration.json", json_text(doc) + "\n");
  std::string csv = "index,kind,ok";
  for (const auto& k : def.free) csv += "," + k.label();
  for (const auto& t : def.targets) csv += "," + t.name;
  csv += ",worst_in_tolerances,objective\n";
  std::string dat;
  double running = std::numeric_limits<double>::infinity();
  for (const auto& e : c.evaluations) {
    csv += fmt::format("{},{},{}", e.index, e.kind, e.ok ? 1 : 0);
    for (double v : e.values) csv += fmt::format(",{}", v);
    for (const auto& t : def.targets) csv += e.ok ? fmt::format(",{}", e.responses.at(t.name)) : std::string(",");
    csv += e.ok ? fmt::format(",{},{}\n", e.worst, e.objective) : std::string(",,\n");
    if (e.ok) running = std::min(running, e.worst), dat += fmt::format("{} {} {}\n", e.index + 1, e.worst, running);
  }
  out.add("evaluations.csv", csv);
  std::string sens = "target";
  for (const auto& k : def.free) sens += "," + k.label();
  sens += "\n";
  std::string md = "| target \\ d ln(response) / d ln(key) |";
  for (const auto& k : def.free) md += " " + k.label() + " |";
  md += "\n|---|" + std::string() ;
  for (std::size_t k = 0; k < def.free.size(); ++k) md += "---:|";
  md += "\n";
  for (const auto& t : def.targets) {
    sens += t.name, md += "| " + t.name + " |";
    for (double v : c.sensitivity.at(t.name)) sens += fmt::format(",{}", v), md += fmt::format(" {:+.2f} |", v);
    sens += "\n", md += "\n";
  }
  out.add("sensitivity.csv", sens);
  out.add("sensitivity.md", md);
  const bool membrane = def.confinement == dem::Confinement::membrane;
  std::string report = fmt::format("# Calibration of {}\n\n{} of a budget of {} evaluations ({} seed(s), {:g} x {:g} mm specimens{}), "
                                   "{:.0f} s. Best: evaluation {} — targets {}met{}.\n\n",
                                   def.material.string(), c.evaluations.size(), def.budget, def.seeds, def.width * 1e3,
                                   def.height * 1e3, membrane ? ", biaxial tests under the membrane" : "", c.wall_seconds, best.index, c.met ? "" : "not all ",
                                   c.confirmation.values.empty() ? ""
                                   : c.confirmed ? "; confirmed on fresh seeds"
                                                 : "; not confirmed on fresh seeds");
  report += "| target | lab | tolerance | search (best) | confirmation |\n|---|---:|---:|---:|---:|\n";
  for (const auto& t : def.targets)
    report += fmt::format("| {} | {:.4g} | {} | {:.4g} | {} |\n", t.name, t.value,
                          t.reported ? std::string("reported") : fmt::format("± {:.3g}", t.tolerance), best.responses.at(t.name),
                          c.confirmation.ok && !c.confirmation.values.empty() ? fmt::format("{:.4g} ± {:.2g}", c.confirmation.responses.at(t.name), c.confirmation.spread.at(t.name)) : "–");
  report += "\n| free key | lower | upper | result | consistent with the targets |\n|---|---:|---:|---:|---|\n";
  for (std::size_t k = 0; k < def.free.size(); ++k)
    report += fmt::format("| {} | {:.4g} | {:.4g} | {:.4g} | {} |\n", def.free[k].label(), def.free[k].lower,
                          def.free[k].upper, best.values[k],
                          c.consistent[k].lower <= c.consistent[k].upper
                              ? fmt::format("{:.4g} – {:.4g}", c.consistent[k].lower, c.consistent[k].upper)
                              : std::string("none: no vector meets every target"));
  report += "\nSensitivities at the result (elasticities from the surrogate):\n\n" + md +
            fmt::format("\nCalibrated material: `calibrated.toml` (`{}` with {}).\n", def.material.string(), fmt::join(c.overrides, ", "));
  out.add("calibration.md", report);
  out.add("convergence.dat", dat);
  out.add("convergence.gp",
          gnuplot_preamble("convergence.png", 900, 560) + "set xlabel 'DEM evaluation'\n"
          "set ylabel 'worst target error / tolerance'\nset logscale y\nset grid\nset key top right\n"
          "plot 'convergence.dat' u 1:2 w p pt 7 t 'evaluation', '' u 1:3 w steps lw 2 t 'best so far', 1 w l dt 2 t 'tolerance'\n");
  auto overrides = def.overrides;
  overrides.insert(overrides.end(), c.overrides.begin(), c.overrides.end());
  // Shared specimens were packed with the starting material's genesis modulus: the calibrated
  // material keeps it, or run on its own (E_c calibrated) it would pack other specimens.
  const bool per_point = specimens_per_point(def);
  const double packed_with = dem::load_material(def.material, def.overrides).genesis_E_c;
  if (!per_point && dem::load_material(def.material, overrides).genesis_E_c != packed_with)
    overrides.push_back(fmt::format("contacts.genesis_E_c_Pa={}", packed_with));
  out.add("calibrated.toml", fmt::format("# Calibrated by gbmlab dem calibrate from {} ({} evaluations{}).\n# Overrides: {}\n{}", def.material.string(),
                                         c.evaluations.size(), c.confirmed ? ", confirmed on fresh seeds" : "", fmt::join(overrides, ", "),
                                         membrane ? "# Its biaxial tests were confined by the membrane: run them with --confinement membrane.\n" : "") +
                                 dem::material_toml(def.material, overrides));
  out.commit();
}

}  // namespace gbmlab::calibration
