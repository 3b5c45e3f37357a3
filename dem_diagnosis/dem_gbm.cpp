#include "dem_diagnosis/dem_gbm.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <ranges>
#include <set>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "common/error.hpp"
#include "common/files.hpp"
#include "dem/lab/lab_output.hpp"
#include "dem/lab/material.hpp"
#include "fitting/design.hpp"
#include "fitting/roots.hpp"

namespace gbmlab::dem_diagnosis {
namespace fs = std::filesystem;
using calibration::FreeKey;

namespace {

// A key's value <-> its fit coordinate (log10 for log-scaled keys: Ceres steps in decades).
double to_fit(const FreeKey& k, double v) { return k.log_scale ? std::log10(v) : v; }
double from_fit(const FreeKey& k, double p) { return k.log_scale ? std::pow(10.0, p) : p; }
fitting::DesignBound bound_of(const FreeKey& k) { return {k.lower, k.upper, k.log_scale}; }

FreeKey key(std::string name, double lower, double upper, bool log_scale = false) {
  FreeKey k;
  k.keys = {std::move(name)};
  k.lower = lower, k.upper = upper, k.log_scale = log_scale;
  return k;
}

// Coefficient of variation of Weibull factors of modulus m: sqrt(G(1 + 2/m) / G(1 + 1/m)^2 - 1).
double weibull_cv(double m) { return std::sqrt(std::tgamma(1 + 2 / m) / std::pow(std::tgamma(1 + 1 / m), 2) - 1); }

double weibull_modulus_for_cv(double cv) {
  if (cv <= weibull_cv(1000)) return cv <= 0 ? 0 : 1000;
  const auto r = fitting::find_root([cv](double log_m) { return weibull_cv(std::exp(log_m)) - cv; }, std::log(0.5), std::log(1000.0));
  return std::exp(r.x);
}

std::string group_of(const std::string& response) {
  if (response == "sigma_t_MPa") return "tension";
  if (response == "UCS_MPa") return "ucs";
  return "triaxial";
}

std::size_t design_size(std::size_t d) { return std::max<std::size_t>(2 * d + 2, 6); }

// Common random numbers: run `run` (a folder under out/runs/) on the null model's packings, copied
// once they exist.
void share_null_specimens(const fs::path& out, const std::string& run) {
  const auto from = out / "runs" / "null" / "specimens", to = out / "runs" / run / "specimens";
  if (!fs::exists(from)) return;
  fs::create_directories(to);
  for (const auto& seed : fs::directory_iterator(from))  // per seed: another seed set adds its own
    if (!fs::exists(to / seed.path().filename())) fs::copy(seed.path(), to / seed.path().filename(), fs::copy_options::recursive);
}

// The rows whose gap is the confined range's.
bool confined(const fitting::Observation& o, double threshold_MPa) { return o.group == "triaxial" && o.x > threshold_MPa; }

}  // namespace

std::vector<std::string> effect_names() {
  return {"boundary_roughness", "boundary_friction", "boundary_damage", "boundary_opening", "boundary_closure",
          "grain_size", "grain_heterogeneity"};
}

std::vector<DemEffect> dem_effects(const fs::path& material, const std::vector<std::string>& overrides,
                                   const std::vector<std::string>& names) {
  const auto m = dem::load_material(material, overrides);
  const auto all = effect_names();
  for (const auto& n : names)
    if (std::find(all.begin(), all.end(), n) == all.end())
      throw_input_error("", 0, "--effects", "'{}' is not in the dem-gbm catalogue ({})", n, fmt::join(all, ", "));
  // By default every effect but grain_size, boundary_opening and boundary_closure, which are tried
  // when asked for. grain_size's points cannot share specimens (new grains at every point), so its
  // surrogate follows the packings' scatter and names itself on data with no effect (2 of 5 such
  // trials, reports/dem_diagnosis/trials/). boundary_opening at a zero aperture is boundary_damage,
  // and boundary_closure holds both and boundary_friction: by default they would split the trials'
  // namings between them.
  const auto opt_in = [](const std::string& n) {
    return n == "grain_size" || n == "boundary_opening" || n == "boundary_closure";
  };
  const auto wanted = [&](const std::string& n) {
    return names.empty() ? !opt_in(n) : std::find(names.begin(), names.end(), n) != names.end();
  };
  auto refuse = [&](const std::string& effect, const std::string& why) {
    throw_input_error(m.file, 0, "--effects", "{} cannot apply to this material: {}", effect, why);
  };
  std::vector<DemEffect> out;
  const double phi_b = m.joint.phi_b_deg;
  // Shared by the effects that raise phi_b (friction, closure) and that open boundaries (opening, closure).
  const auto raised_friction = [&](const std::string& effect, bool with_first) -> DemEffectParameter {
    if (m.joint.roughness) refuse(effect, "rough boundaries slide at phi_r + i, not phi_b");
    const double upper = std::min(phi_b + 45, 85.0);
    if (upper - phi_b < 5) refuse(effect, fmt::format("phi_b = {} deg leaves no room above it", phi_b));
    return {key("smooth_joint.phi_b_deg", phi_b, upper), "phi_b_deg", "deg", phi_b, with_first};
  };
  const auto refuse_open = [&](const std::string& effect) {
    if (m.joint.damage_fraction > 0 || m.joint.aperture > 0)
      refuse(effect, "smooth_joint.damage_fraction or aperture_m is set already");
  };
  if (wanted("boundary_roughness")) {
    if (m.joint.roughness) refuse("boundary_roughness", "its grain boundaries are rough already (smooth_joint.roughness)");
    if (m.joint.psi_deg != 0) refuse("boundary_roughness", "rough boundaries dilate by i; the material sets psi_deg");
    const double i_max = std::min(45.0, 89.0 - phi_b);
    if (i_max < 5) refuse("boundary_roughness", fmt::format("phi_b = {} deg leaves no room for an asperity angle", phi_b));
    out.push_back({"boundary_roughness", "rough grain boundaries: Patton's phi_r + i below sigma_T, sheared through above it",
                   "unbonded boundaries slide at phi_b + i and open by tan i per unit slip while the normal stress is "
                   "below sigma_T; above it the asperities are sheared and the boundary slides at phi_b with the "
                   "asperities' cohesion",
                   {{key("smooth_joint.roughness.i_deg", 0, i_max), "i_deg", "deg", 0},
                    {key("smooth_joint.roughness.sigma_T_Pa", 1e7, 1e9, true), "log10_sigma_T_Pa", "log10 Pa", 9}}});
  }
  if (wanted("boundary_friction"))
    out.push_back({"boundary_friction", "an apparent grain-boundary friction angle above the base (Bahrani et al.'s 75 deg)",
                   "the grain boundaries' bonded shear strength and unbonded sliding both follow a higher friction angle",
                   {raised_friction("boundary_friction", false)}});
  if (wanted("boundary_damage")) {
    if (m.joint.damage_fraction > 0) refuse("boundary_damage", "smooth_joint.damage_fraction is set already");
    out.push_back({"boundary_damage", "grain boundaries broken before the test (heating damage)",
                   "a fraction of the grain boundaries carries no bond from the start: the specimen is weaker in "
                   "tension and unconfined, less so once confinement closes the broken boundaries",
                   {{key("smooth_joint.damage_fraction", 0, 0.8), "damage_fraction", "-", 0}}});
  }
  if (wanted("boundary_opening")) {
    refuse_open("boundary_opening");
    out.push_back({"boundary_opening", "grain boundaries the heating left broken and open (an aperture to close)",
                   "a fraction of the grain boundaries starts unbonded and open: they carry nothing until closed, so "
                   "the specimen is soft and weak unconfined, while confinement closes them and their friction acts",
                   {{key("smooth_joint.damage_fraction", 0, 0.8), "open_fraction", "-", 0},
                    {key("smooth_joint.aperture_m", 0, 4e-6), "aperture_m", "m", 0, true}}});
  }
  if (wanted("boundary_closure")) {
    refuse_open("boundary_closure");
    // Neither half alone: friction lifts the UCS with the confined rows, opening lowers them all
    // (reports/dem_diagnosis/, 2026-12-24). Together the open share sets the UCS and the friction
    // the confined rows. Gaps above ~2 um close only beyond ~160 MPa here, in no test.
    out.push_back({"boundary_closure",
                   "grain boundaries the heating opened, which confinement closes onto rough faces (open share, "
                   "aperture, their friction once closed)",
                   "a fraction of the grain boundaries starts unbonded and open: unconfined they carry nothing, so "
                   "the specimen is soft and weak; confinement closes them and their faces interlock, sliding at a "
                   "friction angle above the base (the paper's phi_r + i)",
                   {{key("smooth_joint.damage_fraction", 0, 0.9), "open_fraction", "-", 0},
                    {key("smooth_joint.aperture_m", 0, 2e-6), "aperture_m", "m", 0, true},
                    raised_friction("boundary_closure", true)}});
  }
  if (wanted("grain_size")) {
    if (m.grain_diameters.size() != 2) refuse("grain_size", "it needs exactly two grain diameters");
    auto k = key("grains.fractions", 0.1, 0.9);
    k.assign = [](double f) { return std::vector<std::string>{fmt::format("grains.fractions=[{}, {}]", f, 1 - f)}; };
    out.push_back({"grain_size", "the split between the two grain sizes",
                   fmt::format("the {} fraction of the smaller grains changes how many boundaries a crack path meets",
                               m.split_by_number ? "number" : "area"),
                   {{k, "small_grain_fraction", "-", m.grain_fractions.front()}}});
  }
  if (wanted("grain_heterogeneity")) {
    if (m.weibull_modulus > 0) refuse("grain_heterogeneity", "parallel_bond.weibull_modulus is set already");
    auto k = key("parallel_bond.weibull_modulus", 0, 0.6);
    k.assign = [](double cv) {
      return std::vector<std::string>{fmt::format("parallel_bond.weibull_modulus={}", weibull_modulus_for_cv(cv))};
    };
    out.push_back({"grain_heterogeneity", "spread of the intra-grain bond strengths (a Weibull modulus)",
                   "weak bonds inside grains break first and scatter the damage through the grains",
                   {{k, "bond_strength_cv", "-", 0}}});
  }
  return out;
}

std::string response_name(const fitting::Observation& o) {
  if (o.group == "tension") return "sigma_t_MPa";
  if (o.group == "ucs") return "UCS_MPa";
  return fmt::format("sigma1_MPa@{:g}", o.x);
}

std::size_t minimum_budget(std::size_t base_keys, const std::vector<DemEffect>& effects) {
  std::size_t n = design_size(base_keys);
  for (const auto& e : effects) n += design_size(base_keys + e.parameters.size());
  return n;
}

// ---------------------------------------------------------------- the model

struct DemGbmModel::Subspace {
  std::vector<std::size_t> active;       // effect indices
  std::vector<std::size_t> dims;         // their positions in the parameter vector (base first)
  std::vector<FreeKey> keys;             // per dim
  calibration::CalibrationDef cal;
  std::vector<calibration::Evaluation> evaluations;
  std::vector<calibration::Evaluation> learned;  // fitted points the DEM ran (learn()), after the design's
  std::vector<std::vector<double>> trained_u;   // unit coordinates of every training point
  std::vector<std::map<std::string, double>> trained_y;
  std::vector<fitting::GaussianProcess> gp;     // per response
  std::string name;
  std::vector<calibration::Evaluation> scatter;  // the null's: the material as given, one per scatter seed
  // The null's: per response, its value on every packing of the material as given (the model's
  // seeds at the design's first point, then the scatter seeds that ran).
  std::map<std::string, std::vector<double>> packings;
};

DemGbmModel::DemGbmModel(DemModelDef def) : def_(std::move(def)) {
  if (def_.free.empty()) throw_input_error("", 0, "--free", "no free base key: the null model needs its refitted parameters");
  if (def_.seeds < 2)
    throw_input_error("", 0, "--seeds", "at least 2: the seed-to-seed scatter (the noise of a simulated response) is estimated from them");
  if (def_.seeds + def_.scatter_seeds < 4)
    throw_input_error("", 0, "--scatter-seeds", "{} packings with the model's {} seeds: at least 4 are needed to estimate their scatter",
                      def_.seeds + def_.scatter_seeds, def_.seeds);
  if (def_.responses.empty()) throw_input_error("", 0, "--measured", "no response to simulate");
  effects_ = dem_effects(def_.material, def_.overrides, def_.effects);
  if (effects_.empty()) throw_input_error("", 0, "--effects", "no candidate effect");
  for (const auto& k : def_.free) {
    const auto v = dem::material_number(def_.material, def_.overrides, k.keys.front());
    if (!v) throw_input_error(def_.material.string(), 0, k.keys.front(), "a free key must be set in the material (its starting value)");
    if (*v < k.lower || *v > k.upper)
      throw_input_error(def_.material.string(), 0, k.keys.front(), "the material's {} lies outside the free bounds [{}, {}]", *v,
                        k.lower, k.upper);
    base_initial_.push_back(to_fit(k, *v));
  }
  const std::size_t need = minimum_budget(def_.free.size(), effects_);
  if (def_.budget == 0) def_.budget = need;
  if (def_.budget < need)
    throw_input_error("", 0, "--budget",
                      "{} DEM points cannot hold the designs of the null and {} candidates with {} free base keys: at least {} "
                      "(max(2 d + 2, 6) points per model of d parameters)",
                      def_.budget, effects_.size(), def_.free.size(), need);
  per_design_extra_ = (def_.budget - need) / (1 + effects_.size());
  parameter_at_.assign(def_.free.size(), nullptr);
  for (const auto& e : effects_) {
    offset_.push_back(parameter_at_.size());
    for (const auto& q : e.parameters) parameter_at_.push_back(&q);
  }
}

DemGbmModel::~DemGbmModel() = default;

std::vector<fitting::Parameter> DemGbmModel::base_parameters() const {
  std::vector<fitting::Parameter> p;
  for (std::size_t k = 0; k < def_.free.size(); ++k) {
    const auto& f = def_.free[k];
    const std::string name = f.log_scale ? fmt::format("log10({})", f.label()) : f.label();
    p.push_back({name, base_initial_[k], to_fit(f, f.lower), to_fit(f, f.upper), false});
  }
  return p;
}

std::vector<fitting::Effect> DemGbmModel::effects() const {
  std::vector<fitting::Effect> out;
  for (const auto& e : effects_) {
    fitting::Effect f{e.name, e.meaning, {}};
    for (const auto& p : e.parameters) {
      const double lo = to_fit(p.key, p.key.lower), hi = to_fit(p.key, p.key.upper);
      f.parameters.push_back({p.name, p.absent, lo, hi, {lo + 0.3 * (hi - lo), lo + 0.7 * (hi - lo)}, p.unit, p.with_first});
    }
    out.push_back(f);
  }
  return out;
}

namespace {
std::vector<std::size_t> active_of(const std::vector<DemEffect>& effects, std::size_t nb, std::span<const double> p) {
  std::vector<std::size_t> active;
  std::size_t at = nb;
  for (std::size_t e = 0; e < effects.size(); ++e) {
    bool on = false;
    for (const auto& q : effects[e].parameters) {
      const double span = to_fit(q.key, q.key.upper) - to_fit(q.key, q.key.lower);
      if (std::abs(p[at++] - q.absent) > 1e-9 * span) on = true;
    }
    if (on) active.push_back(e);
  }
  return active;
}
}  // namespace

std::vector<std::string> DemGbmModel::overrides_of(std::span<const double> parameters) const {
  auto o = def_.overrides;
  for (std::size_t k = 0; k < def_.free.size(); ++k)
    for (auto& a : def_.free[k].assignments(from_fit(def_.free[k], parameters[k]))) o.push_back(std::move(a));
  for (std::size_t e : active_of(effects_, def_.free.size(), parameters)) {
    std::size_t at = offset_[e];
    for (const auto& q : effects_[e].parameters)
      for (auto& a : q.key.assignments(from_fit(q.key, parameters[at++]))) o.push_back(std::move(a));
  }
  return o;
}

DemGbmModel::Subspace& DemGbmModel::subspace(const std::vector<std::size_t>& active) const {
  std::lock_guard lock(mutex_);
  if (auto it = subspaces_.find(active); it != subspaces_.end()) return *it->second;
  auto s = std::make_unique<Subspace>();
  s->active = active;
  const std::size_t nb = def_.free.size();
  for (std::size_t k = 0; k < nb; ++k) s->dims.push_back(k), s->keys.push_back(def_.free[k]);
  std::vector<std::string> names;
  for (std::size_t e : active) {
    std::size_t at = offset_[e];
    for (const auto& q : effects_[e].parameters) s->dims.push_back(at++), s->keys.push_back(q.key);
    names.push_back(effects_[e].name);
  }
  s->name = names.empty() ? "null" : fmt::format("{}", fmt::join(names, "+"));
  s->cal.material = def_.material;
  s->cal.overrides = def_.overrides;
  s->cal.free = s->keys;
  s->cal.targets = def_.responses;
  s->cal.width = def_.width, s->cal.height = def_.height;
  s->cal.seeds = def_.seeds;
  s->cal.jobs = def_.jobs;
  s->cal.confinement = def_.confinement;
  s->cal.strength_at_strain_limit = true;
  s->cal.out = def_.out / "runs" / s->name;
  s->cal.stop = def_.stop;
  s->cal.log = def_.log;
  const std::size_t d = s->keys.size();
  // The design: the material as given first (the null), then a Sobol sequence over the box.
  std::vector<std::vector<double>> points;
  const std::size_t n = design_size(d) + per_design_extra_;
  if (active.empty()) {
    std::vector<double> given;
    for (std::size_t k = 0; k < nb; ++k) given.push_back(from_fit(def_.free[k], base_initial_[k]));
    points.push_back(given);
  }
  for (const auto& u : fitting::sobol_unit(n - points.size(), d)) {
    std::vector<double> v;
    for (std::size_t k = 0; k < d; ++k) v.push_back(fitting::to_value(bound_of(s->keys[k]), u[k]));
    points.push_back(v);
  }
  if (!active.empty()) share_null_specimens(def_.out, s->name);  // the same packings for every model
  if (def_.log)
    def_.log(fmt::format("dem-gbm: {} model, {} points x seeds {}-{}", s->name, points.size(), def_.first_seed,
                         def_.first_seed + def_.seeds - 1));
  s->evaluations = calibration::evaluate_points(s->cal, points, 0, "design", def_.first_seed, def_.seeds);
  if (active.empty() && def_.scatter_seeds > 0) {
    auto cal = s->cal;
    cal.out = def_.out / "runs" / "scatter";
    const unsigned first = scatter_first_seed(def_);
    if (def_.log)
      def_.log(fmt::format("dem-gbm: the material as given on seeds {}-{} (the seed-to-seed scatter)", first, first + def_.scatter_seeds - 1));
    // All seeds as one batch (every test concurrent); when a test fails (a servo that does not
    // settle), one evaluation per seed on the kept tests, so that its packing leaves the sample,
    // not the diagnosis.
    auto all = calibration::evaluate_points(cal, {points.front()}, 0, "scatter", first, def_.scatter_seeds).front();
    if (all.ok)
      s->scatter.push_back(std::move(all));
    else
      for (unsigned k = 0; k < def_.scatter_seeds && !(def_.stop && def_.stop->load()); ++k) {
        auto e = calibration::evaluate_points(cal, {points.front()}, 0, "scatter", first + k, 1).front();
        if (!e.ok && def_.log) def_.log(fmt::format("dem-gbm: scatter seed {} left out: {}", first + k, e.error));
        s->scatter.push_back(std::move(e));
      }
  }
  if (active.empty()) {
    auto add = [&](const calibration::Evaluation& e) {
      if (e.ok)
        for (const auto& [name, v] : e.by_seed) s->packings[name].insert(s->packings[name].end(), v.begin(), v.end());
    };
    add(s->evaluations.front());
    for (const auto& e : s->scatter) add(e);
  }
  if (def_.stop && def_.stop->load()) throw Interrupted("diagnosis interrupted; finished tests are kept: rerun the same command");
  train(*s);
  auto& ref = *s;
  subspaces_.emplace(active, std::move(s));
  return ref;
}

namespace {
// Where the parameter at position `dim` of the parameter vector, setting `key`, sits among a
// model's (dims, keys): at the same position, or as another effect's parameter that sets the same
// material keys the same way. So boundary_damage's fraction is boundary_closure's open share (at
// a zero aperture and the base's friction), and boundary_friction's phi_b its friction.
std::optional<std::size_t> position_of(std::size_t dim, const calibration::FreeKey& key, const std::vector<std::size_t>& dims,
                                       const std::vector<calibration::FreeKey>& keys) {
  for (std::size_t k = 0; k < dims.size(); ++k)
    if (dims[k] == dim || (!key.assign && !keys[k].assign && keys[k].keys == key.keys)) return k;
  return std::nullopt;
}

// Every parameter of `inner` is one of `outer`'s: inner's points are outer's with the rest absent.
bool nested(const std::vector<std::size_t>& inner_dims, const std::vector<calibration::FreeKey>& inner_keys,
            const std::vector<std::size_t>& outer_dims, const std::vector<calibration::FreeKey>& outer_keys) {
  for (std::size_t k = 0; k < inner_dims.size(); ++k)
    if (!position_of(inner_dims[k], inner_keys[k], outer_dims, outer_keys)) return false;
  return true;
}
}  // namespace

// With mutex_ held: s's surrogates from its own points (the design's, then the learned ones) and
// those of every model nested in it, with the parameters absent there at their absent values
// (the null's in every candidate, boundary_damage's and boundary_friction's in boundary_closure).
void DemGbmModel::train(Subspace& s) const {
  const std::size_t d = s.keys.size();
  s.trained_u.clear(), s.trained_y.clear(), s.gp.clear();
  auto absorb = [&](const Subspace& from) {
    for (const auto* points : {&from.evaluations, &from.learned})
      for (const auto& e : *points) {
        if (!e.ok) continue;
        std::vector<double> u(d);
        for (std::size_t k = 0; k < d; ++k) {
          double v;
          if (const auto at = position_of(s.dims[k], s.keys[k], from.dims, from.keys)) {
            v = e.values[*at];
          } else {  // absent in that model
            const auto& q = *parameter_at_[s.dims[k]];
            v = from_fit(q.key, q.absent);
          }
          u[k] = fitting::to_unit(bound_of(s.keys[k]), v);
        }
        s.trained_u.push_back(u);
        s.trained_y.push_back(e.responses);
      }
  };
  absorb(s);
  for (const auto& other : subspaces_ | std::views::values)
    if (other.get() != &s && nested(other->dims, other->keys, s.dims, s.keys)) absorb(*other);
  if (s.trained_u.size() < 3)
    throw NumericalFailure(fmt::format("dem-gbm {} model: fewer than three design points ran; see {}/evaluations/ for the failures",
                                       s.name, s.cal.out.string()));
  // No wiggle shorter than the design's spacing: below it a DEM response is scatter.
  const double spacing = std::pow(static_cast<double>(s.trained_u.size()), -1.0 / static_cast<double>(d));
  for (const auto& t : def_.responses) {
    std::vector<double> y;
    for (const auto& r : s.trained_y) y.push_back(r.at(t.name));
    s.gp.push_back(fitting::fit_gaussian_process(s.trained_u, y, 1e-4, spacing));
  }
}

void DemGbmModel::learn(std::span<const double> parameters, const std::string& label) const {
  share_null_specimens(def_.out, label);  // as confirm() ran it
  auto e = run_point(parameters, def_.first_seed, def_.seeds, label, true, {});  // confirm()'s runs, counted there
  auto& s = subspace(active_of(effects_, def_.free.size(), parameters));
  std::lock_guard lock(mutex_);
  s.learned.push_back(std::move(e));
  for (auto& t : subspaces_ | std::views::values)
    if (nested(s.dims, s.keys, t->dims, t->keys)) train(*t);
}

void DemGbmModel::build() const {
  subspace({});
  for (std::size_t e = 0; e < effects_.size(); ++e) subspace({e});
}

std::size_t DemGbmModel::surrogate_points(const std::string& model) const {
  std::lock_guard lock(mutex_);
  for (const auto& s : subspaces_ | std::views::values)
    if (s->name == model) return s->trained_u.size();
  return 0;
}

std::size_t DemGbmModel::dem_points() const {
  std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (const auto& s : subspaces_ | std::views::values) n += s->evaluations.size();
  return n + simulated_;
}

std::size_t DemGbmModel::tests_at_strain_limit() const {
  std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (const auto& s : subspaces_ | std::views::values)
    for (const auto& e : s->evaluations) n += e.at_strain_limit;
  if (const auto it = subspaces_.find({}); it != subspaces_.end())
    for (const auto& e : it->second->scatter) n += e.at_strain_limit;
  return n + simulated_at_limit_;
}

std::pair<std::size_t, double> DemGbmModel::kept_tests() const {
  std::size_t n = 0;
  double seconds = 0;
  const auto runs = def_.out / "runs";
  if (!fs::exists(runs)) return {0, 0.0};
  for (const auto& entry : fs::recursive_directory_iterator(runs)) {
    if (entry.path().filename() != "summary.json") continue;
    const auto summary = dem::load_lab_summary(entry.path());
    ++n;
    if (const auto t = summary.find("wall_time_s"); t != summary.end() && t->is_number()) seconds += t->get<double>();
  }
  return {n, seconds};
}

bool DemGbmModel::predict(std::span<const fitting::Observation> observations, std::span<const double> parameters,
                          std::span<double> responses) const {
  const auto& s = subspace(active_of(effects_, def_.free.size(), parameters));
  std::vector<double> u(s.dims.size());
  for (std::size_t k = 0; k < u.size(); ++k)
    u[k] = std::clamp(fitting::to_unit(bound_of(s.keys[k]), from_fit(s.keys[k], parameters[s.dims[k]])), -0.05, 1.05);
  std::map<std::string, double> at;
  for (std::size_t t = 0; t < def_.responses.size(); ++t) at[def_.responses[t].name] = s.gp[t].predict(u).first;
  for (std::size_t i = 0; i < observations.size(); ++i) {
    const auto it = at.find(response_name(observations[i]));
    if (it == at.end()) return false;
    responses[i] = it->second;
  }
  return true;
}

namespace {
double mean_of(const std::vector<double>& x) {
  double m = 0;
  for (double v : x) m += v / static_cast<double>(x.size());
  return m;
}
}  // namespace

std::size_t DemGbmModel::scatter_sample() const {
  const auto& p = subspace({}).packings;
  return p.empty() ? 0 : p.begin()->second.size();
}

std::map<std::string, double> DemGbmModel::seed_cv() const {
  std::map<std::string, double> sum;
  std::map<std::string, std::size_t> n;
  for (const auto& [name, x] : subspace({}).packings) {
    const double m = mean_of(x);
    if (x.size() < 2 || m == 0) continue;
    double ss = 0;
    for (double v : x) ss += (v - m) * (v - m);
    sum[group_of(name)] += ss / static_cast<double>(x.size() - 1) / (m * m), ++n[group_of(name)];
  }
  std::map<std::string, double> cv;
  for (const auto& [g, v] : sum) cv[g] = std::sqrt(v / static_cast<double>(n[g]));
  return cv;
}

std::map<std::string, std::map<std::string, double>> DemGbmModel::seed_correlation() const {
  const auto& packings = subspace({}).packings;
  std::map<std::string, double> mean;
  for (const auto& [a, x] : packings) mean[a] = mean_of(x);
  std::map<std::string, std::map<std::string, double>> rho;
  for (const auto& [a, x] : packings)
    for (const auto& [b, y] : packings) {
      const double mx = mean.at(a), my = mean.at(b);
      double sxy = 0, sxx = 0, syy = 0;
      for (std::size_t k = 0; k < x.size(); ++k)
        sxy += (x[k] - mx) * (y[k] - my), sxx += (x[k] - mx) * (x[k] - mx), syy += (y[k] - my) * (y[k] - my);
      rho[a][b] = a == b ? 1 : sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : 0;
    }
  return rho;
}

std::map<std::string, double> DemGbmModel::surrogate_error() const {
  std::lock_guard lock(mutex_);
  std::map<std::string, double> ss;
  std::size_t n = 0;
  for (const auto& [active, s] : subspaces_) {
    for (std::size_t t = 0; t < def_.responses.size(); ++t)
      for (double r : s->gp[t].loo_residuals()) ss[def_.responses[t].name] += r * r;
    n += s->trained_u.size();
  }
  for (auto& [name, v] : ss) v = std::sqrt(v / static_cast<double>(n));
  return ss;
}

calibration::Evaluation DemGbmModel::run_point(std::span<const double> parameters, unsigned first_seed, unsigned n_seeds,
                                               const std::string& label, bool replay,
                                               const std::function<void(calibration::CalibrationDef&)>& adjust) const {
  const auto& s = subspace(active_of(effects_, def_.free.size(), parameters));
  auto cal = s.cal;
  cal.out = def_.out / "runs" / label;
  if (adjust) adjust(cal);
  std::vector<double> v;
  for (std::size_t k = 0; k < s.dims.size(); ++k) v.push_back(from_fit(s.keys[k], parameters[s.dims[k]]));
  auto e = calibration::evaluate_points(cal, {v}, 0, "point", first_seed, n_seeds).front();
  if (!replay) ++simulated_, simulated_at_limit_ += e.at_strain_limit;
  if (def_.stop && def_.stop->load()) throw Interrupted("interrupted; finished tests are kept: rerun the same command");
  if (!e.ok) throw NumericalFailure(fmt::format("{}: {}", label, e.error));
  return e;
}

std::map<std::string, double> DemGbmModel::simulate(std::span<const double> parameters, unsigned first_seed, unsigned n_seeds,
                                                    const std::string& label) const {
  return run_point(parameters, first_seed, n_seeds, label, false, {}).responses;
}

std::map<std::string, double> DemGbmModel::confirm(std::span<const double> parameters, const std::string& label) const {
  const auto& null = subspace({});
  const auto given = fitting::given_parameters(*this);
  if (std::equal(given.begin(), given.end(), parameters.begin(), parameters.end())) {
    const auto& e = null.evaluations.front();
    if (!e.ok) throw NumericalFailure(fmt::format("the material as given: {}", e.error));
    return e.responses;
  }
  share_null_specimens(def_.out, label);
  return simulate(parameters, def_.first_seed, def_.seeds, label);
}

CrackRun DemGbmModel::crack_run(std::span<const double> parameters, const fitting::Observation& row,
                                const std::string& label) const {
  CrackRun c;
  c.label = label, c.response = response_name(row), c.seed = def_.first_seed;
  c.width_m = def_.width, c.height_m = def_.height;
  const auto run = fmt::format("cracks_{}", label);
  share_null_specimens(def_.out, run);
  const auto e = run_point(parameters, c.seed, 1, run, true, [&](calibration::CalibrationDef& cal) {
    cal.crack_data = true;
    std::erase_if(cal.targets, [&](const calibration::Target& t) { return t.name != c.response; });
    if (cal.targets.empty()) throw_input_error("", row.line, "row", "'{}' is not a response this model simulates", c.response);
    c.test = calibration::test_name(cal.targets.front());
  });
  c.value_MPa = e.responses.at(c.response);
  const auto dir = def_.out / "runs" / run / "evaluations" / "e000" / fmt::format("seed{}", c.seed) / c.test;
  const auto summary = dem::load_lab_summary(dir / "summary.json");
  for (const auto& [kind, n] : summary.at("cracks").items()) c.cracks[kind] = n.get<int>();
  c.grains_dat = read_file(dir / "grains.dat");
  c.cracks_dat = read_file(dir / "cracks.dat");
  return c;
}

// ---------------------------------------------------------------- observations and noise

std::vector<fitting::Observation> dem_observations(const rockmass::LabData& measured, std::size_t max_confinements,
                                                   std::vector<std::size_t>* not_simulated) {
  std::vector<double> levels;
  for (const auto& p : measured.points)
    if (p.test == rockmass::TestKind::triaxial) levels.push_back(p.sigma3_MPa);
  std::sort(levels.begin(), levels.end());
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  std::set<double> chosen;
  for (auto k : fitting::spread_indices(levels.size(), max_confinements)) chosen.insert(levels[k]);
  std::vector<fitting::Observation> out;
  bool ucs = false;
  for (const auto& p : measured.points) {
    fitting::Observation o;
    o.line = p.line, o.x = p.sigma3_MPa;
    if (const auto e = p.error_MPa()) o.sigma = *e, o.sigma_given = true;
    if (p.test == rockmass::TestKind::tension) {
      o.group = "tension", o.value = -p.sigma3_MPa, o.label = "tension";
    } else if (p.test == rockmass::TestKind::ucs) {
      o.group = "ucs", o.value = p.sigma1_MPa, o.label = "ucs", ucs = true;
    } else if (chosen.count(p.sigma3_MPa)) {
      o.group = "triaxial", o.value = p.sigma1_MPa, o.label = fmt::format("triaxial sigma3={:g}", p.sigma3_MPa);
    } else {
      if (not_simulated) not_simulated->push_back(p.line);
      continue;
    }
    out.push_back(o);
  }
  if (not_simulated)
    for (const auto& p : measured.true_triaxial) not_simulated->push_back(p.line);
  if (out.empty())
    throw_input_error(measured.file, 0, "test",
                      "no row the 2D DEM can simulate (tension, ucs, or triaxial with sigma2 = sigma3); {} true-triaxial rows "
                      "need a 3D model",
                      measured.true_triaxial.size());
  if (!ucs) throw_input_error(measured.file, 0, "test", "no ucs row: the confined range is measured from the UCS");
  return out;
}

std::map<std::string, std::vector<double>> correlation_factors(const std::map<std::string, std::map<std::string, double>>& rho) {
  std::vector<std::string> names;
  for (const auto& [name, row] : rho) names.push_back(name);
  const auto n = static_cast<Eigen::Index>(names.size());
  Eigen::MatrixXd R(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      const auto& row = rho.at(names[static_cast<std::size_t>(i)]);
      const auto it = row.find(names[static_cast<std::size_t>(j)]);
      R(i, j) = it != row.end() ? it->second : (i == j ? 1 : 0);
    }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(R);
  const Eigen::VectorXd lambda = eig.eigenvalues().cwiseMax(0.01 * eig.eigenvalues().maxCoeff());
  Eigen::MatrixXd F = eig.eigenvectors() * lambda.cwiseSqrt().asDiagonal();
  std::map<std::string, std::vector<double>> out;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double norm = F.row(i).norm();
    auto& f = out[names[static_cast<std::size_t>(i)]];
    for (Eigen::Index k = 0; k < n; ++k) f.push_back(F(i, k) / norm);
  }
  return out;
}

void set_noise(const DemGbmModel& model, std::vector<fitting::Observation>& observations, std::span<const double> expected,
               NoiseDesign design) {
  if (!expected.empty() && expected.size() != observations.size())
    throw std::logic_error("set_noise: one expected value per observation");
  if (design.specimens_per_row < 1) throw std::logic_error("set_noise: at least one specimen per row");
  const unsigned seeds = design.model_seeds ? design.model_seeds : model.def().seeds;
  const auto cv = model.seed_cv();
  const auto loo = model.surrogate_error();
  const auto factors = correlation_factors(model.seed_correlation());
  // cv^2 is estimated on nu = packings - 1 degrees of freedom: a new draw is then Student-t, whose
  // variance is nu / (nu - 2) times the estimate (x1.29 at 10 packings); the plug-in estimate
  // alone is overconfident on few packings.
  const double nu = static_cast<double>(model.scatter_sample()) - 1;
  if (nu <= 2)
    throw NumericalFailure(fmt::format("dem-gbm: {} packings of the material as given ran; at least 4 are needed to estimate their scatter",
                                       model.scatter_sample()));
  const double inflation = std::sqrt(nu / (nu - 2));
  for (std::size_t i = 0; i < observations.size(); ++i) {
    auto& o = observations[i];
    const double c = (cv.count(o.group) ? cv.at(o.group) : 0) * inflation;
    const double y = std::abs(expected.empty() ? o.value : expected[i]);
    const auto name = response_name(o);
    // A row's own sd is its measured value's scatter: it takes the place of the virtual
    // specimen's draw, which only stands in for it when the file gives none.
    const double measured = o.sigma_given ? o.sigma : c * y;
    const double specimen = measured / std::sqrt(static_cast<double>(design.specimens_per_row)),
                 packings = c * y / std::sqrt(static_cast<double>(seeds));
    const double var = specimen * specimen + packings * packings + std::pow(loo.at(name), 2);
    o.sigma = std::max(std::sqrt(var), 1e-3 * y + 1e-6);
    o.sigma_given = true;
    o.shared.clear();
    o.shared.emplace_back("surrogate " + name, loo.at(name));
    const auto f = factors.find(name);
    if (f == factors.end()) continue;  // a response the scatter sample lacks
    for (std::size_t k = 0; k < f->second.size(); ++k) {
      o.shared.emplace_back(fmt::format("model packings {}", k), packings * f->second[k]);
      if (!o.specimen.empty()) o.shared.emplace_back(fmt::format("specimen {} {}", o.specimen, k), specimen * f->second[k]);
    }
  }
}

namespace {
std::vector<calibration::Target> responses_of(const std::vector<fitting::Observation>& obs) {
  std::vector<calibration::Target> t;
  for (const auto& o : obs) {
    const auto name = response_name(o);
    if (std::none_of(t.begin(), t.end(), [&](const auto& x) { return x.name == name; }))
      t.push_back({name, o.value, 1, o.group == "triaxial" ? o.x : 0, fmt::format("line {}", o.line)});
  }
  return t;
}

fitting::DiagnoseDef serial(fitting::DiagnoseDef d) {
  d.parallel = false;  // the DEM runs are the parallel part; a model built on first use is built once
  d.outlier_alpha = 0;  // not yet tried on DEM trial files (their committed rates are without it)
  return d;
}

// RMS of (response - measured) over every row and over the triaxial rows above the threshold, and
// the generalised chi-square the fits minimise (rows of small or shared noise weigh less).
Gaps gaps_of(const std::vector<fitting::Observation>& obs, const std::vector<double>& before,
             const std::vector<double>& after, double confined_threshold_MPa) {
  Gaps g;
  double b_all = 0, a_all = 0, b_conf = 0, a_conf = 0;
  std::size_t n_conf = 0;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const double b = std::pow(before[i] - obs[i].value, 2), a = std::pow(after[i] - obs[i].value, 2);
    b_all += b, a_all += a;
    if (confined(obs[i], confined_threshold_MPa)) b_conf += b, a_conf += a, ++n_conf;
  }
  if (n_conf) {
    g.confined_before_MPa = std::sqrt(b_conf / static_cast<double>(n_conf));
    g.confined_after_MPa = std::sqrt(a_conf / static_cast<double>(n_conf));
  }
  auto chi2 = [&](const std::vector<double>& responses) {
    std::vector<double> r(obs.size());
    for (std::size_t i = 0; i < obs.size(); ++i) r[i] = (responses[i] - obs[i].value) / obs[i].sigma;
    fitting::decorrelate(obs, r);
    double ss = 0;
    for (double x : r) ss += x * x;
    return ss;
  };
  g.chi2_before = chi2(before), g.chi2_after = chi2(after);
  g.before_MPa = std::sqrt(b_all / static_cast<double>(obs.size()));
  g.after_MPa = std::sqrt(a_all / static_cast<double>(obs.size()));
  return g;
}

// The diagnosis with the noise of every row scaled by the null fit's prediction (Pearson's
// chi-square), not by the measured value (Neyman's): a row's scatter is cv times its expectation,
// and under the null that is the null's fit. Scaled by the measured value, a row above the model
// gets the larger sigma, so an effect that strengthens the rock (friction, roughness) hides in
// its own data while one that weakens it stands out. The null is found first with the noise
// scaled by the measured values. Returns the diagnosis and, per row, what its noise was scaled by
// (the measured values when the null's prediction failed); `observations` are left with the
// diagnosis' sigmas. The reported intervals are at the same scale: wide when a large effect moves
// a row far from the null.
std::pair<fitting::Diagnosis, std::vector<double>> diagnose_scaled(const DemGbmModel& model,
                                                                   std::vector<fitting::Observation>& observations,
                                                                   const fitting::DiagnoseDef& def) {
  const auto as_given = observations;
  set_noise(model, observations);
  const auto null = fitting::fit_null(model, observations, def);
  std::vector<double> expected(observations.size());
  if (!null.values.empty() && model.predict(observations, null.values, expected)) {
    observations = as_given;
    set_noise(model, observations, expected);
  } else {
    for (std::size_t i = 0; i < observations.size(); ++i) expected[i] = observations[i].value;
  }
  return {fitting::diagnose(model, observations, def), expected};
}

// The row whose test the crack pictures show: the highest confinement simulated, where the
// boundary mechanisms differ most (the UCS row when there is no triaxial one).
const fitting::Observation& picture_row(const std::vector<fitting::Observation>& obs) {
  const fitting::Observation* best = nullptr;
  for (const auto& o : obs)
    if (o.group == "triaxial" && (!best || best->group != "triaxial" || o.x > best->x)) best = &o;
    else if (o.group == "ucs" && !best) best = &o;
  if (!best) throw_input_error("", 0, "rows", "no ucs or triaxial row to picture");
  return *best;
}

std::size_t largest_candidate(const std::vector<DemEffect>& effects) {
  std::size_t k = 0;
  for (const auto& e : effects) k = std::max(k, e.parameters.size());
  return k;
}

// A later round adds an effect to the one named before it; two effects that set the same key
// (boundary_damage, boundary_opening and boundary_closure all set damage_fraction) would override
// each other there.
void check_rounds(const std::vector<DemEffect>& effects, int max_rounds) {
  if (max_rounds < 2) return;
  std::map<std::string, std::string> setter;
  for (const auto& e : effects)
    for (const auto& p : e.parameters)
      for (const auto& k : p.key.keys)
        if (const auto [it, fresh] = setter.emplace(k, e.name); !fresh && it->second != e.name)
          throw_input_error("", 0, "--effects", "{} and {} both set {}: with more than one round name only one of them",
                            it->second, e.name, k);
}
}  // namespace

DemDiagnosis diagnose_dem_gbm(const rockmass::LabData& measured, DemDiagnoseDef def) {
  const auto start = std::chrono::steady_clock::now();
  DemDiagnosis out;
  out.observations = dem_observations(measured, def.max_confinements, &out.not_simulated);
  def.model.responses = responses_of(out.observations);
  const DemGbmModel model(def.model);  // every check before any run
  check_rounds(model.catalogue(), def.diagnose.max_rounds);
  const std::size_t k = def.model.free.size() + largest_candidate(model.catalogue());
  if (out.observations.size() < k + 2)
    throw_input_error(measured.file, 0, "rows",
                      "{} rows the DEM can simulate cannot discriminate with {} free parameters in the largest candidate: at "
                      "least {}",
                      out.observations.size(), k, k + 2);
  model.build();
  double ucs = 0;
  std::size_t n_ucs = 0;
  for (const auto& o : out.observations)
    if (o.group == "ucs") ucs += o.value, ++n_ucs;
  out.ucs_MPa = ucs / static_cast<double>(n_ucs);
  out.confined_threshold_MPa = def.confined_ratio * out.ucs_MPa;
  out.refine_z = def.refine_z;
  const auto measured_rows = out.observations;  // every pass sets their noise anew
  const auto given = fitting::given_parameters(model);
  std::map<std::string, double> base;  // the material as given: the null design's first point
  auto with_intervals = serial(def.diagnose);
  with_intervals.profile_intervals = true;  // the report's: every candidate's parameters, bound-held ones too
  for (std::size_t pass = 0;; ++pass) {
    out.observations = measured_rows;
    std::tie(out.diagnosis, out.noise_scale_MPa) = diagnose_scaled(model, out.observations, with_intervals);
    auto& check = out.final_check;
    check = {};
    check.run = pass == 0 ? "confirm_final" : fmt::format("confirm_final_{}", pass + 1);
    out.dem_base_responses.clear(), out.dem_final_responses.clear();
    try {
      if (pass == 0) base = model.confirm(given, "confirm_base");
      const auto final = model.confirm(out.diagnosis.final_fit.values, check.run);
      for (const auto& o : out.observations) {
        out.dem_base_responses.push_back(base.at(response_name(o)));
        out.dem_final_responses.push_back(final.at(response_name(o)));
      }
    } catch (const NumericalFailure& e) {  // the diagnosis stands; the report says the run failed
      out.dem_error = e.what();
      break;
    }
    const auto& obs = out.observations;
    check.values = out.diagnosis.final_fit.values;
    check.overrides = model.overrides_of(check.values);
    check.added = out.diagnosis.added;
    const auto loo = model.surrogate_error();
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const double sd = std::max(loo.at(response_name(obs[i])), 1e-12);
      const double z = (out.dem_final_responses[i] - out.diagnosis.final_responses[i]) / sd;
      if (i == 0 || std::abs(z) > std::abs(check.z))
        check.row = obs[i].label, check.surrogate_MPa = out.diagnosis.final_responses[i], check.dem_MPa = out.dem_final_responses[i],
        check.z = z;
    }
    check.chi2_surrogate = gaps_of(obs, out.diagnosis.base_responses, out.diagnosis.final_responses, out.confined_threshold_MPa).chi2_after;
    check.chi2_dem = gaps_of(obs, out.dem_base_responses, out.dem_final_responses, out.confined_threshold_MPa).chi2_after;
    if (std::abs(check.z) <= def.refine_z || out.refinements.size() == def.refinements) break;
    if (def.model.log)
      def.model.log(fmt::format("dem-gbm: the surrogates miss the final fit's {} by {:.1f} times their error ({:.4g} against the DEM's "
                                "{:.4g} MPa): the point joins the design and the diagnosis reruns",
                                check.row, check.z, check.surrogate_MPa, check.dem_MPa));
    out.refinements.push_back(check);
    model.learn(check.values, check.run);
  }
  out.catalogue = model.catalogue();
  out.seed_cv = model.seed_cv();
  out.seed_correlation = model.seed_correlation();
  out.scatter_sample = model.scatter_sample();
  out.surrogate_error_MPa = model.surrogate_error();
  out.final_overrides = model.overrides_of(out.diagnosis.final_fit.values);
  const auto& obs = out.observations;
  out.confined_n = static_cast<std::size_t>(
      std::count_if(obs.begin(), obs.end(), [&](const auto& o) { return confined(o, out.confined_threshold_MPa); }));
  out.surrogate = gaps_of(obs, out.diagnosis.base_responses, out.diagnosis.final_responses, out.confined_threshold_MPa);
  if (out.dem_error.empty()) {
    out.dem = gaps_of(obs, out.dem_base_responses, out.dem_final_responses, out.confined_threshold_MPa);
    try {
      const auto& row = picture_row(obs);
      out.crack_runs.push_back(model.crack_run(given, row, "base"));
      out.crack_runs.push_back(model.crack_run(out.diagnosis.final_fit.values, row, "final"));
    } catch (const NumericalFailure& e) {
      out.dem_base_responses.clear(), out.dem_final_responses.clear(), out.crack_runs.clear();
      out.dem_error = e.what();
    }
  }
  const auto& null_values = out.diagnosis.rounds.front().null_fit.values;
  try {  // an add-on: the diagnosis stands without it
    for (const auto nd : power_designs(def.model.seeds)) {
      auto rows = measured_rows;
      set_noise(model, rows, out.noise_scale_MPa, nd);
      out.power.push_back({nd, fitting::power_curves(model, rows, null_values, serial(def.diagnose), 5)});
    }
  } catch (const NumericalFailure& e) {
    out.power.clear();
    if (def.model.log) def.model.log(fmt::format("dem-gbm: no power curves: {}", e.what()));
  }
  out.dem_points = model.dem_points();
  out.tests_at_strain_limit = model.tests_at_strain_limit();
  std::tie(out.tests_kept, out.test_seconds) = model.kept_tests();
  out.seeds = def.model.seeds;
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

// ---------------------------------------------------------------- trials

std::vector<NoiseDesign> power_designs(unsigned seeds) {
  return {{seeds, 1}, {4 * seeds, 1}, {seeds, 4}, {4 * seeds, 4}, {16 * seeds, 16}};
}

unsigned scatter_first_seed(const DemModelDef& def) { return 100001 + (def.first_seed - 1) * def.scatter_seeds; }

unsigned model_seed_first(unsigned trial, unsigned sets, unsigned n_seeds) { return 1 + (trial - 1) % sets * n_seeds; }

namespace {
constexpr unsigned kMeasuredSeedBase = 1000;  // the trial files' seeds are kMeasuredSeedBase + 1 ..; the model's stay below
}  // namespace

std::vector<DemTrial> run_dem_trials(const DemTrialsDef& def) {
  if (def.trials < 1) throw_input_error("", 0, "--seeds", "at least one trial per effect");
  if (def.replicates < 1) throw_input_error("", 0, "--replicates", "at least one specimen per row");
  // The observation set every trial file has: one tension, one UCS, one row per confinement.
  std::vector<fitting::Observation> shape;
  shape.push_back({"tension", "tension", 0, 0, 1});
  shape.push_back({"ucs", "ucs", 0, 0, 1});
  for (double s3 : def.sigma3_MPa) {
    if (!(s3 >= 0)) throw_input_error("", 0, "--sigma3-MPa", "confining stresses must not be negative, got {}", s3);
    if (s3 > 0) shape.push_back({fmt::format("triaxial sigma3={:g}", s3), "triaxial", s3, 0, 1});
  }
  if (def.model_seed_sets < 1) throw_input_error("", 0, "--model-seed-sets", "at least one set of model seeds");
  const auto [fraction_lo, fraction_hi] = def.hidden_fraction;
  if (!(0 < fraction_lo && fraction_lo <= fraction_hi && fraction_hi <= 1))
    throw_input_error("", 0, "--hidden-fraction", "wants 0 < first <= second <= 1 (the way from absent to the far bound), got {} and {}",
                      fraction_lo, fraction_hi);
  if (def.model_seed_sets * def.model.seeds > kMeasuredSeedBase)
    throw_input_error("", 0, "--model-seed-sets", "{} sets of {} model seeds reach seed {}, where the measured files start",
                      def.model_seed_sets, def.model.seeds, kMeasuredSeedBase + 1);
  auto md = def.model;
  md.responses = responses_of(shape);
  // One model per seed set, the same designs on other packings; the measured files by the first.
  std::vector<std::unique_ptr<DemGbmModel>> models;
  for (unsigned k = 0; k < std::min(def.model_seed_sets, def.trials); ++k) {
    md.first_seed = model_seed_first(k + 1, def.model_seed_sets, md.seeds);
    models.push_back(std::make_unique<DemGbmModel>(md));
  }
  const DemGbmModel& model = *models.front();
  check_rounds(model.catalogue(), def.diagnose.max_rounds);
  const std::size_t k = md.free.size() + largest_candidate(model.catalogue());
  if (shape.size() < k + 2)
    throw_input_error("", 0, "--sigma3-MPa", "{} responses cannot discriminate {} parameters: give more confinements", shape.size(), k);
  std::vector<std::string> truths{"none"};
  for (const auto& e : model.catalogue()) truths.push_back(e.name);
  for (const auto& h : def.hidden)
    if (std::find(truths.begin(), truths.end(), h) == truths.end())
      throw_input_error("", 0, "--hidden", "'{}' is neither none nor a candidate of this diagnosis ({})", h, fmt::join(truths, ", "));
  if (!def.hidden.empty())
    std::erase_if(truths, [&](const std::string& x) { return std::find(def.hidden.begin(), def.hidden.end(), x) == def.hidden.end(); });
  // Trial files at other fractions than the default are runs of their own, not reruns of its.
  const std::string at_fraction =
      def.hidden_fraction == DemTrialsDef{}.hidden_fraction ? ""
      : fraction_lo == fraction_hi                          ? fmt::format("_at{:.3g}", fraction_lo)
                                                            : fmt::format("_at{:.3g}-{:.3g}", fraction_lo, fraction_hi);
  for (const auto& m : models) m->build();
  const auto given = fitting::given_parameters(model);
  std::vector<DemTrial> out;
  for (const auto& truth : truths)
    for (unsigned t = 1; t <= def.trials; ++t) {
      DemTrial trial;
      trial.truth = truth;
      auto p = given;
      std::string param;
      std::size_t at = md.free.size();
      for (const auto& e : model.catalogue()) {
        if (e.name == truth) {
          // The hidden value (the parameters that move with the first at the same fraction of theirs).
          const double frac = fraction_lo + (fraction_hi - fraction_lo) * (def.trials > 1 ? (t - 1.0) / (def.trials - 1.0) : 0.5);
          for (std::size_t j = 0; j < e.parameters.size(); ++j)
            if (const auto& q = e.parameters[j]; j == 0 || q.with_first) {
              const double lo = to_fit(q.key, q.key.lower), hi = to_fit(q.key, q.key.upper);
              const double far = std::abs(hi - q.absent) > std::abs(lo - q.absent) ? hi : lo;
              p[at + j] = q.absent + frac * (far - q.absent);
            }
          trial.value = p[at];
          param = truth + "." + e.parameters.front().name;  // as the engine names an effect's parameter
        }
        at += e.parameters.size();
      }
      std::vector<fitting::Observation> obs;
      for (unsigned rep = 1; rep <= def.replicates; ++rep) {
        const unsigned seed = kMeasuredSeedBase + (t - 1) * def.replicates + rep;
        if (rep == 1) trial.seed = seed;
        const auto label = rep == 1 ? fmt::format("trial_{}_{}{}", truth, t, at_fraction)
                                    : fmt::format("trial_{}_{}{}_r{}", truth, t, at_fraction, rep);
        std::map<std::string, double> r;
        const auto at_limit = model.tests_at_strain_limit();
        try {
          r = model.simulate(p, seed, 1, label);
          trial.at_strain_limit += model.tests_at_strain_limit() - at_limit;
        } catch (const NumericalFailure& e) {
          if (trial.failure.empty()) trial.failure = e.what();
          if (md.log) md.log(fmt::format("dem-gbm trial {} {}: replicate {} left out: {}", truth, t, rep, e.what()));
          continue;
        }
        ++trial.replicates;
        for (auto o : shape) {
          o.value = r.at(response_name(o));
          o.specimen = std::to_string(seed);  // one packing tested at every confinement
          obs.push_back(o);
        }
      }
      if (obs.empty()) {
        trial.named = "failed";
        out.push_back(trial);
        continue;
      }
      const DemGbmModel& fit_model = *models[(t - 1) % models.size()];
      trial.model_first_seed = fit_model.def().first_seed;
      const auto as_measured = obs;
      const auto [d, noise_scale] = diagnose_scaled(fit_model, obs, serial(def.diagnose));
      trial.named = d.added.empty() ? "none" : d.added.front();
      trial.named_right = trial.named == truth;
      trial.null_restarted = d.null_restarted;
      if (truth != "none") try {
          // The first design is as run: its rows have the diagnosis' sigmas, and its twin is the trial's.
          for (const auto nd : power_designs(md.seeds)) {
            auto rows = as_measured;
            set_noise(fit_model, rows, noise_scale, nd);
            const auto twin = fitting::noise_free_twin(fit_model, rows, p, truth, serial(def.diagnose));
            if (trial.power_by_design.empty()) {
              trial.lambda = twin.lambda, trial.power = twin.power, trial.twin_named = twin.named;
              trial.lambda_unfitted = twin.lambda_unfitted, trial.twin_fitted = twin.fitted_delta_chi2;
            }
            trial.power_by_design.emplace_back(nd, twin.power);
          }
        } catch (const NumericalFailure& e) {
          if (md.log) md.log(fmt::format("dem-gbm trial {} {}: no noise-free twin: {}", truth, t, e.what()));
        }
      if (std::find(d.added.begin(), d.added.end(), truth) != d.added.end()) {  // else its parameter was not fitted
        const auto& f = d.final_fit;
        const auto it = std::find(f.names.begin(), f.names.end(), param);
        if (it != f.names.end()) {
          const auto i = static_cast<std::size_t>(it - f.names.begin());
          trial.estimate = f.values[i], trial.std_err = f.std_err[i];
          const auto ci = fitting::profile_interval(fit_model, obs, f, d.added, param, serial(def.diagnose));
          trial.ci_lower = ci.lower, trial.ci_upper = ci.upper;
          trial.within_ci = trial.named_right && ci.lower <= trial.value && trial.value <= ci.upper;
          if (!ci.message.empty() && md.log) md.log(fmt::format("dem-gbm trial {} {}: no profile interval: {}", truth, t, ci.message));
        }
      }
      if (md.log)
        md.log(fmt::format("dem-gbm trial {} {} (model seeds from {}): named {}{}", truth, t, trial.model_first_seed, trial.named,
                           truth == "none"              ? ""
                           : std::isnan(trial.estimate) ? fmt::format(" ({} = {:.3g}, not fitted)", param, trial.value)
                           : std::isnan(trial.std_err)  ? fmt::format(" ({} = {:.3g}, estimate {:.3g}, no standard error: {}; 95 % profile "
                                                                      "interval {:.3g} to {:.3g})", param, trial.value, trial.estimate,
                                                                      d.final_fit.message, trial.ci_lower, trial.ci_upper)
                                                        : fmt::format(" ({} = {:.3g}, estimate {:.3g} +- {:.2g}, 95 % profile interval {:.3g} to {:.3g})",
                                                                      param, trial.value, trial.estimate, trial.std_err, trial.ci_lower,
                                                                      trial.ci_upper)));
      out.push_back(trial);
    }
  return out;
}

std::string dem_confusion_markdown(const std::vector<DemTrial>& trials, const std::vector<std::string>& effects) {
  std::vector<std::string> cols{"none"};
  cols.insert(cols.end(), effects.begin(), effects.end());
  // A rival that named a file gets its column too, hidden or not (diagnose-trials --hidden).
  for (const auto& t : trials)
    if (t.named != "failed" && std::find(cols.begin(), cols.end(), t.named) == cols.end()) cols.push_back(t.named);
  std::string md = fmt::format(
      "| hidden \\ named | {} | named right | parameter in its 95 % profile interval | expected from the test's power | twin names it |\n|---|",
      fmt::join(cols, " | "));
  for (std::size_t c = 0; c < cols.size() + 4; ++c) md += "---:|";
  md += "\n";
  std::size_t failed = 0;
  for (const auto& truth : cols) {
    std::map<std::string, int> named;
    int n = 0, right = 0, ci = 0, twins = 0, twin_right = 0;
    double expected = 0;
    for (const auto& t : trials) {
      if (t.truth != truth) continue;
      if (t.named == "failed") {
        ++failed;
        continue;
      }
      ++n, ++named[t.named], right += t.named_right, ci += t.within_ci;
      if (!std::isnan(t.power)) ++twins, expected += t.power, twin_right += t.twin_named == truth;
    }
    if (n == 0) continue;
    md += "| " + truth + " |";
    for (const auto& c : cols) md += fmt::format(" {} |", named[c]);
    const bool none = truth == "none";
    md += fmt::format(" {} | {} | {} | {} |\n", fitting::rate_text(static_cast<std::size_t>(right), static_cast<std::size_t>(n)),
                      none ? std::string("-") : fmt::format("{}/{}", ci, n),
                      none || !twins ? std::string("-") : fmt::format("{:.1f}/{}", expected, twins),
                      none || !twins ? std::string("-") : fmt::format("{}/{}", twin_right, twins));
  }
  // Expected named right (the twins' summed power) at every design, where the trials have them.
  std::vector<NoiseDesign> designs;
  for (const auto& t : trials)
    if (designs.empty())
      for (const auto& [nd, power] : t.power_by_design) designs.push_back(nd);
  if (!designs.empty()) {
    md += "\nExpected named right (the twins' summed power) with more model seeds and specimens per row (each row the "
          "mean of that many of the file's specimens), the same surrogates:\n\n| hidden |";
    std::string rule = "|---|";
    for (const auto& nd : designs) md += fmt::format(" {} seeds, x{} |", nd.model_seeds, nd.specimens_per_row), rule += "---:|";
    md += "\n" + rule + "\n";
    for (const auto& truth : effects) {
      std::vector<double> sum(designs.size(), 0);
      int n = 0;
      for (const auto& t : trials)
        if (t.truth == truth && t.power_by_design.size() == designs.size()) {
          ++n;
          for (std::size_t k = 0; k < designs.size(); ++k) sum[k] += t.power_by_design[k].second;
        }
      if (n == 0) continue;
      md += "| " + truth + " |";
      for (double v : sum) md += fmt::format(" {:.1f}/{} |", v, n);
      md += "\n";
    }
  }
  std::size_t counted = 0, restarted = 0;
  for (const auto& t : trials)
    if (t.named != "failed") ++counted, restarted += t.null_restarted;
  md += fmt::format("\nThe null fit went lower from another start than from the given base in {} of {} files.\n", restarted,
                    counted);
  if (failed) {
    md += fmt::format("\n{} trial(s) not counted, no replicate of their file ran:\n", failed);
    for (const auto& t : trials)
      if (t.named == "failed") md += fmt::format("- {} from seed {}: {}\n", t.truth, t.seed, t.failure);
  }
  return md;
}

}  // namespace gbmlab::dem_diagnosis
