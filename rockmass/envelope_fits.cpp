#include "rockmass/envelope_fits.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "common/error.hpp"
#include "fitting/minimize.hpp"
#include "rockmass/hoek_brown_3d.hpp"

namespace gbmlab::rockmass {
namespace {

using fitting::LeastSquaresProblem;
using fitting::Parameter;

void require_points(std::span<const TriaxialPoint> points, std::size_t n_params, std::string_view source,
                    const char* what) {
  if (points.size() < n_params + 1)
    throw_input_error(std::string(source), 0, "rows", "{} has {} parameters and needs at least {} points, got {}",
                      what, n_params, n_params + 1, points.size());
}

// A sigma1 residual problem for a model sigma1(params, sigma3).
LeastSquaresProblem sigma1_problem(std::span<const TriaxialPoint> points, std::vector<Parameter> parameters,
                                   std::function<double(std::span<const double>, double)> model) {
  LeastSquaresProblem p;
  p.parameters = std::move(parameters);
  p.n_residuals = points.size();
  for (const auto& pt : points) p.observed.push_back(pt.sigma1_MPa);
  p.residuals = [points, model = std::move(model)](std::span<const double> x, std::span<double> r) {
    for (std::size_t k = 0; k < points.size(); ++k) r[k] = model(x, points[k].sigma3_MPa) - points[k].sigma1_MPa;
    return true;
  };
  return p;
}

struct Line {
  double slope = 0, intercept = 0;
  bool ok = false;
};

Line regress(const std::vector<double>& x, const std::vector<double>& y) {
  Line line;
  const double n = static_cast<double>(x.size());
  if (x.size() < 2) return line;
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    mx += x[k] / n;
    my += y[k] / n;
  }
  double sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxy += (x[k] - mx) * (y[k] - my);
  }
  if (sxx <= 0) return line;
  line.slope = sxy / sxx;
  line.intercept = my - line.slope * mx;
  line.ok = true;
  return line;
}

std::vector<double> distinct_sigma3(std::span<const TriaxialPoint> points) {
  std::vector<double> u;
  for (const auto& p : points) u.push_back(p.sigma3_MPa);
  std::sort(u.begin(), u.end());
  u.erase(std::unique(u.begin(), u.end()), u.end());
  return u;
}

}  // namespace

FitResult fit_intact(std::span<const TriaxialPoint> points, const FitDef& def, std::string_view source) {
  require_points(points, 2, source, "the intact Hoek-Brown fit");
  std::vector<double> x, y;
  for (const auto& p : points)
    if (p.sigma3_MPa >= 0) {
      x.push_back(p.sigma3_MPa);
      y.push_back((p.sigma1_MPa - p.sigma3_MPa) * (p.sigma1_MPa - p.sigma3_MPa));
    }
  double sigma_ci = 0, m_i = 10;
  if (const auto line = regress(x, y); line.ok && line.intercept > 0 && line.slope > 0) {
    sigma_ci = std::sqrt(line.intercept);
    m_i = line.slope / sigma_ci;
  } else {
    for (const auto& p : points) sigma_ci = std::max(sigma_ci, p.sigma1_MPa - p.sigma3_MPa);
  }
  auto problem = sigma1_problem(points, {{"sigma_ci_MPa", sigma_ci, 1e-6, 1e6}, {"m_i", m_i, 1e-6, 1e3}},
                                [](std::span<const double> v, double s3) {
                                  return sigma1_MPa(intact_rock(v[0], v[1]), s3);
                                });
  return fitting::least_squares(problem, def);
}

FitResult fit_intact_zhang_zhu(std::span<const TriaxialPoint> points, const FitDef& def, std::string_view source) {
  require_points(points, 2, source, "the intact 3D Hoek-Brown (Zhang-Zhu) fit");
  std::vector<TriaxialPoint> conventional;
  for (const auto& p : points)
    if (!p.sigma2_MPa) conventional.push_back(p);
  // Start from the conventional fit where there are enough conventional rows.
  double sigma_ci = 0, m_i = 10;
  for (const auto& p : points) sigma_ci = std::max(sigma_ci, 0.5 * (p.sigma1_MPa - p.sigma3_MPa));
  if (conventional.size() >= 3)
    if (const auto c = fit_intact(conventional, {}, source); c.converged) sigma_ci = c.value("sigma_ci_MPa"), m_i = c.value("m_i");
  LeastSquaresProblem p;
  p.parameters = {{"sigma_ci_MPa", sigma_ci, 1e-6, 1e6}, {"m_i", m_i, 1e-6, 1e3}};
  p.n_residuals = points.size();
  for (const auto& pt : points) p.observed.push_back(pt.sigma1_MPa);
  p.residuals = [points](std::span<const double> x, std::span<double> r) {
    const auto hb = intact_rock(x[0], x[1]);
    for (std::size_t k = 0; k < points.size(); ++k) {
      const auto& q = points[k];
      r[k] = sigma1_zhang_zhu_row_MPa(hb, q.sigma1_MPa, q.sigma2_MPa.value_or(q.sigma3_MPa), q.sigma3_MPa) - q.sigma1_MPa;
      if (!std::isfinite(r[k])) return false;
    }
    return true;
  };
  return fitting::least_squares(p, def);
}

HoekBrown intact_from_fit(const FitResult& fit) {
  return intact_rock(fit.value("sigma_ci_MPa"), fit.value("m_i"));
}

FitResult fit_gsi(std::span<const TriaxialPoint> points, double sigma_ci_MPa, const GsiDef& gsi_def,
                  const FitDef& def, std::string_view source) {
  require_points(points, 1, source, "the GSI fit");
  auto envelope = [sigma_ci_MPa, gsi_def](double gsi) {
    GsiDef d = gsi_def;
    d.gsi = gsi;
    return hoek_brown_from_gsi(sigma_ci_MPa, d);
  };
  // Start from the best of a coarse scan: the RSS in GSI can be flat far from the data.
  double best_gsi = 50, best_rss = std::numeric_limits<double>::infinity();
  for (int g = 0; g <= 100; g += 5) {
    double rss = 0;
    for (const auto& p : points) rss += std::pow(sigma1_MPa(envelope(g), p.sigma3_MPa) - p.sigma1_MPa, 2);
    if (rss < best_rss) {
      best_rss = rss;
      best_gsi = g;
    }
  }
  auto problem = sigma1_problem(points, {{"gsi", best_gsi, 0.0, 100.0}}, [envelope](std::span<const double> v, double s3) {
    return sigma1_MPa(envelope(v[0]), s3);
  });
  return fitting::least_squares(problem, def);
}

GsiEnvelope gsi_envelope(const FitResult& fit, double sigma_ci_MPa, const GsiDef& gsi_def) {
  auto derived = [&](auto member) {
    return [=](std::span<const double> v) {
      GsiDef d = gsi_def;
      d.gsi = v[0];
      return member(hoek_brown_from_gsi(sigma_ci_MPa, d));
    };
  };
  GsiEnvelope e;
  e.gsi = fit.value("gsi"), e.gsi_std_err = fit.error("gsi");
  GsiDef d = gsi_def;
  d.gsi = e.gsi;
  e.hb = hoek_brown_from_gsi(sigma_ci_MPa, d);
  e.m_b_std_err = fitting::propagated_std_err(fit, derived([](const HoekBrown& hb) { return hb.m_b; }));
  e.s_std_err = fitting::propagated_std_err(fit, derived([](const HoekBrown& hb) { return hb.s; }));
  e.a_std_err = fitting::propagated_std_err(fit, derived([](const HoekBrown& hb) { return hb.a; }));
  return e;
}

FitResult fit_m_b_s(std::span<const TriaxialPoint> points, double sigma_ci_MPa, double a, const FitDef& def,
                    std::string_view source) {
  require_points(points, 2, source, "the m_b, s fit");
  std::vector<double> x, y;
  for (const auto& p : points)
    if (p.sigma3_MPa >= 0) {
      x.push_back(p.sigma3_MPa / sigma_ci_MPa);
      y.push_back(std::pow((p.sigma1_MPa - p.sigma3_MPa) / sigma_ci_MPa, 1.0 / a));
    }
  double m_b = 1, s = 0.1;
  if (const auto line = regress(x, y); line.ok && line.slope > 0) {
    m_b = line.slope;
    s = std::clamp(line.intercept, 1e-6, 100.0);
  }
  auto problem = sigma1_problem(points, {{"m_b", m_b, 1e-9, 1e3}, {"s", s, 0.0, 100.0}},
                                [sigma_ci_MPa, a](std::span<const double> v, double s3) {
                                  return sigma1_MPa(HoekBrown{sigma_ci_MPa, v[0], v[1], a}, s3);
                                });
  return fitting::least_squares(problem, def);
}

FitResult fit_s(std::span<const TriaxialPoint> points, const HoekBrown& held, const FitDef& def,
                std::string_view source) {
  require_points(points, 1, source, "the apparent-s fit");
  double s0 = 0;
  for (const auto& p : points)
    s0 += std::max(0.0, std::pow((p.sigma1_MPa - p.sigma3_MPa) / held.sigma_ci_MPa, 1.0 / held.a) -
                            held.m_b * p.sigma3_MPa / held.sigma_ci_MPa);
  s0 = std::clamp(s0 / static_cast<double>(points.size()), 1e-6, 100.0);
  auto problem = sigma1_problem(points, {{"s", s0, 0.0, 100.0}}, [held](std::span<const double> v, double s3) {
    HoekBrown hb = held;
    hb.s = v[0];
    return sigma1_MPa(hb, s3);
  });
  return fitting::least_squares(problem, def);
}

FitResult fit_mohr_coulomb(std::span<const TriaxialPoint> points, const FitDef& def, std::string_view source) {
  require_points(points, 2, source, "the Mohr-Coulomb fit");
  std::vector<double> x, y;
  for (const auto& p : points) {
    x.push_back(p.sigma3_MPa);
    y.push_back(p.sigma1_MPa);
  }
  MohrCoulomb start{1.0, 30.0};
  if (const auto line = regress(x, y); line.ok && line.slope > 1 && line.intercept > 0)
    start = mohr_coulomb_from_line(line.slope, line.intercept);
  auto problem = sigma1_problem(points, {{"c_MPa", start.c_MPa, 0.0, 1e6}, {"phi_deg", start.phi_deg, 0.0, 89.0}},
                                [](std::span<const double> v, double s3) {
                                  return sigma1_MPa(MohrCoulomb{v[0], v[1]}, s3);
                                });
  return fitting::least_squares(problem, def);
}

namespace {

// For fixed breakpoints: exact linear least squares of sigma1 on the hinge basis
// [1, sigma3, (sigma3 - b_1)+, ...]. Returns the RSS and fills the envelope.
double profile_rss(std::span<const TriaxialPoint> points, std::span<const double> breaks, PiecewiseMohrCoulomb* env) {
  const auto n = static_cast<Eigen::Index>(points.size());
  const auto nb = static_cast<Eigen::Index>(breaks.size());
  Eigen::MatrixXd X(n, 2 + nb);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double s3 = points[static_cast<std::size_t>(i)].sigma3_MPa;
    X(i, 0) = 1;
    X(i, 1) = s3;
    for (Eigen::Index j = 0; j < nb; ++j) X(i, 2 + j) = std::max(0.0, s3 - breaks[static_cast<std::size_t>(j)]);
    y(i) = points[static_cast<std::size_t>(i)].sigma1_MPa;
  }
  const Eigen::VectorXd beta = X.colPivHouseholderQr().solve(y);
  if (env) {
    env->ucs_MPa = beta(0);
    env->phi_deg.clear();
    double k = beta(1);
    for (Eigen::Index j = 0; j <= nb; ++j) {
      if (j > 0) k += beta(1 + j);
      // Slopes below 1 (phi < 0) are unphysical; clamp the start, the bounded joint fit decides.
      env->phi_deg.push_back(std::clamp(phi_deg_from_passive_ratio(std::max(k, 1.0 + 1e-9)), 0.1, 88.9));
    }
    env->breaks_sigma3_MPa.assign(breaks.begin(), breaks.end());
  }
  return (X * beta - y).squaredNorm();
}

// Breakpoints that leave every branch at least one distinct sigma3 of its own.
bool admissible(std::span<const double> breaks, const std::vector<double>& u) {
  double prev = u.front();
  for (double b : breaks) {
    if (!(b > prev) || !(b < u.back())) return false;
    const bool has_point = std::any_of(u.begin(), u.end(), [&](double x) { return x > prev && x <= b; });
    if (!has_point) return false;
    prev = b;
  }
  return std::any_of(u.begin(), u.end(), [&](double x) { return x > prev; });
}

void best_on_grid(std::span<const TriaxialPoint> points, const std::vector<double>& candidates,
                  const std::vector<double>& u, std::vector<double>& breaks, std::size_t depth, double& best_rss,
                  std::vector<double>& best) {
  if (depth == breaks.size()) {
    if (!admissible(breaks, u)) return;
    const double rss = profile_rss(points, breaks, nullptr);
    if (rss < best_rss) {
      best_rss = rss;
      best = breaks;
    }
    return;
  }
  for (double c : candidates) {
    if (depth > 0 && c <= breaks[depth - 1]) continue;
    breaks[depth] = c;
    best_on_grid(points, candidates, u, breaks, depth + 1, best_rss, best);
  }
}

}  // namespace

PiecewiseFit fit_piecewise_mohr_coulomb(std::span<const TriaxialPoint> points, std::size_t n_branches,
                                        const FitDef& def, std::string_view source) {
  if (n_branches < 1) throw_input_error(std::string(source), 0, "branches", "at least one branch is needed");
  const std::size_t n_params = 2 * n_branches;
  require_points(points, n_params - 1, source, "the piecewise Mohr-Coulomb fit");
  const auto u = distinct_sigma3(points);
  if (u.size() < n_params)
    throw_input_error(std::string(source), 0, "sigma3_MPa",
                      "a {}-branch envelope needs at least {} distinct confining stresses, got {}", n_branches,
                      n_params, u.size());

  std::vector<double> breaks(n_branches - 1);
  if (!breaks.empty()) {
    // Grid: every distinct sigma3 and every midpoint, then the simplex refines within the profile.
    std::vector<double> candidates;
    for (std::size_t k = 0; k + 1 < u.size(); ++k) {
      if (k > 0) candidates.push_back(u[k]);
      candidates.push_back(0.5 * (u[k] + u[k + 1]));
    }
    double best_rss = std::numeric_limits<double>::infinity();
    std::vector<double> best, scratch(breaks.size());
    best_on_grid(points, candidates, u, scratch, 0, best_rss, best);
    const double span = u.back() - u.front();
    const auto refined = fitting::minimize_simplex(
        [&](std::span<const double> b) {
          return admissible(b, u) ? profile_rss(points, b, nullptr) : std::numeric_limits<double>::max();
        },
        best, std::vector<double>(best.size(), 0.02 * span), 1e-9 * std::max(1.0, span));
    breaks = refined.f <= best_rss ? refined.x : best;
  }
  PiecewiseMohrCoulomb start;
  profile_rss(points, breaks, &start);

  std::vector<Parameter> params{{"ucs_MPa", start.ucs_MPa, -1e6, 1e6}};
  for (std::size_t j = 0; j < n_branches; ++j)
    params.push_back({fmt::format("phi_{}_deg", j + 1), start.phi_deg[j], 0.0, 89.0});
  for (std::size_t j = 0; j + 1 < n_branches; ++j)
    params.push_back({fmt::format("break_{}_sigma3_MPa", j + 1), breaks[j], u.front(), u.back()});
  auto to_envelope = [n_branches](std::span<const double> v) {
    PiecewiseMohrCoulomb env;
    env.ucs_MPa = v[0];
    env.phi_deg.assign(v.begin() + 1, v.begin() + 1 + static_cast<std::ptrdiff_t>(n_branches));
    env.breaks_sigma3_MPa.assign(v.begin() + 1 + static_cast<std::ptrdiff_t>(n_branches), v.end());
    return env;
  };
  auto problem = sigma1_problem(points, std::move(params), [to_envelope](std::span<const double> v, double s3) {
    return sigma1_MPa(to_envelope(v), s3);
  });
  PiecewiseFit out;
  out.fit = fitting::least_squares(problem, def);
  out.envelope = to_envelope(out.fit.values);
  return out;
}

}  // namespace gbmlab::rockmass
