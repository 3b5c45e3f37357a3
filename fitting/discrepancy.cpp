#include "fitting/discrepancy.hpp"

#include <algorithm>
#include <cmath>
#include <future>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <numeric>
#include <set>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <fmt/format.h>
#include <gsl/gsl_cdf.h>

#include "common/error.hpp"
#include "fitting/detail/gsl_init.hpp"
#include "fitting/minimize.hpp"
#include "fitting/roots.hpp"

namespace gbmlab::fitting {
namespace {

constexpr std::size_t kErrorModelConstants = 2;  // sigma_abs and relative

// The rows' error correlation from their shared errors, as its lower Cholesky factor; off when
// no row shares one (the residuals are then used as they are, bit for bit).
class Decorrelation {
public:
  explicit Decorrelation(std::span<const Observation> obs) {
    if (std::all_of(obs.begin(), obs.end(), [](const Observation& o) { return o.shared.empty(); })) return;
    const auto n = static_cast<Eigen::Index>(obs.size());
    Eigen::MatrixXd R = Eigen::MatrixXd::Identity(n, n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto& a = obs[static_cast<std::size_t>(i)];
      if (!a.sigma_given)
        throw_input_error("", a.line, "sigma", "observation '{}' shares an error with other rows: every row's sigma must be given",
                          a.label);
      double own = 0;
      for (const auto& [source, sd] : a.shared) own += sd * sd;
      if (own > a.sigma * a.sigma * (1 + 1e-9))
        throw_input_error("", a.line, "sigma", "observation '{}': its shared errors (sd {:.4g}) exceed its sigma ({:.4g})", a.label,
                          std::sqrt(own), a.sigma);
      for (Eigen::Index j = 0; j < i; ++j) {
        const auto& b = obs[static_cast<std::size_t>(j)];
        double c = 0;
        for (const auto& [source, sd] : a.shared)
          for (const auto& [other, sd_other] : b.shared)
            if (source == other) c += sd * sd_other;
        R(i, j) = R(j, i) = c / (a.sigma * b.sigma);
      }
    }
    llt_.compute(R);
    if (llt_.info() != Eigen::Success) throw_input_error("", 0, "sigma", "the rows' shared errors give no positive definite correlation");
    on_ = true;
  }
  bool on() const { return on_; }
  void apply(std::span<double> r) const {
    if (!on_) return;
    Eigen::Map<Eigen::VectorXd> v(r.data(), static_cast<Eigen::Index>(r.size()));
    llt_.matrixL().solveInPlace(v);
  }

private:
  bool on_ = false;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

// Every distinct parameter vector is evaluated once, whichever candidate or thread asks.
class CachedModel {
public:
  CachedModel(const DiscrepancyModel& model, std::span<const Observation> obs) : model_(model), obs_(obs) {}

  bool predict(std::span<const double> x, std::vector<double>& out) const {
    std::vector<double> key(x.begin(), x.end());
    {
      std::lock_guard lock(mutex_);
      if (auto it = memo_.find(key); it != memo_.end()) {
        out = it->second;
        return !out.empty();
      }
    }
    std::vector<double> r(obs_.size());
    const bool ok = model_.predict(obs_, x, r) && std::all_of(r.begin(), r.end(), [](double v) { return std::isfinite(v); });
    if (!ok) r.clear();
    std::lock_guard lock(mutex_);
    memo_.emplace(std::move(key), r);
    out = std::move(r);
    return ok;
  }
  std::size_t evaluations() const {
    std::lock_guard lock(mutex_);
    return memo_.size();
  }

private:
  const DiscrepancyModel& model_;
  std::span<const Observation> obs_;
  mutable std::mutex mutex_;
  mutable std::map<std::vector<double>, std::vector<double>> memo_;
};

struct Layout {
  std::vector<Parameter> base;
  std::vector<Effect> effects;
  std::vector<std::size_t> offset;  // index of each effect's first parameter in the full vector
  std::size_t size = 0;

  std::size_t index_of(const std::string& effect) const {
    for (std::size_t k = 0; k < effects.size(); ++k)
      if (effects[k].name == effect) return k;
    throw_input_error("", 0, "effect", "unknown effect '{}'", effect);
  }
  // The effect whose parameter sits at full-vector index v (>= base.size()).
  std::size_t effect_at(std::size_t v) const {
    std::size_t e = 0;
    while (e + 1 < effects.size() && offset[e + 1] <= v) ++e;
    return e;
  }
};

std::size_t free_base(const Layout& L) {
  return static_cast<std::size_t>(std::count_if(L.base.begin(), L.base.end(), [](const Parameter& p) { return !p.fixed; }));
}

// Fits base (free ones) + the active effects from `start`. The parameters of the effect just
// switched on (fresh) start from each combination of their declared starts and the best fit is
// kept; everything else starts where the previous fit left it. Tolerances are those of a
// decision, not of a publication: each evaluation may be a simulation.
FitResult fit_active(const CachedModel& model, std::span<const Observation> obs, const Layout& L,
                     const std::set<std::size_t>& active, const std::vector<double>& start, const DiagnoseDef& dd,
                     std::optional<std::size_t> fresh = std::nullopt, std::optional<std::size_t> held = std::nullopt) {
  LeastSquaresProblem p;
  for (std::size_t k = 0; k < L.base.size(); ++k) {
    auto par = L.base[k];
    par.initial = start[k];
    p.parameters.push_back(par);
  }
  std::vector<std::size_t> varying;  // full-vector indices of active effect parameters
  for (std::size_t e = 0; e < L.effects.size(); ++e)
    for (std::size_t q = 0; q < L.effects[e].parameters.size(); ++q) {
      const auto& ep = L.effects[e].parameters[q];
      const bool on = active.count(e) > 0;
      p.parameters.push_back({L.effects[e].name + "." + ep.name, on ? start[L.offset[e] + q] : ep.absent, ep.lower,
                              ep.upper, !on});
      if (on) varying.push_back(L.offset[e] + q);
    }
  if (held) {  // a parameter held at its start (a profile); it varies no more
    p.parameters[*held].fixed = true;
    std::erase(varying, *held);
  }
  p.n_residuals = obs.size();
  const Decorrelation decorrelation(obs);
  p.residuals = [&model, obs, &decorrelation](std::span<const double> x, std::span<double> r) {
    std::vector<double> pred;
    if (!model.predict(x, pred)) return false;
    for (std::size_t i = 0; i < obs.size(); ++i) r[i] = (pred[i] - obs[i].value) / obs[i].sigma;
    decorrelation.apply(r);
    return true;
  };
  const FitDef def{.loss = dd.loss, .loss_scale = dd.loss_scale, .tolerance = 1e-8, .normalized_residuals = true};

  std::vector<std::vector<double>> choices;
  for (std::size_t v : varying) {
    const std::size_t e = L.effect_at(v);
    const auto& ep = L.effects[e].parameters[v - L.offset[e]];
    if (fresh && *fresh == e && !ep.starts.empty())
      choices.push_back(ep.starts);
    else
      choices.push_back({start[v]});
  }
  FitResult best;
  bool have = false;
  std::vector<std::size_t> pick(choices.size(), 0);
  for (int guard = 0; guard < 64; ++guard) {
    for (std::size_t k = 0; k < varying.size(); ++k) p.parameters[varying[k]].initial = choices[k][pick[k]];
    auto fit = least_squares(p, def);
    // Stopped by the iteration cap while still going down a long, flat valley (two parameters
    // trading off on a surrogate): it goes on from there with a fresh trust region, a few times,
    // so that a fit is not thrown out for its length.
    for (int more = 0; more < 4 && !fit.converged && fit.iterations > def.max_iterations && std::isfinite(fit.rss); ++more) {
      auto from = p;
      for (std::size_t k = 0; k < from.parameters.size(); ++k) from.parameters[k].initial = fit.values[k];
      fit = least_squares(from, def);
    }
    if (std::isfinite(fit.rss) && (!have || fit.rss < best.rss - 1e-12 * std::abs(best.rss))) {
      best = std::move(fit);
      have = true;
    }
    std::size_t d = 0;  // next combination (odometer)
    while (d < pick.size() && ++pick[d] == choices[d].size()) pick[d++] = 0;
    if (d == pick.size()) break;
  }
  return best;
}

double chi2_of(const FitResult& f) { return f.rss; }

// Where the null fit starts: the given base, or the model's other start whose fit goes lowest
// where it beats the given base's by more than a decision could notice (1e-6 of the chi-square).
// A file the given base fits best is fitted as before, to the bit; `restarted` says whether
// another start won.
std::vector<double> null_start(const DiscrepancyModel& model, const CachedModel& cached, std::span<const Observation> obs,
                               const Layout& L, const std::vector<double>& given, const DiagnoseDef& def, bool& restarted) {
  restarted = false;
  const auto starts = model.base_starts();
  if (starts.empty()) return given;
  std::vector<double> best = given;
  auto fit = fit_active(cached, obs, L, {}, given, def);
  double best_rss = fit.values.empty() ? kInf : fit.rss;
  for (const auto& s : starts) {
    if (s.size() != L.base.size())
      throw_input_error("", 0, "base_starts", "{}: a start has {} values for {} base parameters", model.name(), s.size(),
                        L.base.size());
    auto from = given;
    std::copy(s.begin(), s.end(), from.begin());
    fit = fit_active(cached, obs, L, {}, from, def);
    if (fit.values.empty() || !std::isfinite(fit.rss)) continue;
    if (std::isfinite(best_rss) && !(fit.rss < best_rss - 1e-6 * std::max(1.0, best_rss))) continue;
    best = std::move(from), best_rss = fit.rss, restarted = true;
  }
  return best;
}

}  // namespace

void decorrelate(std::span<const Observation> observations, std::span<double> r) { Decorrelation(observations).apply(r); }

std::vector<std::vector<double>> DiscrepancyModel::base_starts() const {
  const auto base = base_parameters();
  std::vector<std::vector<double>> starts;
  for (double f : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    std::vector<double> s;
    bool moved = false;
    for (const auto& p : base) {
      const bool spread = !p.fixed && std::isfinite(p.lower) && std::isfinite(p.upper);
      s.push_back(spread ? p.lower + f * (p.upper - p.lower) : p.initial);
      moved = moved || spread;
    }
    if (moved) starts.push_back(std::move(s));
  }
  return starts;
}

std::vector<double> given_parameters(const DiscrepancyModel& model) {
  std::vector<double> x;
  for (const auto& p : model.base_parameters()) x.push_back(p.initial);
  for (const auto& e : model.effects())
    for (const auto& p : e.parameters) x.push_back(p.absent);
  return x;
}

Localisation localise(std::span<const Observation> obs, std::span<const double> z, double z_flag) {
  Localisation L;
  std::vector<std::string> order;
  for (const auto& o : obs)
    if (std::find(order.begin(), order.end(), o.group) == order.end()) order.push_back(o.group);
  for (const auto& g : order) {
    Localisation::Group out{g};
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < obs.size(); ++i)
      if (obs[i].group == g) idx.push_back(i);
    for (auto i : idx) {
      out.mean_z += z[i] / static_cast<double>(idx.size());
      out.rms_z += z[i] * z[i] / static_cast<double>(idx.size());
      out.beyond_noise += std::abs(z[i]) > z_flag;
    }
    out.n = idx.size();
    out.rms_z = std::sqrt(out.rms_z);
    L.groups.push_back(out);
    // Contiguous (in x) runs of same-sign disagreement beyond noise.
    std::stable_sort(idx.begin(), idx.end(), [&](auto a, auto b) { return obs[a].x < obs[b].x; });
    for (std::size_t k = 0; k < idx.size();) {
      const double zk = z[idx[k]];
      if (std::abs(zk) <= z_flag) {
        ++k;
        continue;
      }
      std::size_t end = k;
      double sum = 0;
      while (end < idx.size() && std::abs(z[idx[end]]) > z_flag && (z[idx[end]] > 0) == (zk > 0)) sum += z[idx[end++]];
      L.ranges.push_back({g, obs[idx[k]].x, obs[idx[end - 1]].x, end - k, sum / static_cast<double>(end - k)});
      k = end;
    }
  }
  // Trends of z with x and with x2 (all observations), least squares with their t statistics.
  auto trend = [&](auto coordinate, double& slope, double& t) {
    const double n = static_cast<double>(obs.size());
    double mx = 0, mz = 0;
    for (std::size_t i = 0; i < obs.size(); ++i) mx += coordinate(obs[i]) / n, mz += z[i] / n;
    double sxx = 0, sxz = 0;
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const double d = coordinate(obs[i]) - mx;
      sxx += d * d, sxz += d * (z[i] - mz);
    }
    if (!(sxx > 0) || obs.size() <= 2) return;
    slope = sxz / sxx;
    double rss = 0;
    for (std::size_t i = 0; i < obs.size(); ++i) rss += std::pow(z[i] - mz - slope * (coordinate(obs[i]) - mx), 2);
    const double se = std::sqrt(rss / (n - 2) / sxx);
    t = se > 0 ? slope / se : 0;
  };
  trend([](const Observation& o) { return o.x; }, L.trend_slope, L.trend_t);
  L.has_x2 = std::any_of(obs.begin(), obs.end(), [](const Observation& o) { return o.x2 != 0; });
  if (L.has_x2) trend([](const Observation& o) { return o.x2; }, L.trend2_slope, L.trend2_t);
  return L;
}

namespace {

// rho(r) of a loss on a normalized residual r, as Ceres applies it (0.5 rho(r^2)).
double loss_rho(Loss loss, double k, double r) {
  const double r2 = r * r;
  switch (loss) {
    case Loss::huber: return r2 <= k * k ? 0.5 * r2 : k * std::abs(r) - 0.5 * k * k;
    case Loss::cauchy: return 0.5 * k * k * std::log1p(r2 / (k * k));
    case Loss::squared: break;
  }
  return 0.5 * r2;
}

// E[r rho'(r)] for r ~ N(0, 1): minimising sum(rho(e/s) / this + log s) over s gives s = sigma
// on normal residuals (1 for the squared loss). A Riemann sum over +-8 sd.
double loss_consistency(Loss loss, double k) {
  if (loss == Loss::squared) return 1;
  const double h = 1e-3;
  double sum = 0;
  for (double r = -8; r <= 8; r += h) {
    const double slope = (loss_rho(loss, k, r + 1e-6) - loss_rho(loss, k, r - 1e-6)) / 2e-6;
    sum += r * slope * std::exp(-0.5 * r * r);
  }
  return sum * h / std::sqrt(2 * std::numbers::pi);
}

}  // namespace

double sigma_of(const ErrorModel& m, const Observation& o, std::optional<double> expected) {
  if (o.sigma_given || !m.estimated) return o.sigma;
  const double c = std::max(m.relative, o.min_relative);
  const double y = expected ? *expected : o.value;
  return o.informs_error ? std::sqrt(m.sigma_abs * m.sigma_abs + c * c * y * y) : std::max(c * std::abs(y), 1e-9);
}

ErrorModel fit_error_model(std::vector<Observation>& obs, std::span<const double> e, std::size_t k, Loss loss,
                           double loss_scale) {
  ErrorModel m;
  std::vector<std::size_t> idx;
  std::map<std::pair<std::string, double>, int> seen;
  std::size_t others = 0;  // estimated, but not informing the fit
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (++seen[{obs[i].group + "|" + std::to_string(obs[i].x2), obs[i].x}] == 2) ++m.replicate_groups;
    if (obs[i].sigma_given) continue;
    if (obs[i].informs_error) idx.push_back(i);
    else ++others;
  }
  m.n_estimated = idx.size() + others;
  if (idx.empty()) return m;
  m.estimated = true;
  const double n = static_cast<double>(obs.size());
  // Residual variance is biased low by the fitted parameters: scale by n / (n - k).
  const double dof_factor = n > static_cast<double>(k) + 1 ? n / (n - static_cast<double>(k)) : 2.0;
  std::vector<double> scale;
  // The relative part scales with a row's expectation, the fit's prediction (value + e), not with
  // the measured value: scaled by the data, a row measured high gets the larger sigma and so
  // hides the effect that put it there (Neyman's chi-square against Pearson's).
  auto expected = [&](std::size_t i) { return obs[i].value + e[i]; };
  for (auto i : idx) scale.push_back(std::abs(expected(i)));
  std::nth_element(scale.begin(), scale.begin() + static_cast<std::ptrdiff_t>(scale.size() / 2), scale.end());
  const double typical = std::max(scale[scale.size() / 2], 1e-9);
  const double a_lo = 1e-4 * typical, a_hi = 10 * typical, c_lo = 1e-4, c_hi = 1.0;
  auto unpack = [&](std::span<const double> v) {
    return std::pair{std::clamp(std::exp(v[0]), a_lo, a_hi), std::clamp(std::exp(v[1]), c_lo, c_hi)};
  };
  const double consistency = loss_consistency(loss, loss_scale);
  auto nll = [&](std::span<const double> v) {
    const auto [a, c] = unpack(v);
    double f = 0;
    for (auto i : idx) {
      const double s2 = a * a + c * c * expected(i) * expected(i);
      f += (loss == Loss::squared ? 0.5 * e[i] * e[i] * dof_factor / s2
                                  : loss_rho(loss, loss_scale, e[i] * std::sqrt(dof_factor / s2)) / consistency) +
           0.5 * std::log(s2);
    }
    return f;
  };
  // Two starts (mostly absolute, mostly relative): the likelihood can have a ridge between them.
  MinimumResult best;
  for (const auto& x0 : {std::vector<double>{std::log(0.03 * typical), std::log(1e-3)},
                         std::vector<double>{std::log(1e-3 * typical), std::log(0.03)}}) {
    auto r = minimize_simplex(nll, x0, {1.0, 1.0}, 1e-8, 2000);
    if (best.x.empty() || r.f < best.f) best = std::move(r);
  }
  std::tie(m.sigma_abs, m.relative) = unpack(best.x);
  for (std::size_t i = 0; i < obs.size(); ++i) obs[i].sigma = sigma_of(m, obs[i], expected(i));
  return m;
}

namespace {

// The row the final model explains worst: its deleted (externally studentized) residual, the
// row's misfit to the final model fitted without it, against Student's t.
struct RowTest {
  std::size_t index = 0;
  double statistic = 0, p_value = 1;
};

// The model's parameter layout; InputError for an effect declared twice or with no parameters.
Layout layout_of(const DiscrepancyModel& model) {
  Layout L;
  L.base = model.base_parameters();
  L.effects = model.effects();
  std::set<std::string> names;
  for (const auto& e : L.effects) {
    if (!names.insert(e.name).second) throw_input_error("", 0, "effects", "effect '{}' is declared twice", e.name);
    if (e.parameters.empty()) throw_input_error("", 0, "effects", "effect '{}' has no parameters", e.name);
    L.offset.push_back(L.base.size() + L.size);
    L.size += e.parameters.size();
  }
  return L;
}

bool error_model_estimated(std::span<const Observation> obs) {
  return std::any_of(obs.begin(), obs.end(), [](const Observation& o) { return !o.sigma_given; });
}

void check_rows(std::span<const Observation> obs) {
  for (const auto& o : obs)
    if (!(o.sigma > 0) || !std::isfinite(o.value))
      throw_input_error("", o.line, "sigma", "observation '{}' needs a finite value and a positive sigma", o.label);
}

// The error model of a fit's residuals (normalised by the rows' sigmas), written into the rows.
ErrorModel refit_error_model(std::vector<Observation>& rows, const FitResult& fit, const DiagnoseDef& def) {
  std::vector<double> e(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) e[i] = fit.residuals[i] * rows[i].sigma;
  return fit_error_model(rows, e, fit.n_free, def.loss, def.loss_scale);
}

// A null fit (the base with the active effects), and with an estimated error model: its error
// model, then the null again with the new sigmas, until they settle (a few passes: the weights
// move the fit only a little). `work`'s sigmas are left at the last error model's.
FitResult fit_settled(const CachedModel& cached, std::vector<Observation>& work, const Layout& L,
                      const std::set<std::size_t>& active, const std::vector<double>& from, const DiagnoseDef& def,
                      ErrorModel& em) {
  const bool estimated = error_model_estimated(work);
  const std::size_t n = work.size();
  auto fit = fit_active(cached, work, L, active, from, def);
  for (int pass = 0; estimated && pass < 4 && !fit.residuals.empty(); ++pass) {
    std::vector<double> before(n);
    for (std::size_t i = 0; i < n; ++i) before[i] = work[i].sigma;
    em = refit_error_model(work, fit, def);
    fit = fit_active(cached, work, L, active, fit.values, def);
    double change = 0;
    for (std::size_t i = 0; i < n; ++i) change = std::max(change, std::abs(work[i].sigma / before[i] - 1));
    if (change < 0.01) break;
  }
  return fit;
}

// profile_interval() of the parameter at full-vector index q, free in `fit` (effects `on`).
ProfileInterval profile_of(const CachedModel& cached, std::span<const Observation> obs, const Layout& L,
                           const std::set<std::size_t>& on, const FitResult& fit, std::size_t q, const DiagnoseDef& def,
                           double level) {
  double lower = 0, upper = 0;
  if (q < L.base.size()) {
    lower = L.base[q].lower, upper = L.base[q].upper;
  } else {
    const std::size_t e = L.effect_at(q);
    const auto& ep = L.effects[e].parameters[q - L.offset[e]];
    lower = ep.lower, upper = ep.upper;
  }
  const double estimate = fit.values[q];
  const auto at = fit_active(cached, obs, L, on, fit.values, def);
  if (at.values.empty() || !std::isfinite(at.rss)) return {.parameter = fit.names[q], .message = "the fit itself does not evaluate"};
  // The fit may go a little lower from where it stopped: the profile's floor is the lower of the two.
  const double floor = std::min(at.rss, fit.rss), threshold = gsl_cdf_chisq_Pinv(level, 1);
  std::string failed;
  auto rise = [&](double value) {
    auto start = fit.values;
    start[q] = value;
    const auto held = fit_active(cached, obs, L, on, start, def, std::nullopt, q);
    if (held.values.empty() || !std::isfinite(held.rss)) {
      if (failed.empty()) failed = fmt::format("the fit with {} held at {:.6g} fails", fit.names[q], value);
      return kInf;
    }
    return held.rss - floor - threshold;
  };
  ProfileInterval out;
  out.parameter = fit.names[q];
  auto end = [&](double bound, double& value, bool& at_bound) {
    if (bound == estimate) {
      value = bound, at_bound = true;
      return;
    }
    if (!std::isfinite(bound)) {  // an open side: step out, doubling, until the chi-square rises past the quantile
      const double step0 = std::isfinite(fit.std_err[q]) && fit.std_err[q] > 0 ? fit.std_err[q] : 0.1 * std::max(std::abs(estimate), 1.0);
      double step = std::copysign(step0, bound), far = estimate + step, r = rise(far);
      for (int k = 0; k < 60 && r <= 0; ++k) step *= 2, far = estimate + step, r = rise(far);
      if (!(r > 0)) {
        value = bound;
        return;
      }
      bound = far;
    } else if (rise(bound) <= 0) {
      value = bound, at_bound = true;
      return;
    }
    const double scale = std::max(std::abs(bound - estimate), 1e-300);
    const auto root = find_root(rise, std::min(estimate, bound), std::max(estimate, bound),
                                {.x_tolerance = 1e-6 * scale, .rel_tolerance = 1e-8, .max_iterations = 100});
    value = root.converged ? root.x : kNaN;
    if (!root.converged && failed.empty()) failed = root.message;
  };
  end(lower, out.lower, out.lower_at_bound);
  end(upper, out.upper, out.upper_at_bound);
  out.message = failed;
  if (!failed.empty()) out.lower = out.upper = kNaN;
  return out;
}

std::pair<Diagnosis, std::optional<RowTest>> diagnose_rows(const DiscrepancyModel& model, std::span<const Observation> obs,
                                                           const DiagnoseDef& def) {
  const Layout L = layout_of(model);
  std::size_t largest = 0;
  std::set<std::string> names;
  for (const auto& e : L.effects) names.insert(e.name), largest = std::max(largest, e.parameters.size());
  std::set<std::size_t> allowed;
  for (const auto& name : def.candidates) {
    if (!names.count(name))
      throw_input_error("", 0, "effects", "unknown effect '{}' for model {} (it offers: {})", name, model.name(),
                        fmt::join(names, ", "));
    allowed.insert(L.index_of(name));
  }
  if (def.candidates.empty())
    for (std::size_t e = 0; e < L.effects.size(); ++e) allowed.insert(e);
  const bool estimated = error_model_estimated(obs);
  const std::size_t needed = free_base(L) + largest + 2 + (estimated ? kErrorModelConstants : 0);
  if (obs.size() < needed)
    throw_input_error("", 0, "observations",
                      "{} measurements cannot discriminate between the candidate effects: at least {} are needed",
                      obs.size(), needed);
  check_rows(obs);
  // Per-row z of a fit: its residuals, or with correlated rows (whose residuals are decorrelated
  // combinations) each row's own (prediction - value) / sigma.
  const bool correlated = Decorrelation(obs).on();
  if (correlated && estimated)
    throw_input_error("", 0, "sigma", "rows that share errors need every row's sigma given (no error model is estimated with them)");

  // The working copy: its sigmas are refined by the error model; predictions never read them.
  std::vector<Observation> work(obs.begin(), obs.end());
  const CachedModel cached(model, work);
  Diagnosis d;
  d.model = model.name();
  const auto given = given_parameters(model);
  if (!cached.predict(given, d.base_responses))
    throw_input_error("", 0, "parameters", "the base model cannot be evaluated at its given parameters");
  const std::size_t n = work.size();

  auto fit_null = [&](const std::set<std::size_t>& active, const std::vector<double>& from, ErrorModel& em) {
    return fit_settled(cached, work, L, active, from, def, em);
  };
  // Information criteria: with known sigmas the chi-square; with an estimated error model the
  // residual variance is profiled out (n ln(RSS/n)).
  auto criterion = [&](double chi2, std::size_t k, double penalty) {
    const double kk = static_cast<double>(k), nn = static_cast<double>(n);
    const double fit_term = estimated ? nn * std::log(chi2 / nn) : chi2;
    return fit_term + penalty * kk;
  };
  auto aicc_of = [&](double chi2, std::size_t k) {
    const double kk = static_cast<double>(k), nn = static_cast<double>(n);
    return criterion(chi2, k, 2.0) + (nn - kk - 1 > 0 ? 2 * kk * (kk + 1) / (nn - kk - 1) : std::numeric_limits<double>::infinity());
  };
  auto bic_of = [&](double chi2, std::size_t k) { return criterion(chi2, k, std::log(static_cast<double>(n))); };

  std::set<std::size_t> active;
  std::vector<double> start = null_start(model, cached, work, L, given, def, d.null_restarted);
  for (int round = 0; round < def.max_rounds; ++round) {
    Round r;
    for (auto e : active) r.active.push_back(L.effects[e].name);
    r.null_fit = fit_null(active, start, r.error_model);
    r.null_chi2 = chi2_of(r.null_fit);
    if (round == 0) {  // the model as given, judged with the noise of the data
      double ss = 0;
      for (std::size_t i = 0; i < n; ++i) {
        d.base_z.push_back((d.base_responses[i] - work[i].value) / work[i].sigma);
        ss += std::pow(d.base_responses[i] - work[i].value, 2);
      }
      d.gap_before_rms = std::sqrt(ss / static_cast<double>(n));
      d.base_where = localise(work, d.base_z, def.z_flag);
    }
    std::vector<double> z(r.null_fit.residuals.begin(), r.null_fit.residuals.end());
    if (std::vector<double> pred; correlated && !r.null_fit.values.empty() && cached.predict(r.null_fit.values, pred))
      for (std::size_t i = 0; i < n; ++i) z[i] = (pred[i] - work[i].value) / work[i].sigma;
    r.where = localise(work, z, def.z_flag);
    const std::size_t k_null = r.null_fit.n_free;

    std::vector<std::size_t> candidates;
    for (std::size_t e : allowed)
      if (!active.count(e)) candidates.push_back(e);
    std::vector<CandidateScore> scores(candidates.size());
    auto score_one = [&](std::size_t c) {
      auto with = active;
      with.insert(candidates[c]);
      CandidateScore s;
      s.effect = L.effects[candidates[c]].name;
      s.fit = fit_active(cached, work, L, with, r.null_fit.values, def, candidates[c]);
      double null_chi2 = r.null_chi2;
      if (estimated && !s.fit.residuals.empty()) {
        // Both models judged in the candidate's error model: the null's, estimated on its own
        // residuals, takes the effect's misfit in as noise and so hides the effect it would test.
        std::vector<Observation> alt(work);
        refit_error_model(alt, s.fit, def);
        auto refit = fit_active(cached, alt, L, with, s.fit.values, def);
        const auto null_alt = fit_active(cached, alt, L, active, r.null_fit.values, def);
        if (!refit.residuals.empty() && !null_alt.residuals.empty()) {
          s.fit = std::move(refit);
          null_chi2 = chi2_of(null_alt);
        }
      }
      s.chi2 = chi2_of(s.fit);
      s.extra = s.fit.n_free - k_null;
      s.delta_chi2 = null_chi2 - s.chi2;
      if (estimated) {
        // The residual dof also pay for the error model's two constants, fitted to these very
        // residuals: without that the test names effects in noise more often than its level
        // (absolute scatter: 6.2 % of files with no effect against 3.7 %).
        s.dof = static_cast<double>(n) - static_cast<double>(s.fit.n_free + kErrorModelConstants);
        s.F = s.dof > 0 && s.extra > 0 && s.chi2 > 0 ? (s.delta_chi2 / static_cast<double>(s.extra)) / (s.chi2 / s.dof) : 0;
        s.p_value = s.F > 0 ? gsl_cdf_fdist_Q(s.F, static_cast<double>(s.extra), s.dof) : 1.0;
      } else {
        s.p_value = s.delta_chi2 > 0 ? gsl_cdf_chisq_Q(s.delta_chi2, static_cast<double>(s.extra)) : 1.0;
      }
      if (def.profile_intervals && !estimated && !s.fit.values.empty() && std::isfinite(s.fit.rss))
        for (std::size_t q = 0; q < L.effects[candidates[c]].parameters.size(); ++q)
          s.intervals.push_back(profile_of(cached, work, L, with, s.fit, L.offset[candidates[c]] + q, def, 0.95));
      s.delta_aicc = aicc_of(s.chi2, s.fit.n_free) - aicc_of(null_chi2, k_null);
      s.delta_bic = bic_of(s.chi2, s.fit.n_free) - bic_of(null_chi2, k_null);
      scores[c] = std::move(s);
    };
    if (def.parallel && candidates.size() > 1) {
      std::vector<std::future<void>> jobs;
      for (std::size_t c = 0; c < candidates.size(); ++c) jobs.push_back(std::async(std::launch::async, score_one, c));
      for (auto& j : jobs) j.get();
    } else {
      for (std::size_t c = 0; c < candidates.size(); ++c) score_one(c);
    }
    const double threshold = def.alpha / static_cast<double>(std::max<std::size_t>(candidates.size(), 1));
    for (auto& s : scores) s.significant = s.fit.converged && s.p_value < threshold && s.delta_aicc < 0;
    std::stable_sort(scores.begin(), scores.end(), [](const auto& a, const auto& b) { return a.delta_aicc < b.delta_aicc; });
    r.ranking = std::move(scores);
    const auto winner = std::find_if(r.ranking.begin(), r.ranking.end(), [](const auto& s) { return s.significant; });
    if (winner != r.ranking.end()) {
      r.chosen = winner->effect;
      active.insert(L.index_of(winner->effect));
      start = winner->fit.values;
      d.added.push_back(winner->effect);
    }
    const bool done = !r.chosen || active.size() == allowed.size();
    d.rounds.push_back(std::move(r));
    if (done) break;
  }
  d.final_fit = fit_null(active, start, d.error_model);
  if (!estimated) d.error_model = d.rounds.back().error_model;
  if (!cached.predict(d.final_fit.values, d.final_responses))
    throw_input_error("", 0, "parameters", "the final model cannot be evaluated");
  double ss = 0;
  for (std::size_t i = 0; i < n; ++i) ss += std::pow(d.final_responses[i] - work[i].value, 2);
  d.gap_after_rms = std::sqrt(ss / static_cast<double>(n));
  for (const auto& o : work) d.sigma.push_back(o.sigma);

  // The rows are tested against the final model with the best candidate of the last round added,
  // significant or not: an effect not yet named leaves its signature in a few rows, which the
  // final model alone would call outliers; a bad row stays bad under every effect.
  std::optional<RowTest> worst;
  auto tested = active;
  auto tested_from = d.final_fit.values;
  std::size_t k_final = d.final_fit.n_free;
  if (const auto& last = d.rounds.back(); !last.chosen && !last.ranking.empty() && !last.ranking.front().fit.values.empty()) {
    tested.insert(L.index_of(last.ranking.front().effect));
    tested_from = last.ranking.front().fit.values;
    k_final = last.ranking.front().fit.n_free;
  }
  if (def.outlier_alpha > 0 && n > k_final + 4) {
    std::vector<RowTest> tests(n);
    auto test_row = [&](std::size_t i) {
      std::vector<Observation> others(work.begin(), work.end());
      others.erase(others.begin() + static_cast<std::ptrdiff_t>(i));
      const CachedModel without_model(model, others);
      const auto without = fit_active(without_model, others, L, tested, tested_from, def);
      std::vector<double> pred;
      RowTest t{i, 0, 1};
      if (without.values.empty() || !std::isfinite(without.rss) || !cached.predict(without.values, pred)) return void(tests[i] = t);
      // The uncertainty of the prediction itself (g' C g, g by differences): a row at the end of
      // the range is predicted by extrapolation.
      double var_pred = 0;
      if (without.covariance_ok) {
        const std::size_t P = without.values.size();
        std::vector<double> g(P, 0.0), up;
        for (std::size_t q = 0; q < P; ++q) {
          if (!(without.std_err[q] > 0) || !std::isfinite(without.std_err[q])) continue;
          auto x = without.values;
          const double h = 1e-3 * without.std_err[q];
          x[q] += h;
          if (cached.predict(x, up)) g[q] = (up[i] - pred[i]) / h;
        }
        for (std::size_t a = 0; a < P; ++a)
          for (std::size_t b = 0; b < P; ++b) var_pred += g[a] * without.covariance[a * P + b] * g[b];
      }
      // Known sigmas are the scale; an estimated error model keeps its shape and its scale is
      // re-estimated from the other rows, so the row neither pulls the fit nor widens its own sigma.
      const double dof = static_cast<double>(n - 1 - k_final);
      const double scale = estimated && dof > 0 ? std::sqrt(chi2_of(without) / dof) : 1.0;
      t.statistic = (pred[i] - work[i].value) / (scale * std::sqrt(work[i].sigma * work[i].sigma + std::max(var_pred, 0.0)));
      t.p_value = !estimated ? 2 * gsl_cdf_ugaussian_Q(std::abs(t.statistic)) : dof > 0 ? 2 * gsl_cdf_tdist_Q(std::abs(t.statistic), dof) : 1.0;
      tests[i] = t;
    };
    if (def.parallel) {
      std::vector<std::future<void>> jobs;
      for (std::size_t i = 0; i < n; ++i) jobs.push_back(std::async(std::launch::async, test_row, i));
      for (auto& j : jobs) j.get();
    } else {
      for (std::size_t i = 0; i < n; ++i) test_row(i);
    }
    worst = *std::min_element(tests.begin(), tests.end(), [](const auto& a, const auto& b) { return a.p_value < b.p_value; });
  }
  d.evaluations = cached.evaluations();
  return {std::move(d), worst};
}

}  // namespace

FitResult fit_null(const DiscrepancyModel& model, std::span<const Observation> obs, const DiagnoseDef& def) {
  detail::gsl_errors_as_results();
  const Layout L = layout_of(model);
  check_rows(obs);
  std::vector<Observation> work(obs.begin(), obs.end());
  const CachedModel cached(model, work);
  ErrorModel em;
  bool restarted = false;
  const auto start = null_start(model, cached, work, L, given_parameters(model), def, restarted);
  return fit_settled(cached, work, L, {}, start, def, em);
}

ProfileInterval profile_interval(const DiscrepancyModel& model, std::span<const Observation> obs, const FitResult& fit,
                                 std::span<const std::string> active, std::string_view parameter, const DiagnoseDef& def,
                                 double level) {
  detail::gsl_errors_as_results();
  const Layout L = layout_of(model);
  check_rows(obs);
  std::set<std::size_t> on;
  for (const auto& name : active) on.insert(L.index_of(name));
  const auto q = fit.index(parameter);
  if (!q || fit.values.size() != L.base.size() + L.size)
    throw_input_error("", 0, "parameter", "'{}' is not a parameter of the {} fit", parameter, model.name());
  const bool free = *q < L.base.size() ? !L.base[*q].fixed : std::any_of(on.begin(), on.end(), [&](std::size_t e) {
    return L.offset[e] <= *q && *q < L.offset[e] + L.effects[e].parameters.size();
  });
  if (!free) throw_input_error("", 0, "parameter", "'{}' is not free in this fit", parameter);
  const CachedModel cached(model, obs);
  return profile_of(cached, obs, L, on, fit, *q, def, level);
}

Diagnosis diagnose(const DiscrepancyModel& model, std::span<const Observation> obs, const DiagnoseDef& def) {
  detail::gsl_errors_as_results();
  std::vector<Observation> used(obs.begin(), obs.end());
  std::vector<std::size_t> row_of(obs.size());  // index in obs of each used row
  std::iota(row_of.begin(), row_of.end(), 0);
  auto [d, worst] = diagnose_rows(model, used, def);
  std::vector<FlaggedRow> flagged;
  // One bad specimen inflates the estimated scatter of every row and can hide a real effect or
  // fake one. A row the final model fails beyond chance (Bonferroni over the rows) is flagged; the
  // search is rerun without it, and its result is taken only when the effects named change
  // (otherwise the row stays in: a misfit that changes nothing is the model's to explain, not a
  // bad specimen's). At most one row in ten is set aside.
  const std::size_t most = def.outlier_alpha > 0 ? std::max<std::size_t>(1, obs.size() / 10) : 0;
  std::size_t set_aside = 0;
  while (set_aside < most && worst && worst->p_value < def.outlier_alpha / static_cast<double>(used.size())) {
    const std::size_t j = worst->index, i = row_of[j];
    FlaggedRow row{i, obs[i].label, obs[i].line, obs[i].value, d.final_responses[j], worst->statistic, worst->p_value, false};
    auto fewer = used;
    fewer.erase(fewer.begin() + static_cast<std::ptrdiff_t>(j));
    std::pair<Diagnosis, std::optional<RowTest>> next;
    try {
      next = diagnose_rows(model, fewer, def);
    } catch (const InputError&) {  // too few rows left to discriminate
      flagged.push_back(row);
      break;
    }
    row.set_aside = next.first.added != d.added;
    flagged.push_back(row);
    if (!row.set_aside) break;
    ++set_aside;
    used = std::move(fewer);
    row_of.erase(row_of.begin() + static_cast<std::ptrdiff_t>(j));
    next.first.evaluations += d.evaluations;  // the runs with the row count too
    std::tie(d, worst) = std::move(next);
  }
  if (set_aside > 0) {  // every row in the per-point vectors and the gaps again, the set-aside ones predicted
    std::vector<double> base(obs.size()), final(obs.size());
    if (!model.predict(obs, given_parameters(model), base) || !model.predict(obs, d.final_fit.values, final))
      throw_input_error("", 0, "parameters", "the model cannot be evaluated on the rows set aside");
    std::vector<double> sigma(obs.size());
    for (std::size_t i = 0; i < obs.size(); ++i) sigma[i] = sigma_of(d.error_model, obs[i], final[i]);
    for (std::size_t j = 0; j < used.size(); ++j) sigma[row_of[j]] = d.sigma[j];
    double before = 0, after = 0;
    d.base_z.assign(obs.size(), 0);
    for (std::size_t i = 0; i < obs.size(); ++i) {
      d.base_z[i] = (base[i] - obs[i].value) / sigma[i];
      before += std::pow(base[i] - obs[i].value, 2), after += std::pow(final[i] - obs[i].value, 2);
    }
    d.gap_before_rms = std::sqrt(before / static_cast<double>(obs.size()));
    d.gap_after_rms = std::sqrt(after / static_cast<double>(obs.size()));
    d.base_responses = std::move(base), d.final_responses = std::move(final), d.sigma = std::move(sigma);
  }
  d.flagged = std::move(flagged);
  d.outlier_alpha = def.outlier_alpha;
  d.verdict = d.added.empty()
                  ? "no candidate effect explains the disagreement beyond measurement noise"
                  : fmt::format("added {}: RMS gap {:.3g} -> {:.3g}", fmt::join(d.added, ", "), d.gap_before_rms,
                                d.gap_after_rms);
  for (const auto& r : d.flagged)
    d.verdict += fmt::format("; {} ({:.4g}) {}", r.label, r.value,
                             r.set_aside ? "set aside as an outlier: without it the effects named change"
                                         : "is beyond chance but changes nothing, kept");
  return d;
}

}  // namespace gbmlab::fitting
