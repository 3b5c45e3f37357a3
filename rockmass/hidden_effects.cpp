#include "rockmass/hidden_effects.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include <fmt/format.h>

#include <gsl/gsl_cdf.h>

#include "common/error.hpp"
#include "fitting/power.hpp"

namespace gbmlab::rockmass {
namespace {

TriaxialPoint point(TestKind kind, double s3, double s1, double sd) {
  TriaxialPoint p;
  p.test = kind;
  p.sigma3_MPa = s3;
  p.sigma1_MPa = s1;
  p.sd_MPa = sd;
  p.basis = "synthetic";
  return p;
}

}  // namespace

std::vector<TrialVariant> trial_variants() {
  std::vector<TrialVariant> v;
  auto lab = [](std::string name) {
    TrialVariant t;
    t.name = std::move(name);
    t.sd_in_file = false;
    return t;
  };
  v.push_back({});  // known-sigma
  { auto t = lab("proportional-2%"); t.relative = 0.02; v.push_back(t); }
  { auto t = lab("proportional-5%"); t.relative = 0.05; v.push_back(t); }
  { auto t = lab("proportional-10%"); t.relative = 0.10; t.tension_relative = 0.15; v.push_back(t); }
  { auto t = lab("absolute-2MPa"); t.relative = 0; t.absolute = 2.0; t.tension_relative = 0.1; v.push_back(t); }
  { auto t = lab("replicates-2.5%"); t.relative = 0.025; t.ucs_replicates = 2; t.confined_replicates = 2; v.push_back(t); }
  { auto t = lab("few-uneven-levels"); t.min_levels = 4; t.max_levels = 6; t.uneven = true; v.push_back(t); }
  { auto t = lab("proportional-3%"); v.push_back(t); }  // the outlier variants without their outlier
  { auto t = lab("outlier"); t.outlier = true; v.push_back(t); }
  { auto t = lab("outlier-robust"); t.outlier = true; t.loss = fitting::Loss::huber; v.push_back(t); }
  { auto t = lab("outlier-cauchy"); t.outlier = true; t.loss = fitting::Loss::cauchy; v.push_back(t); }
  { auto t = lab("mix"); t.relative = 0.05; t.absolute = 0.5; t.ucs_replicates = 2; t.confined_replicates = 2;
    t.min_levels = 4; t.max_levels = 6; t.uneven = true; v.push_back(t); }
  { auto t = lab("true-triaxial-3%"); t.true_triaxial = true; v.push_back(t); }
  { auto t = lab("power-curve-3%"); t.wide_effects = true; v.push_back(t); }
  return v;
}

HiddenEffectCase make_hidden_effect_case(const std::string& effect, unsigned seed, const TrialVariant& variant) {
  std::mt19937 rng(seed * 7919u + static_cast<unsigned>(std::hash<std::string>{}(effect) % 1000));
  auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  HiddenEffectCase c;
  c.effect = effect;
  const double sci = uniform(50, 150), mi = uniform(5, 25), gsi = uniform(55, 85);
  const HbGsiModel truth(sci, mi, gsi);
  std::vector<double> x(HbGsiModel::count, 0.0);
  x[HbGsiModel::sigma_ci] = sci;
  x[HbGsiModel::m_i] = mi;
  x[HbGsiModel::gsi] = gsi;
  x[HbGsiModel::interlock_sigma3_t] = 0.1 * sci;
  x[HbGsiModel::tension_fraction] = 1.0;
  const bool wide = variant.wide_effects;
  if (effect == "interlock") {
    c.parameter = "recovery";
    x[HbGsiModel::interlock_recovery] = c.value = wide ? uniform(0.02, 0.95) : uniform(0.7, 0.95);
    x[HbGsiModel::interlock_sigma3_t] = uniform(0.02, 0.08) * sci;
  } else if (effect == "disturbance") {
    c.parameter = "D";
    x[HbGsiModel::disturbance_D] = c.value = wide ? uniform(0.02, 1.0) : uniform(0.75, 1.0);
  } else if (effect == "curvature") {
    c.parameter = "delta_a";
    x[HbGsiModel::curvature_delta_a] = c.value = wide ? uniform(0.002, 0.15) : uniform(0.06, 0.15);
  } else if (effect == "tension_cutoff") {
    c.parameter = "fraction";
    x[HbGsiModel::tension_fraction] = c.value = wide ? uniform(0.05, 0.98) : uniform(0.05, 0.4);
  } else if (effect == "intermediate_stress") {
    c.parameter = "weight";
    x[HbGsiModel::intermediate_weight] = c.value = wide ? uniform(0.02, 1.0) : uniform(0.5, 1.0);
  }
  const bool polyaxial = variant.true_triaxial || effect == "intermediate_stress";
  auto sd_of = [&](double v) {
    if (v < 0) return std::max(variant.tension_relative * std::abs(v), 0.01);
    return std::max(std::hypot(variant.absolute, variant.relative * v), 0.01);
  };
  auto noisy = [&](double v) {
    const double sd = sd_of(v);
    return std::pair{v + std::normal_distribution<double>(0, sd)(rng), sd};
  };
  auto row = [&](TestKind kind, double s3, double s1, double sd) {
    auto p = point(kind, s3, s1, sd);
    if (!variant.sd_in_file && !variant.noise_free) p.sd_MPa.reset();
    return p;
  };

  // Intact rock: UCS (replicated as the variant says) and five triaxial tests on the intact envelope.
  c.intact.file = fmt::format("<synthetic intact, seed {}, {}>", seed, variant.name);
  for (double r : {0.0, 0.05, 0.1, 0.2, 0.3, 0.5})
    for (int k = 0; k < (r == 0 ? variant.ucs_replicates : 1); ++k) {
      const double clean_s1 = sigma1_MPa(intact_rock(sci, mi), r * sci);
      auto [v, sd] = noisy(clean_s1);
      if (variant.noise_free) v = clean_s1;
      c.intact.points.push_back(row(r == 0 ? TestKind::ucs : TestKind::triaxial, r * sci, v, sd));
    }
  // Rock mass: one tension, UCS and the confined levels, sigma3 up to half sigma_ci.
  c.measured.file = fmt::format("<synthetic {} seed {}, {}>", effect, seed, variant.name);
  const int levels = std::uniform_int_distribution<int>(variant.min_levels, variant.max_levels)(rng);
  std::vector<fitting::Observation> obs;
  obs.push_back({});
  obs.back().group = "tension";
  for (int k = 0; k < variant.ucs_replicates; ++k) obs.push_back({}), obs.back().group = "ucs";
  const std::size_t first_confined = obs.size();
  for (int k = 0; k < levels; ++k) {
    const double u = (k + uniform(0.2, 0.8)) / levels;
    obs.push_back({});
    obs.back().group = "triaxial";
    obs.back().x = sci * (0.02 + 0.48 * (variant.uneven ? u * u : u));
  }
  const int replicated = std::uniform_int_distribution<int>(0, levels - 1)(rng);
  for (int k = 1; k < variant.confined_replicates; ++k) obs.push_back(obs[first_confined + static_cast<std::size_t>(replicated)]);
  std::vector<double> clean(obs.size());
  if (polyaxial) {  // every other confined row gets sigma2 = sigma3 + b (sigma1 - sigma3) of the conventional strength
    truth.predict(obs, x, clean);
    for (std::size_t k = first_confined; k < obs.size(); k += 2) obs[k].x2 = uniform(0.1, 0.6) * (clean[k] - obs[k].x);
  }
  truth.predict(obs, x, clean);
  const std::size_t outlier = variant.outlier ? first_confined + static_cast<std::size_t>(replicated) : obs.size();
  for (std::size_t k = 0; k < obs.size(); ++k) {
    auto [v, sd] = noisy(clean[k]);
    if (clean[k] > 0) v = std::max(v, 0.2 * clean[k]);  // no lab file holds a strength that noise made vanish
    if (k == outlier) {
      const double off = 6 * sd * (uniform(0, 1) < 0.5 ? -1 : 1);  // drawn either way: the twin's draws stay in step
      if (!variant.noise_free) c.outlier_sigma1_MPa = v = clean[k] + off;
    }
    if (variant.noise_free) v = clean[k];
    if (obs[k].group == "tension") {
      c.measured.points.push_back(row(TestKind::tension, std::min(v, -1e-3), 0, sd));
    } else {
      auto r = row(obs[k].group == "ucs" ? TestKind::ucs : TestKind::triaxial, obs[k].x, v, sd);
      if (obs[k].x2 > 0) {
        r.sigma2_MPa = obs[k].x + obs[k].x2;
        c.measured.true_triaxial.push_back(r);
      } else {
        c.measured.points.push_back(r);
      }
    }
  }
  return c;
}

HiddenEffectOutcome run_hidden_effect_case(const HiddenEffectCase& c, const fitting::DiagnoseDef& def,
                                           const HiddenEffectCase* noise_free) {
  HiddenEffectOutcome out;
  out.truth = c.effect;
  out.value = c.value;
  const auto result = diagnose_hb_gsi(c.intact, c.measured, def);
  const auto& d = result.diagnosis;
  out.named = d.added.empty() ? "none" : d.added.front();
  for (const auto& r : d.flagged) {
    if (!r.set_aside) continue;
    ++out.set_aside;
    out.outlier_found |= c.outlier_sigma1_MPa && r.value == *c.outlier_sigma1_MPa;
  }
  out.named_right = out.named == c.effect;
  if (c.effect == "none") {
    out.recovered = out.named_right;
    return out;
  }
  // The parameter as fitted when the true effect is the only one switched on (first round).
  for (const auto& s : d.rounds.front().ranking) {
    if (s.effect != c.effect) continue;
    const auto name = c.effect + "." + c.parameter;
    out.estimate = s.fit.value(name);
    out.std_err = s.fit.error(name);
    // The 95 % interval: t quantile at the fit's residual degrees of freedom.
    const double dof = static_cast<double>(s.fit.n - s.fit.n_free);
    out.interval = gsl_cdf_tdist_Pinv(0.975, dof) * out.std_err;
    out.recovered = std::isfinite(out.std_err) && std::abs(out.estimate - c.value) <= out.interval;
    for (const auto& e : HbGsiModel(100, 10, 70).effects())
      if (e.name == c.effect)
        for (const auto& p : e.parameters)
          if (p.name == c.parameter) out.size_z = std::abs(c.value - p.absent) / out.std_err;
    if (!noise_free) continue;
    // The twin's null misses it by lambda; the candidate meets it (to the fit's tolerance).
    fitting::Diagnosis twin;
    try {
      twin = diagnose_hb_gsi(noise_free->intact, noise_free->measured, def).diagnosis;
    } catch (const InputError&) {  // e.g. no GSI matches the twin's UCS: the size stays unknown
      continue;
    }
    for (const auto& t : twin.rounds.front().ranking)
      if (t.effect == c.effect) {
        const double lambda = std::max(t.delta_chi2, 0.0);
        const auto candidates = d.rounds.front().ranking.size();
        out.size_lrt = std::sqrt(lambda);
        out.test_power = fitting::test_power(lambda, s.extra, s.dof, d.rounds.front().error_model.estimated,
                                    def.alpha / static_cast<double>(candidates));
      }
  }
  return out;
}

HiddenEffectSummary run_hidden_effect_trials(unsigned seeds, const fitting::DiagnoseDef& given, const TrialVariant& variant,
                                             const std::vector<std::string>& hidden) {
  auto def = given;
  if (variant.loss != fitting::Loss::squared) def.loss = variant.loss;
  HiddenEffectSummary s;
  s.labels = {"none"};
  for (const auto& e : HbGsiModel(100, 10, 70).effects()) s.labels.push_back(e.name);
  s.alpha_per_candidate = def.alpha / static_cast<double>(s.labels.size() - 1);
  for (const auto& name : hidden)
    if (std::find(s.labels.begin(), s.labels.end(), name) == s.labels.end())
      throw_input_error("", 0, "hidden", "unknown effect '{}' ({})", name, fmt::join(s.labels, ", "));
  for (const auto& truth : s.labels) {
    if (!hidden.empty() && std::find(hidden.begin(), hidden.end(), truth) == hidden.end()) continue;
    for (unsigned seed = 1; seed <= seeds; ++seed) {
      HiddenEffectOutcome o;
      try {
        std::optional<HiddenEffectCase> twin;  // where the power is tabled: a second diagnosis per trial
        if (variant.wide_effects && truth != "none") {
          auto twin_variant = variant;
          twin_variant.noise_free = true;
          twin = make_hidden_effect_case(truth, seed, twin_variant);
        }
        o = run_hidden_effect_case(make_hidden_effect_case(truth, seed, variant), def, twin ? &*twin : nullptr);
      } catch (const InputError&) {  // a file the workflow refuses (e.g. no GSI matches its UCS): counted as such
        o.truth = truth, o.named = "refused";
      }
      ++s.confusion[truth][o.named];
      ++s.trials[truth];
      s.named_right[truth] += o.named_right;
      s.recovered[truth] += o.recovered;
      s.outcomes.push_back(o);
    }
  }
  return s;
}

std::string confusion_markdown(const HiddenEffectSummary& s) {
  auto columns = s.labels;  // and "refused" when the workflow refused some files (not a false alarm, not a miss)
  for (const auto& o : s.outcomes)
    if (o.named == "refused") {
      columns.push_back("refused");
      break;
    }
  std::string out = "| hidden \\ named |";
  for (const auto& l : columns) out += " " + l + " |";
  out += " named right | parameter in its 95 % interval |\n|---|";
  for (std::size_t k = 0; k < columns.size(); ++k) out += "---:|";
  out += "---:|---:|\n";
  for (const auto& truth : s.labels) {
    if (!s.trials.count(truth)) continue;
    out += "| " + truth + " |";
    const auto& row = s.confusion.at(truth);
    for (const auto& named : columns) out += fmt::format(" {} |", row.count(named) ? row.at(named) : 0);
    const int n = s.trials.at(truth);
    out += fmt::format(" {} | {} |\n", fitting::rate_text(static_cast<std::size_t>(s.named_right.at(truth)), static_cast<std::size_t>(n)),
                       truth == "none" ? std::string("–") : fmt::format("{}/{}", s.recovered.at(truth), n));
  }
  return out;
}

}  // namespace gbmlab::rockmass

namespace gbmlab::rockmass {
namespace {

// Named right per bin of an effect size (0-1, 1-2, 2-3, 3-5, > 5), each cell beside the mean of
// `reference` over its trials (a power, as a percentage). Trials without a finite size are left out.
std::string binned_power(const HiddenEffectSummary& s, const std::string& size_label, const std::string& reference_label,
                         const std::function<double(const HiddenEffectOutcome&)>& size,
                         const std::function<double(const HiddenEffectOutcome&)>& reference) {
  const double edges[] = {0, 1, 2, 3, 5, std::numeric_limits<double>::infinity()};
  std::string out = "| " + size_label + " | 0-1 | 1-2 | 2-3 | 3-5 | > 5 |\n|---|---:|---:|---:|---:|---:|\n";
  for (const auto& truth : s.labels) {
    if (truth == "none" || !s.trials.count(truth)) continue;
    out += "| " + truth + " |";
    for (int b = 0; b < 5; ++b) {
      int n = 0, right = 0;
      double sum = 0;
      for (const auto& o : s.outcomes) {
        const double z = size(o);
        if (o.truth == truth && std::isfinite(z) && z >= edges[b] && z < edges[b + 1]) ++n, right += o.named_right, sum += reference(o);
      }
      out += n ? fmt::format(" {}/{} ({} {:.0f} %) |", right, n, reference_label, 100 * sum / n) : std::string(" – |");
    }
    out += "\n";
  }
  return out;
}

}  // namespace

std::string power_markdown(const HiddenEffectSummary& s) {
  const double root_c = gsl_cdf_ugaussian_Qinv(0.5 * s.alpha_per_candidate);  // sqrt of the chi2_1 critical value
  return binned_power(s, "effect size / its std. error", "reference", [](const auto& o) { return o.size_z; },
                      [&](const auto& o) { return gsl_cdf_ugaussian_P(o.size_z - root_c) + gsl_cdf_ugaussian_P(-o.size_z - root_c); });
}

std::string test_power_markdown(const HiddenEffectSummary& s) {
  // A trial whose test has no power to tell (no residual dof) is left out, not counted at zero.
  return binned_power(s, "effect size (sqrt of the test's noncentrality)", "its test",
                      [](const auto& o) { return std::isfinite(o.test_power) ? o.size_lrt : std::numeric_limits<double>::quiet_NaN(); },
                      [](const auto& o) { return o.test_power; });
}

}  // namespace gbmlab::rockmass
