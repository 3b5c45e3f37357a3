#include "dem/lab/material.hpp"

#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include "common/error.hpp"
#include "common/files.hpp"
#include "common/units.hpp"

namespace gbmlab::dem {
namespace {

// One TOML table, read key by key with the file and line in every message.
class Table {
public:
  Table(const toml::table& root, const std::string& name, const std::string& file, std::set<std::string> keys)
      : Table(root[name].as_table(), name, file, std::move(keys)) {}
  // A table inside a table (name: its dotted path, for messages).
  Table(const toml::table* t, const std::string& name, const std::string& file, std::set<std::string> keys)
      : file_(file), name_(name) {
    if (!t) throw_input_error(file, 0, name, "missing table [{}]", name);
    t_ = t;
    for (const auto& [key, node] : *t)
      if (!keys.count(std::string(key.str())))
        throw_input_error(file, node.source().begin.line, name + "." + std::string(key.str()), "unknown key");
  }

  bool has(const std::string& key) const { return bool((*t_)[key]); }
  double number(const std::string& key, std::optional<double> fallback = std::nullopt) const {
    const auto node = (*t_)[key];
    if (!node) {
      if (fallback) return *fallback;
      fail(key, 0, "missing (required)");
    }
    const auto v = node.value<double>();
    if (!v || !std::isfinite(*v)) fail(key, line(node), "must be a finite number");
    return *v;
  }
  double positive(const std::string& key, std::optional<double> fallback = std::nullopt) const {
    const double v = number(key, fallback);
    if (!(v > 0)) fail(key, line((*t_)[key]), fmt::format("must be positive, got {}", v));
    return v;
  }
  bool boolean(const std::string& key, bool fallback) const {
    const auto node = (*t_)[key];
    if (!node) return fallback;
    if (!node.is_boolean()) fail(key, line(node), "must be true or false");  // not 1 or "yes"
    return *node.value<bool>();
  }
  std::string text(const std::string& key, const std::string& fallback) const {
    const auto node = (*t_)[key];
    if (!node) return fallback;
    const auto v = node.value<std::string>();
    if (!v) fail(key, line(node), "must be a string");
    return *v;
  }
  std::vector<double> numbers(const std::string& key) const {
    const auto* a = (*t_)[key].as_array();
    if (!a || a->empty()) fail(key, 0, "must be a non-empty array of numbers");
    std::vector<double> out;
    for (const auto& e : *a) {
      const auto v = e.value<double>();
      if (!v || !(*v > 0)) fail(key, e.source().begin.line, "must hold positive numbers");
      out.push_back(*v);
    }
    return out;
  }
  const toml::table* subtable(const std::string& key) const {
    const auto node = (*t_)[key];
    if (node && !node.is_table()) fail(key, line(node), "must be a table, e.g. { i_deg = 40 }");
    return node.as_table();
  }
  [[noreturn]] void fail(const std::string& key, std::size_t line_no, const std::string& why) const {
    throw_input_error(file_, line_no, name_ + "." + key, why);
  }
  [[noreturn]] void fail(const std::string& key, const std::string& why) const { fail(key, line((*t_)[key]), why); }
  // A modulus or strength within what any rock model needs [Pa]; beyond is a unit slip.
  double pascals(const std::string& key, double lo, double hi, std::optional<double> fallback = std::nullopt) const {
    const double v = number(key, fallback);
    if (!(v >= lo && v <= hi)) fail(key, fmt::format("must lie in [{:g}, {:g}] Pa, got {:g}", lo, hi, v));
    return v;
  }
  // Runs an engine check (InputError naming an engine field) and names this table's key instead.
  template <typename F>
  void check(F&& f, const std::map<std::string, std::string>& keys) const {
    try {
      f();
    } catch (const InputError& e) {
      const auto k = keys.find(e.field());
      const std::string key = k == keys.end() ? e.field() : k->second;
      std::string why = e.what();
      if (const auto at = why.find(e.field() + ": "); at != std::string::npos) why = why.substr(at + e.field().size() + 2);
      fail(key, why);
    }
  }

private:
  static std::size_t line(toml::node_view<const toml::node> n) { return n ? n.node()->source().begin.line : 0; }
  const std::string& file_;
  std::string name_;
  const toml::table* t_ = nullptr;
};

void apply_override(toml::table& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  const auto dot = assignment.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq)
    throw_input_error("", 0, "--set", "expected TABLE.KEY=VALUE, got '{}'", assignment);
  const auto table = assignment.substr(0, dot);
  auto key = assignment.substr(dot + 1, eq - dot - 1);
  toml::table value;
  try {
    value = toml::parse("v = " + assignment.substr(eq + 1));
  } catch (const toml::parse_error& e) {
    throw_input_error("", 0, "--set", "'{}': the value is not TOML ({}); strings need quotes", assignment, e.description());
  }
  auto* t = root[table].as_table();
  if (!t) throw_input_error("", 0, "--set", "'{}': no table [{}] in the material", assignment, table);
  // TABLE.SUB.KEY: into a table inside the table, made when absent (smooth_joint.roughness.i_deg=40).
  for (auto sep = key.find('.'); sep != std::string::npos; sep = key.find('.')) {
    const auto sub = key.substr(0, sep);
    if (!(*t)[sub]) t->insert_or_assign(sub, toml::table{});
    t = (*t)[sub].as_table();
    if (!t) throw_input_error("", 0, "--set", "'{}': {} is not a table", assignment, sub);
    key = key.substr(sep + 1);
  }
  // Native values, so the new node has no source line (messages then name no line of the file).
  const auto* v = value.get("v");
  if (auto text = v->value_exact<std::string>()) t->insert_or_assign(key, *text);
  else if (auto i = v->value_exact<std::int64_t>()) t->insert_or_assign(key, *i);
  else if (auto d = v->value_exact<double>()) t->insert_or_assign(key, *d);
  else if (auto b = v->value_exact<bool>()) t->insert_or_assign(key, *b);
  else if (const auto* a = v->as_array()) t->insert_or_assign(key, *a);
  else if (const auto* sub = v->as_table()) t->insert_or_assign(key, *sub);
  else throw_input_error("", 0, "--set", "'{}': expected a number, string, boolean, array or table", assignment);
}

}  // namespace

MaterialDef parse_material(const std::string& text, const std::string& label, const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, label);
  } catch (const toml::parse_error& e) {
    throw_input_error(label, e.source().begin.line, "", "invalid TOML: {}", e.description());
  }
  for (const auto& o : overrides) apply_override(root, o);
  for (const auto& [key, node] : root) {
    static const std::set<std::string> tables{"particles", "contacts", "parallel_bond", "smooth_joint", "grains", "specimen"};
    if (!tables.count(std::string(key.str())))
      throw_input_error(label, node.source().begin.line, std::string(key.str()), "unknown table");
  }
  MaterialDef m;
  m.file = label;
  if (!overrides.empty()) m.file += fmt::format(" [{}]", fmt::join(overrides, ", "));
  const Table p(root, "particles", label, {"R_min_m", "R_ratio", "density_kg_m3"});
  m.R_min = p.positive("R_min_m");
  m.R_ratio = p.number("R_ratio");
  if (!(m.R_ratio >= 1)) p.fail("R_ratio", 0, "must be at least 1");
  m.density = p.positive("density_kg_m3", 2700.0);

  const Table c(root, "contacts", label, {"E_c_Pa", "genesis_E_c_Pa", "kratio", "mu", "stiffness_convention"});
  m.contact.E_c = c.pascals("E_c_Pa", 1e3, 1e13);
  m.genesis_E_c = c.pascals("genesis_E_c_Pa", 1e3, 1e13, m.contact.E_c);
  m.contact.kratio = c.positive("kratio", 1.0);
  m.contact.mu = c.number("mu", 0.0);
  if (m.contact.mu < 0) c.fail("mu", 0, "must not be negative");
  const auto rule = c.text("stiffness_convention", "pfc4");
  if (rule != "pfc4" && rule != "pfc5") c.fail("stiffness_convention", 0, "must be \"pfc4\" or \"pfc5\"");
  m.convention = rule == "pfc4" ? StiffnessConvention::pfc4 : StiffnessConvention::pfc5;

  const Table b(root, "parallel_bond", label,
                {"E_bar_Pa", "kratio_bar", "lambda", "sigma_c_Pa", "c_Pa", "phi_deg", "beta", "weibull_modulus"});
  m.bond.E_bar = b.pascals("E_bar_Pa", 1e3, 1e13);
  m.bond.kratio = b.positive("kratio_bar", 1.0);
  m.bond.lambda = b.positive("lambda", 1.0);
  m.bond.sigma_c = b.pascals("sigma_c_Pa", 1e-3, 1e11);
  m.bond.cohesion = b.pascals("c_Pa", 1e-3, 1e11);
  m.bond.phi_deg = b.number("phi_deg", 0.0);
  m.bond.beta = b.number("beta", 1.0);
  m.weibull_modulus = b.number("weibull_modulus", 0.0);
  if (m.weibull_modulus != 0 && !(m.weibull_modulus >= 0.5 && m.weibull_modulus <= 1e3))
    b.fail("weibull_modulus", "must lie in [0.5, 1000] (or 0: uniform strengths)");
  // The engine's own checks, now, with this file's keys (not after genesis).
  b.check([&] { ParallelBond::validate({m.contact, m.bond}); },
          {{"E_bar", "E_bar_Pa"}, {"kratio_bar", "kratio_bar"}, {"sigma_c", "sigma_c_Pa"}, {"c", "c_Pa"}});

  const Table j(root, "smooth_joint", label,
                {"stiffness_factor", "sigma_b_Pa", "c_b_Pa", "phi_b_deg", "psi_deg", "mu", "bond_shear", "roughness",
                 "damage_fraction", "aperture_m", "large_strain"});
  m.joint.stiffness_factor = j.positive("stiffness_factor");
  m.joint.sigma_b = j.pascals("sigma_b_Pa", 0, 1e11);
  m.joint.cohesion = j.pascals("c_b_Pa", 0, 1e11);
  m.joint.phi_b_deg = j.number("phi_b_deg");
  m.joint.psi_deg = j.number("psi_deg", 0.0);
  if (j.has("mu")) m.joint.mu = j.number("mu");
  if (m.joint.sigma_b < 0 || m.joint.cohesion < 0) j.fail("sigma_b_Pa", 0, "strengths must not be negative");
  if (!(m.joint.phi_b_deg >= 0 && m.joint.phi_b_deg < 90)) j.fail("phi_b_deg", 0, "must lie in [0, 90)");
  j.check([&] { require_range(m.joint.psi_deg, 0, 89.999, "psi_deg"); }, {});
  if (m.joint.mu && !(*m.joint.mu >= 0 && *m.joint.mu <= 10)) j.fail("mu", "must lie in [0, 10]");
  const auto shear = j.text("bond_shear", "coulomb");
  if (shear != "coulomb" && shear != "constant") j.fail("bond_shear", 0, "must be \"coulomb\" or \"constant\"");
  m.joint.coulomb_bond = shear == "coulomb";
  m.joint.damage_fraction = j.number("damage_fraction", 0.0);
  if (!(m.joint.damage_fraction >= 0 && m.joint.damage_fraction < 1)) j.fail("damage_fraction", "must lie in [0, 1)");
  m.joint.aperture = j.number("aperture_m", 0.0);
  m.joint.large_strain = j.boolean("large_strain", false);
  if (!(m.joint.aperture >= 0 && m.joint.aperture <= 1e-4)) j.fail("aperture_m", "must lie in [0, 1e-4] m");
  if (const auto* rough = j.subtable("roughness")) {  // rough grain boundaries (dem/engine/models/rough_joint.hpp)
    const Table r(rough, "smooth_joint.roughness", label, {"phi_r_deg", "i_deg", "sigma_T_Pa", "u_c_m"});
    RoughnessDef d;
    d.phi_r_deg = r.number("phi_r_deg", m.joint.phi_b_deg);
    d.i_deg = r.number("i_deg");
    d.sigma_T = r.number("sigma_T_Pa", d.sigma_T);
    d.u_c = r.number("u_c_m", 0.0);
    if (m.joint.psi_deg != 0) j.fail("psi_deg", 0, "rough grain boundaries dilate by their i_deg; leave psi_deg out");
    if (m.joint.mu) j.fail("mu", "rough grain boundaries slide at phi_r_deg + i_deg; give phi_r_deg, not mu");
    try {
      validate(d);
    } catch (const InputError& e) {
      r.fail(e.field() == "sigma_T" ? "sigma_T_Pa" : e.field() == "u_c" ? "u_c_m" : e.field(), 0,
             std::string(e.what()).substr(e.field().size() + 2));
    }
    m.joint.roughness = d;
  }

  const Table g(root, "grains", label, {"diameters_m", "fractions", "split"});
  m.grain_diameters = g.numbers("diameters_m");
  m.grain_fractions = g.numbers("fractions");
  if (m.grain_fractions.size() != m.grain_diameters.size()) g.fail("fractions", 0, "one fraction per diameter");
  double sum = 0;
  for (double f : m.grain_fractions) sum += f;
  if (std::abs(sum - 1) > 1e-9) g.fail("fractions", 0, fmt::format("must sum to 1, got {}", sum));
  const auto split = g.text("split", "number");
  if (split != "number" && split != "area") g.fail("split", 0, "must be \"number\" or \"area\"");
  m.split_by_number = split == "number";

  const Table s(root, "specimen", label, {"width_m", "height_m"});
  m.width = s.positive("width_m");
  m.height = s.positive("height_m");
  for (double d : m.grain_diameters)
    if (d < 2 * m.R_max()) g.fail("diameters_m", 0, "grains must be larger than the largest particle");
  return m;
}

std::string material_toml(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  const auto text = read_file(path);
  toml::table root;
  try {
    root = toml::parse(text, path.string());
  } catch (const toml::parse_error& e) {
    throw_input_error(path.string(), e.source().begin.line, "", "invalid TOML: {}", e.description());
  }
  for (const auto& o : overrides) apply_override(root, o);
  std::ostringstream out;
  out << root << "\n";
  return out.str();
}

std::optional<double> material_number(const std::filesystem::path& path, const std::vector<std::string>& overrides,
                                      const std::string& key) {
  const auto root = toml::parse(material_toml(path, overrides), path.string());
  return root.at_path(key).value<double>();
}

MaterialDef load_material(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  return parse_material(read_file(path), path.string(), overrides);
}

JointDef grain_boundary_joint(const MaterialDef& m, double R_A, double R_B, double thickness, double nx, double ny) {
  const JointInheritance from{m.joint.stiffness_factor, m.contact.E_c, m.contact.kratio, m.bond.E_bar, m.bond.kratio,
                              m.convention};
  JointDef d;
  d.nx = nx, d.ny = ny;
  std::tie(d.kn, d.ks) = inherited_joint_stiffness(from, m.bond.lambda, R_A, R_B, thickness);
  d.sigma_b = m.joint.sigma_b;
  d.cohesion = m.joint.cohesion;
  d.phi_b_deg = m.joint.coulomb_bond ? m.joint.phi_b_deg : 0.0;
  d.mu = m.joint.mu.value_or(std::tan(rad(m.joint.phi_b_deg)));  // default: Bahrani et al.'s one angle
  d.psi_deg = m.joint.psi_deg;
  d.lambda = m.bond.lambda;
  d.large_strain = m.joint.large_strain;
  return d;
}

}  // namespace gbmlab::dem
