#include "dem/engine/scene.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/csv.hpp"
#include "common/error.hpp"
#include "common/files.hpp"
#include "common/output_files.hpp"
#include "dem/engine/step.hpp"

namespace gbmlab::dem {
namespace {

using nlohmann::json;

// Reads one JSON object with a path for messages, refusing keys it does not know (a typo must
// not silently fall back to a default).
class Fields {
public:
  Fields(const json& j, std::string path, const std::string& file, std::set<std::string> allowed)
      : j_(j), path_(std::move(path)), file_(file) {
    if (!j.is_object()) fail("", "must be a JSON object");
    for (const auto& [key, value] : j.items())
      if (!allowed.count(key)) fail(key, "unknown key");
  }

  bool has(const char* key) const { return j_.contains(key); }

  double number(const char* key) const {
    if (!has(key)) fail(key, "missing (required)");
    const auto& v = j_.at(key);
    if (!v.is_number()) fail(key, "must be a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(key, "must be finite");
    return d;
  }
  double number(const char* key, double fallback) const { return has(key) ? number(key) : fallback; }
  std::optional<double> optional_number(const char* key) const {
    return has(key) ? std::optional<double>(number(key)) : std::nullopt;
  }
  std::int64_t integer(const char* key) const {
    const double d = number(key);
    if (d != std::floor(d) || std::abs(d) > 9e15) fail(key, "must be an integer");
    return static_cast<std::int64_t>(d);
  }
  bool boolean(const char* key, bool fallback) const {
    if (!has(key)) return fallback;
    if (!j_.at(key).is_boolean()) fail(key, "must be true or false");
    return j_.at(key).get<bool>();
  }
  std::string text(const char* key, const std::string& fallback) const {
    if (!has(key)) return fallback;
    if (!j_.at(key).is_string()) fail(key, "must be a string");
    return j_.at(key).get<std::string>();
  }
  std::pair<double, double> pair(const char* key) const {
    if (!has(key)) fail(key, "missing (required)");
    const auto& v = j_.at(key);
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number()) fail(key, "must be [number, number]");
    const double a = v[0].get<double>(), b = v[1].get<double>();
    if (!std::isfinite(a) || !std::isfinite(b)) fail(key, "must be finite");
    return {a, b};
  }
  const json& array(const char* key) const {
    static const json empty = json::array();
    if (!has(key)) return empty;
    if (!j_.at(key).is_array()) fail(key, "must be an array");
    return j_.at(key);
  }
  std::string path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    throw_input_error(file_, 0, key.empty() ? path_ : path(key), why);
  }

  // Runs a builder and puts this object's path in front of the field it names.
  template <typename F>
  auto within(F&& f) const {
    try {
      return f();
    } catch (const InputError& e) {
      if (!e.file().empty()) throw;  // already located by this reader
      throw_input_error(file_, 0, e.field().empty() ? path_ : path(e.field()), std::string(strip(e.what(), e.field())));
    }
  }

private:
  static std::string_view strip(std::string_view what, const std::string& field) {
    if (!field.empty() && what.rfind(field + ": ", 0) == 0) what.remove_prefix(field.size() + 2);
    return what;
  }
  const json& j_;
  std::string path_;
  const std::string& file_;
};

const std::set<std::string> kLinearKeys = {"E_c", "kn", "ks", "kratio", "mu", "lin_mode"};

LinearDef linear_def(const Fields& f, bool incremental_default) {
  LinearDef d;
  d.kn = f.optional_number("kn");
  d.ks = f.optional_number("ks");
  if (d.kn.has_value() != d.ks.has_value()) f.fail(d.kn ? "ks" : "kn", "give kn and ks together (or E_c and kratio)");
  if (d.kn && !(*d.kn > 0)) f.fail("kn", "must be positive");
  if (d.ks && *d.ks < 0) f.fail("ks", "must not be negative");
  if (!d.kn) d.E_c = f.number("E_c");
  if (!d.kn && !(d.E_c > 0)) f.fail("E_c", "must be positive");
  d.kratio = f.number("kratio", 1.0);
  if (!(d.kratio > 0)) f.fail("kratio", "must be positive");
  d.mu = f.number("mu", 0.0);
  if (d.mu < 0) f.fail("mu", "must not be negative");
  const auto mode = f.text("lin_mode", incremental_default ? "incremental" : "absolute");
  if (mode != "absolute" && mode != "incremental") f.fail("lin_mode", "must be \"absolute\" or \"incremental\"");
  d.incremental = mode == "incremental";
  return d;
}

// The keys each contact model takes besides i, j and model.
const std::map<std::string, std::set<std::string>>& model_keys() {
  static const std::set<std::string> joint{"normal", "kn", "ks", "inherit", "sigma_b", "c_b", "phi_b_deg", "lambda", "bonded",
                                          "aperture", "large_strain"};
  static const std::map<std::string, std::set<std::string>> keys = [] {
    std::map<std::string, std::set<std::string>> k;
    k["linear"] = kLinearKeys;
    k["parallel_bond"] = kLinearKeys;
    k["parallel_bond"].insert({"E_bar", "kratio_bar", "sigma_c", "c", "phi_deg", "lambda", "beta"});
    k["smooth_joint"] = joint;
    k["smooth_joint"].insert({"mu", "psi_deg"});
    k["rough_joint"] = joint;
    k["rough_joint"].insert({"phi_r_deg", "i_deg", "sigma_T", "u_c"});
    return k;
  }();
  return keys;
}

JointDef joint_def(const Fields& f, const json& j, const Scene& s, std::uint32_t i, std::uint32_t jj) {
  JointDef d;
  std::tie(d.nx, d.ny) = f.pair("normal");
  d.lambda = f.number("lambda", 1.0);
  if (f.has("inherit")) {
    // Stiffness of the linear contact + parallel bond this joint replaces (Bahrani et al. 3.4).
    if (f.has("kn") || f.has("ks")) f.fail("inherit", "give either kn and ks or inherit, not both");
    const Fields h(j.at("inherit"), f.path("inherit"), s.file, {"factor", "E_c", "kratio", "E_bar", "kratio_bar"});
    JointInheritance from;
    from.factor = h.number("factor", 1.0), from.kratio = h.number("kratio", 1.0);
    from.kratio_bar = h.number("kratio_bar", 1.0);
    if (!(from.factor > 0) || !(from.kratio > 0) || !(from.kratio_bar > 0))
      h.fail("", "factor, kratio and kratio_bar must be positive");
    from.E_c = h.number("E_c"), from.E_bar = h.number("E_bar");
    from.convention = s.world.def.stiffness_convention;
    std::tie(d.kn, d.ks) = inherited_joint_stiffness(from, d.lambda, s.world.particles.radius[i],
                                                     s.world.particles.radius[jj], s.world.def.thickness);
  } else {
    d.kn = f.number("kn");
    d.ks = f.number("ks");
  }
  d.sigma_b = f.number("sigma_b", 0.0);
  d.cohesion = f.number("c_b", 0.0);
  d.phi_b_deg = f.number("phi_b_deg", 0.0);
  d.bonded = f.boolean("bonded", true);
  d.aperture = f.number("aperture", 0.0);
  d.large_strain = f.boolean("large_strain", false);
  return d;
}

void add_contact(Scene& s, const json& j, std::size_t index) {
  const auto where = fmt::format("contacts[{}]", index);
  const std::string model = j.is_object() && j.contains("model") && j.at("model").is_string() ? j.at("model").get<std::string>() : "";
  const auto known = model_keys().find(model);
  if (known == model_keys().end())
    Fields(j, where, s.file, {"i", "j", "model"}).fail("model", "must be \"linear\", \"parallel_bond\", \"smooth_joint\" or \"rough_joint\"");
  auto keys = known->second;
  keys.insert({"i", "j", "model"});
  const Fields f(j, where, s.file, keys);
  const auto n = static_cast<double>(s.world.particles.size());
  auto particle = [&](const char* key) {
    const auto v = f.integer(key);
    if (v < 0 || static_cast<double>(v) >= n) f.fail(key, fmt::format("no particle {} ({} particles)", v, n));
    return static_cast<std::uint32_t>(v);
  };
  const auto i = particle("i"), jj = particle("j");
  if (model == "linear") {
    const auto lin = linear_def(f, false);
    f.within([&] { return add_contact<Linear>(s.world, i, jj, lin); });
  } else if (model == "parallel_bond") {
    const auto lin = linear_def(f, true);
    BondDef b;
    b.E_bar = f.number("E_bar");
    b.kratio = f.number("kratio_bar", 1.0);
    b.sigma_c = f.number("sigma_c");
    b.cohesion = f.number("c");
    b.phi_deg = f.number("phi_deg", 0.0);
    b.lambda = f.number("lambda", 1.0);
    b.beta = f.number("beta", 1.0);
    f.within([&] { return add_contact<ParallelBond>(s.world, i, jj, {lin, b}); });
  } else if (model == "smooth_joint") {
    auto d = joint_def(f, j, s, i, jj);
    d.psi_deg = f.number("psi_deg", 0.0);
    d.mu = f.optional_number("mu");
    f.within([&] { return add_contact<SmoothJoint>(s.world, i, jj, d); });
  } else {
    RoughJointDef d{joint_def(f, j, s, i, jj), {}};
    d.roughness.phi_r_deg = f.number("phi_r_deg");
    d.roughness.i_deg = f.number("i_deg");
    d.roughness.sigma_T = f.number("sigma_T", d.roughness.sigma_T);
    d.roughness.u_c = f.number("u_c", 0.0);
    f.within([&] { return add_contact<RoughJoint>(s.world, i, jj, d); });
  }
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& label) {
  Scene s;
  s.file = label;
  json root;
  // A key given twice in one object is an error (nlohmann keeps the last one silently).
  std::vector<std::set<std::string>> keys;
  std::string duplicate;
  auto check_keys = [&](int, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) keys.emplace_back();
    else if (event == json::parse_event_t::object_end && !keys.empty()) keys.pop_back();
    else if (event == json::parse_event_t::key && !keys.empty() && !keys.back().insert(parsed.get<std::string>()).second)
      duplicate = parsed.get<std::string>();
    return duplicate.empty();
  };
  try {
    root = json::parse(text, check_keys);
  } catch (const json::parse_error& e) {
    const auto upto = text.substr(0, std::min<std::size_t>(e.byte, text.size()));
    const auto line = static_cast<std::size_t>(std::count(upto.begin(), upto.end(), '\n')) + 1;
    throw_input_error(label, line, "", "invalid JSON: {}", e.what());
  } catch (const json::exception& e) {  // e.g. a number too large for a double
    throw_input_error(label, 0, "", "invalid JSON: {}", e.what());
  }
  if (!duplicate.empty()) throw_input_error(label, 0, duplicate, "given twice in one object");
  const Fields top(root, "", s.file,
                   {"thickness_m", "damping", "dt_s", "safety_factor", "skin_m", "density_scaling", "steps", "output_every",
                    "stiffness_convention", "new_contacts", "particles", "contacts", "walls"});
  auto& d = s.world.def;
  d.thickness = top.number("thickness_m", 1.0);
  d.damping = top.number("damping", 0.7);
  d.dt = top.optional_number("dt_s");
  d.safety_factor = top.number("safety_factor", 0.8);
  d.skin = top.number("skin_m", 0.0);
  d.density_scaling = top.boolean("density_scaling", false);
  const auto rule = top.text("stiffness_convention", "pfc4");
  if (rule != "pfc4" && rule != "pfc5") top.fail("stiffness_convention", "must be \"pfc4\" or \"pfc5\"");
  d.stiffness_convention = rule == "pfc4" ? StiffnessConvention::pfc4 : StiffnessConvention::pfc5;
  s.steps = top.integer("steps");
  if (s.steps < 0) top.fail("steps", "must not be negative");
  s.output_every = top.has("output_every") ? top.integer("output_every") : std::max<std::int64_t>(1, s.steps / 100);
  if (s.output_every < 1) top.fail("output_every", "must be at least 1");
  // history.csv grows by a row per output step: refuse what no disk should take.
  const double rows = static_cast<double>(s.steps) / static_cast<double>(s.output_every);
  if (rows > 2e7)
    top.fail("output_every", fmt::format("{} steps every {} would write {:.3g} history rows (about {:.3g} GB); write less often",
                                         s.steps, s.output_every, rows, rows * 150e-9));
  if (top.has("new_contacts")) d.new_contacts = linear_def(Fields(root.at("new_contacts"), "new_contacts", s.file, kLinearKeys), false);

  const auto& particles = top.array("particles");
  if (particles.empty()) top.fail("particles", "a scene needs at least one particle");
  for (std::size_t k = 0; k < particles.size(); ++k) {
    const Fields f(particles[k], fmt::format("particles[{}]", k), s.file,
                   {"x", "y", "r", "density", "vx", "vy", "omega", "fixed", "velocity", "force"});
    const auto id = f.within([&] { return add_particle(s.world, f.number("x"), f.number("y"), f.number("r"), f.number("density", 2700.0)); });
    f.within([&] { set_velocity(s.world, id, f.number("vx", 0.0), f.number("vy", 0.0), f.number("omega", 0.0)); return 0; });
    if (f.boolean("fixed", false)) {
      if (f.has("velocity")) f.fail("velocity", "a fixed particle cannot also have a prescribed velocity");
      fix_particle(s.world, id);
    }
    if (f.has("velocity")) {
      const auto v = f.pair("velocity");
      f.within([&] { prescribe_velocity(s.world, id, v.first, v.second, f.number("omega", 0.0)); return 0; });
    }
    if (f.has("force")) {
      const auto force = f.pair("force");
      f.within([&] { apply_force(s.world, id, force.first, force.second); return 0; });
    }
  }
  const auto& contacts = top.array("contacts");
  for (std::size_t k = 0; k < contacts.size(); ++k) add_contact(s, contacts[k], k);
  const auto& walls = top.array("walls");
  for (std::size_t k = 0; k < walls.size(); ++k) {
    const Fields f(walls[k], fmt::format("walls[{}]", k), s.file, {"p0", "p1", "velocity", "kn", "ks", "mu"});
    const auto p0 = f.pair("p0"), p1 = f.pair("p1");
    const auto v = f.has("velocity") ? f.pair("velocity") : std::pair{0.0, 0.0};
    f.within([&] {
      return add_wall(s.world, p0.first, p0.second, p1.first, p1.second, v.first, v.second, f.number("kn"),
                      f.number("ks", 0.0), f.number("mu", 0.0));
    });
  }
  // Settings and timestep are checked now (naming the field), not at the first step.
  top.within([&] {
    prepare(s.world);
    return 0;
  });
  return s;
}

Scene load_scene(const std::filesystem::path& path) {
  return parse_scene(read_file(path), path.string());
}

std::vector<std::string> scene_output_files() { return {"particles.csv", "contacts.csv", "events.csv", "history.csv"}; }

namespace {

const char* state_name(const ContactStore& c, std::size_t k) {
  switch (c.bond[k]) {
    case BondState::intact: return "bonded";
    case BondState::broken_tension: return "broken_tension";
    case BondState::broken_shear: return "broken_shear";
    case BondState::none: break;
  }
  return model_kind(c.model[k]) == ContactKind::joint ? "unbonded" : "active";
}

std::string event_line(const BreakEvent& e) {
  return csv_line({std::to_string(e.step), csv_number(e.time), std::to_string(e.i), std::to_string(e.j),
                   model_name(e.model), e.mode == BreakMode::tension ? "tension" : "shear", csv_number(e.Fn),
                   csv_number(e.Fs), csv_number(e.M)});
}

std::string history_header(const World& w) {
  std::vector<std::string> cols{"step", "time_s", "kinetic_J", "strain_J", "dt_s", "breaks"};
  for (std::size_t k = 0; k < w.walls.size(); ++k) {
    cols.push_back(fmt::format("wall{}_fx_N", k));
    cols.push_back(fmt::format("wall{}_fy_N", k));
  }
  return csv_line(cols);
}

std::string history_line(const World& w) {
  const auto e = energy(w);
  std::vector<std::string> cells{std::to_string(w.step), csv_number(w.time), csv_number(e.kinetic),
                                 csv_number(e.strain), csv_number(w.dt), std::to_string(w.events.size())};
  for (std::size_t k = 0; k < w.walls.size(); ++k) {
    cells.push_back(csv_number(w.walls.fx[k]));
    cells.push_back(csv_number(w.walls.fy[k]));
  }
  return csv_line(cells);
}

}  // namespace

std::string particles_csv(const World& w) {
  const auto& p = w.particles;
  std::string out = csv_line({"id", "x_m", "y_m", "vx_m_s", "vy_m_s", "omega_rad_s", "fx_N", "fy_N", "moment_Nm", "r_m"});
  for (std::size_t q = 0; q < p.size(); ++q)
    out += csv_line({std::to_string(q), csv_number(p.x[q]), csv_number(p.y[q]), csv_number(p.vx[q]),
                     csv_number(p.vy[q]), csv_number(p.w[q]), csv_number(p.fx[q]), csv_number(p.fy[q]),
                     csv_number(p.m[q]), csv_number(p.radius[q])});
  return out;
}

std::string contacts_csv(const World& w) {
  const auto& c = w.contacts;
  std::string out = csv_line({"i", "j", "model", "state", "Fn_N", "Fs_N", "M_Nm"});
  for (std::size_t k = 0; k < c.size(); ++k) {
    // Linear candidates that are not touching carry nothing: left out.
    if (c.model[k] == model_id<Linear> && c.Fn[k] == 0 && c.Fs[k] == 0) continue;
    const auto s = c.state(k);
    out += csv_line({std::to_string(c.i[k]), std::to_string(c.j[k]), model_name(c.model[k]), state_name(c, k),
                     csv_number(c.Fn[k] + s.bond_Fn), csv_number(c.Fs[k] + s.bond_Fs), csv_number(s.bond_M)});
  }
  return out;
}

double history_bytes_estimate(const Scene& scene) {
  const double rows = 2 + static_cast<double>(scene.steps) / static_cast<double>(scene.output_every);
  return rows * 24.0 * static_cast<double>(6 + 2 * scene.world.walls.size());
}

SceneResult run_scene(Scene& scene, const std::filesystem::path& dir, bool force,
                      const std::function<void(const SceneProgress&)>& progress, const std::atomic<bool>* stop) {
  OutputSet finals(dir, force);
  for (const auto& name : scene_output_files()) finals.reserve(name);
  finals.check_writable();
  const double history_bytes = history_bytes_estimate(scene);
  if (const auto free = available_disk_bytes(dir); free && history_bytes > static_cast<double>(*free))
    throw_input_error(scene.file, 0, "output_every",
                      "{} steps every {} would write about {:.3g} GB of history; {} has {:.3g} GB free: write less often",
                      scene.steps, scene.output_every, history_bytes * 1e-9, dir.string(), static_cast<double>(*free) * 1e-9);
  make_output_folder(dir);

  auto& w = scene.world;
  if (!w.ready) prepare(w);
  std::ofstream history(dir / "history.csv", std::ios::trunc), events(dir / "events.csv", std::ios::trunc);
  if (!history || !events) throw_input_error(dir.string(), 0, "", "cannot write history.csv / events.csv");
  history << history_header(w) << history_line(w) << std::flush;
  events << csv_line({"step", "time_s", "i", "j", "model", "mode", "Fn_N", "Fs_N", "M_Nm"}) << std::flush;

  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto last_report = start;
  std::size_t events_written = 0;
  std::int64_t history_written = w.step;
  SceneResult result;
  const std::int64_t first = w.step, last = first + scene.steps;
  while (w.step < last) {
    if (stop && stop->load(std::memory_order_relaxed)) {
      result.interrupted = true;
      break;
    }
    step(w);
    const bool output = (w.step - first) % scene.output_every == 0 || w.step == last;
    if (output || w.events.size() != events_written) {
      for (; events_written < w.events.size(); ++events_written) events << event_line(w.events[events_written]);
      if (output) history << history_line(w), history_written = w.step;
      history.flush();
      events.flush();
    }
    if (progress && (w.step & 255) == 0 && clock::now() - last_report > std::chrono::seconds(2)) {
      last_report = clock::now();
      progress({w.step - first, scene.steps, w.time, energy(w).kinetic,
                std::chrono::duration<double>(last_report - start).count()});
    }
  }
  if (result.interrupted && history_written != w.step) history << history_line(w);
  history.flush();
  result.steps_done = w.step - first;
  result.wall_seconds = std::chrono::duration<double>(clock::now() - start).count();
  write_file_atomic(dir / "particles.csv", particles_csv(w));
  write_file_atomic(dir / "contacts.csv", contacts_csv(w));
  return result;
}

}  // namespace gbmlab::dem
